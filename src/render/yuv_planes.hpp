// SPDX-License-Identifier: GPL-3.0-or-later
// YuvPlanes: strided views of a frame's Y, Cb and Cr samples, whatever the memory layout.
#pragma once

#include <cstdint>

namespace retexture {

struct PlaneView {
  uint8_t* data = nullptr;  // sample (0, 0)
  int stride = 0;           // bytes between rows
  int step = 1;             // bytes between horizontally adjacent samples
  int subX = 1;             // horizontal subsampling relative to luma
  int subY = 1;             // vertical subsampling relative to luma

  uint8_t* at(int x, int y) const { return data + y * stride + x * step; }
};

struct YuvPlanes {
  int width = 0;  // luma size
  int height = 0;
  PlaneView y, cb, cr;
};

}  // namespace retexture
