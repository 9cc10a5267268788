// SPDX-License-Identifier: GPL-3.0-or-later
// FrameView helpers: format names and layout checks.
#include "retexture/frame_view.hpp"

namespace retexture {

const char* toString(PixelFormat format) {
  switch (format) {
    case PixelFormat::I420:
      return "I420";
    case PixelFormat::NV12:
      return "NV12";
    case PixelFormat::YUY2:
      return "YUY2";
    case PixelFormat::BGR:
      return "BGR";
    case PixelFormat::RGB:
      return "RGB";
    case PixelFormat::BGRx:
      return "BGRx";
    case PixelFormat::RGBx:
      return "RGBx";
    case PixelFormat::BGRA:
      return "BGRA";
    case PixelFormat::RGBA:
      return "RGBA";
    case PixelFormat::GRAY8:
      return "GRAY8";
  }
  return "unknown";
}

int bytesPerPixel(PixelFormat format) {
  switch (format) {
    case PixelFormat::I420:
    case PixelFormat::NV12:
    case PixelFormat::GRAY8:
      return 1;
    case PixelFormat::YUY2:
      return 2;
    case PixelFormat::BGR:
    case PixelFormat::RGB:
      return 3;
    default:
      return 4;
  }
}

bool isYuv(PixelFormat format) {
  return format == PixelFormat::I420 || format == PixelFormat::NV12 || format == PixelFormat::YUY2;
}

bool FrameView::valid() const {
  if (width <= 0 || height <= 0 || !data[0] || stride[0] < width * bytesPerPixel(format))
    return false;
  switch (format) {
    case PixelFormat::I420:
      return data[1] && data[2] && stride[1] >= (width + 1) / 2 && stride[2] >= (width + 1) / 2;
    case PixelFormat::NV12:
      return data[1] && stride[1] >= 2 * ((width + 1) / 2);
    case PixelFormat::YUY2:
      return width % 2 == 0;
    default:
      return true;
  }
}

}  // namespace retexture
