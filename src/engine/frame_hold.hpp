// SPDX-License-Identifier: GPL-3.0-or-later
// FrameHold: a deep copy of one frame's planes, for the one frame of delay temporal smoothing
// needs.
#pragma once

#include <cstdint>
#include <vector>

#include "retexture/frame_view.hpp"

namespace retexture {

class FrameHold {
 public:
  // Copies every plane of `frame` (which must be valid()).
  void store(const FrameView& frame);
  void clear() { width_ = 0; }
  bool empty() const { return width_ == 0; }
  // Same layout as `frame`: the held pixels can be written into it.
  bool matches(const FrameView& frame) const;
  FrameView view();  // onto the copy (e.g. to composite onto it)
  void copyTo(FrameView& frame) const;

 private:
  // Bytes per row and rows of plane p for this layout (0 rows: no such plane).
  static void plane(PixelFormat f, int width, int height, int p, int& rowBytes, int& rows);

  PixelFormat format_ = PixelFormat::BGR;
  YuvMatrix matrix_ = YuvMatrix::Bt601;
  bool limitedRange_ = true;
  int width_ = 0, height_ = 0;
  std::vector<uint8_t> data_[3];
  int rowBytes_[3] = {0, 0, 0}, rows_[3] = {0, 0, 0};
};

}  // namespace retexture
