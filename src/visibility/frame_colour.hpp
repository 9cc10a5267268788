// SPDX-License-Identifier: GPL-3.0-or-later
// FrameColour: a 3-channel Y'CrCb crop of any FrameView, for the colour model and the band cut.
#pragma once

#include <opencv2/core.hpp>

#include "retexture/frame_view.hpp"
#include "retexture/status.hpp"

namespace retexture {

class FrameColour {
 public:
  // out: box (clipped to the frame) as 8-bit (Y', Cr, Cb), out(0, 0) = frame pixel box.tl().
  // YUV frames give their samples as stored (no range or matrix change; chroma repeated over
  // its 2x2 or 2x1 block), RGB frames OpenCV's BT.601 full-range conversion, GRAY8 neutral
  // chroma. Only the box is read, so a per-frame call costs a box, not a frame. The colour model
  // and the cut only need the same conversion at the key frame and after, which holds while the
  // stream keeps its format.
  static Status crop(const FrameView& frame, cv::Rect box, cv::Mat3b& out);
};

}  // namespace retexture
