// SPDX-License-Identifier: GPL-3.0-or-later
// FrameLuma: luma and BGR copies of any FrameView, for tracking and key-frame region selection.
#pragma once

#include <opencv2/core.hpp>

#include "retexture/frame_view.hpp"

namespace retexture {

class FrameLuma {
 public:
  // The frame's luma as 8-bit. For I420, NV12 and GRAY8 this is a view of plane 0 (no copy);
  // YUY2 and the RGB family are converted into `scratch` and a view of it is returned.
  static cv::Mat1b luma(const FrameView& frame, cv::Mat1b& scratch);
  // The whole frame as 8-bit BGR (a copy; used once per key frame).
  static cv::Mat3b toBgr(const FrameView& frame);
  // A cv::Mat header over plane `plane` of the frame (no copy), with the plane's true size/type.
  static cv::Mat plane(const FrameView& frame, int plane);
};

}  // namespace retexture
