// SPDX-License-Identifier: GPL-3.0-or-later
// FrameCopy: plane sizes per format and the row-by-row copy.
#include "engine/frame_copy.hpp"

#include <cstring>

namespace retexture {
namespace {

struct Plane {
  int rowBytes = 0, rows = 0;
};

// Bytes per row and rows of each plane of a frame of this format and size.
int planesOf(const FrameView& v, Plane planes[3]) {
  const int cw = (v.width + 1) / 2, ch = (v.height + 1) / 2;
  planes[0] = {v.width * bytesPerPixel(v.format), v.height};
  switch (v.format) {
    case PixelFormat::I420:
      planes[1] = planes[2] = {cw, ch};
      return 3;
    case PixelFormat::NV12:
      planes[1] = {2 * cw, ch};
      return 2;
    default:
      return 1;
  }
}

}  // namespace

void FrameCopy::assign(const FrameView& source) {
  Plane planes[3];
  const int count = planesOf(source, planes);
  size_t total = 0;
  for (int p = 0; p < count; ++p) total += size_t(planes[p].rowBytes) * planes[p].rows;
  if (storage_.size() < total) storage_.resize(total);
  view_ = source;
  uint8_t* at = storage_.data();
  for (int p = 0; p < 3; ++p) {
    if (p >= count) {
      view_.data[p] = nullptr;
      view_.stride[p] = 0;
      continue;
    }
    view_.data[p] = at;
    view_.stride[p] = planes[p].rowBytes;
    for (int y = 0; y < planes[p].rows; ++y)
      std::memcpy(at + size_t(y) * planes[p].rowBytes,
                  source.data[p] + size_t(y) * source.stride[p], planes[p].rowBytes);
    at += size_t(planes[p].rowBytes) * planes[p].rows;
  }
}

}  // namespace retexture
