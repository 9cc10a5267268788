// SPDX-License-Identifier: GPL-3.0-or-later
// FrameHold: plane geometry per pixel format, copies in and out.
#include "engine/frame_hold.hpp"

#include <cstring>

namespace retexture {

void FrameHold::plane(PixelFormat f, int w, int h, int p, int& rowBytes, int& rows) {
  const int cw = (w + 1) / 2, ch = (h + 1) / 2;
  rowBytes = rows = 0;
  switch (f) {
    case PixelFormat::I420:
      rowBytes = p == 0 ? w : cw;
      rows = p == 0 ? h : ch;
      return;
    case PixelFormat::NV12:
      if (p > 1) return;
      rowBytes = p == 0 ? w : 2 * cw;
      rows = p == 0 ? h : ch;
      return;
    case PixelFormat::YUY2:
      if (p == 0) rowBytes = 4 * cw, rows = h;
      return;
    default:
      if (p == 0) rowBytes = bytesPerPixel(f) * w, rows = h;
      return;
  }
}

void FrameHold::store(const FrameView& f) {
  format_ = f.format, matrix_ = f.matrix, limitedRange_ = f.limitedRange;
  width_ = f.width, height_ = f.height;
  for (int p = 0; p < 3; ++p) {
    plane(f.format, f.width, f.height, p, rowBytes_[p], rows_[p]);
    data_[p].resize(static_cast<size_t>(rowBytes_[p]) * rows_[p]);
    for (int y = 0; y < rows_[p]; ++y)
      std::memcpy(data_[p].data() + static_cast<size_t>(y) * rowBytes_[p],
                  f.data[p] + static_cast<size_t>(y) * f.stride[p], rowBytes_[p]);
  }
}

bool FrameHold::matches(const FrameView& f) const {
  return !empty() && f.format == format_ && f.width == width_ && f.height == height_;
}

FrameView FrameHold::view() {
  FrameView v;
  v.format = format_, v.matrix = matrix_, v.limitedRange = limitedRange_;
  v.width = width_, v.height = height_;
  for (int p = 0; p < 3; ++p) {
    v.data[p] = rows_[p] ? data_[p].data() : nullptr;
    v.stride[p] = rowBytes_[p];
  }
  return v;
}

void FrameHold::copyTo(FrameView& f) const {
  for (int p = 0; p < 3; ++p)
    for (int y = 0; y < rows_[p]; ++y)
      std::memcpy(f.data[p] + static_cast<size_t>(y) * f.stride[p],
                  data_[p].data() + static_cast<size_t>(y) * rowBytes_[p], rowBytes_[p]);
}

}  // namespace retexture
