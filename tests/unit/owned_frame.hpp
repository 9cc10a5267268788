// SPDX-License-Identifier: GPL-3.0-or-later
// OwnedFrame: a test frame of any format that owns its planes, padded, with random bytes.
#pragma once

#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "retexture/frame_view.hpp"

namespace retexture {

// A frame that owns its planes, with padded strides and random bytes everywhere (padding too).
struct OwnedFrame {
  PixelFormat format;
  int width, height;
  std::vector<uint8_t> planes[3];
  int strides[3] = {0, 0, 0};
  YuvMatrix matrix = YuvMatrix::Bt601;
  bool limited = true;

  OwnedFrame(PixelFormat f, int w, int h, uint64_t seed) : format(f), width(w), height(h) {
    strides[0] = w * bytesPerPixel(f) + 13;
    planes[0].resize(static_cast<size_t>(strides[0]) * h);
    const int cw = (w + 1) / 2, ch = (h + 1) / 2;
    if (f == PixelFormat::I420) {
      strides[1] = cw + 7, strides[2] = cw + 3;
      planes[1].resize(static_cast<size_t>(strides[1]) * ch);
      planes[2].resize(static_cast<size_t>(strides[2]) * ch);
    } else if (f == PixelFormat::NV12) {
      strides[1] = 2 * cw + 5;
      planes[1].resize(static_cast<size_t>(strides[1]) * ch);
    }
    cv::RNG rng(seed);
    for (auto& p : planes)
      for (auto& b : p) b = static_cast<uint8_t>(rng.uniform(30, 226));
  }

  FrameView view() {
    FrameView v;
    v.format = format, v.width = width, v.height = height, v.matrix = matrix;
    v.limitedRange = limited;
    for (int i = 0; i < 3; ++i) {
      v.data[i] = planes[i].empty() ? nullptr : planes[i].data();
      v.stride[i] = strides[i];
    }
    return v;
  }

  // Byte offsets of pixel (x, y)'s luma (YUV, GRAY8) or first colour byte (RGB family).
  size_t pixel(int x, int y) const {
    const int step = format == PixelFormat::YUY2 ? 2 : bytesPerPixel(format);
    return static_cast<size_t>(y) * strides[0] + static_cast<size_t>(x) * step;
  }
  // Plane and byte offset of chroma sample (cx, cy), component 0 = Cb, 1 = Cr.
  std::pair<int, size_t> chroma(int cx, int cy, int component) const {
    switch (format) {
      case PixelFormat::I420:
        return {1 + component, static_cast<size_t>(cy) * strides[1 + component] + cx};
      case PixelFormat::NV12:
        return {1, static_cast<size_t>(cy) * strides[1] + 2 * cx + component};
      default:
        return {0, static_cast<size_t>(cy) * strides[0] + 4 * cx + 1 + 2 * component};
    }
  }
  int chromaSx() const { return 2; }
  int chromaSy() const { return format == PixelFormat::YUY2 ? 1 : 2; }
};

}  // namespace retexture
