// SPDX-License-Identifier: GPL-3.0-or-later
// FrameView: a non-owning view of one video frame or image in one of the supported layouts.
#pragma once

#include <cstdint>

namespace retexture {

enum class PixelFormat {
  I420,  // planar Y, U, V; chroma 2x2 subsampled
  NV12,  // planar Y, interleaved UV; chroma 2x2 subsampled
  YUY2,  // packed Y0 U Y1 V; chroma 2x1 subsampled
  BGR,
  RGB,
  BGRx,
  RGBx,
  BGRA,
  RGBA,
  GRAY8,  // masks and luma-only images
};

const char* toString(PixelFormat format);
int bytesPerPixel(PixelFormat format);  // of plane 0
bool isYuv(PixelFormat format);

// How Y'CbCr samples relate to R'G'B' (YUV formats only; RGB input is composited with BT.601).
enum class YuvMatrix { Bt601, Bt709 };

struct FrameView {
  PixelFormat format = PixelFormat::BGR;
  YuvMatrix matrix = YuvMatrix::Bt601;
  bool limitedRange = true;  // Y in 16-235, Cb/Cr in 16-240 (the usual for video)
  int width = 0;
  int height = 0;
  uint8_t* data[3] = {nullptr, nullptr, nullptr};
  int stride[3] = {0, 0, 0};

  bool valid() const;
};

}  // namespace retexture
