// SPDX-License-Identifier: GPL-3.0-or-later
// FramePlanes: exposes any FrameView as YuvPlanes; RGB layouts are converted for a box only.
#pragma once

#include <opencv2/core.hpp>

#include "render/yuv_planes.hpp"
#include "retexture/frame_view.hpp"

namespace retexture {

class FramePlanes {
 public:
  // For I420, NV12 and YUY2 the planes alias the frame and begin() is free. For RGB-family frames,
  // begin() converts only `box` to a BT.601 full-range 4:4:4 scratch image and the planes point at
  // it (their (0,0) is still the frame's (0,0), so callers index in frame coordinates within box);
  // end() converts back and writes only the pixels where `written` is non-zero (box-sized).
  // GRAY8 exposes luma only (cb/cr data null).
  YuvPlanes begin(FrameView& frame, const cv::Rect& box);
  void end(const cv::Mat1b& written);

  // The frame's full luma as an 8-bit image (a view for planar YUV; converted for packed layouts).
  static cv::Mat1b luma(const FrameView& frame, cv::Mat1b& scratch);
  // The frame as 8-bit BGR (always a copy).
  static cv::Mat3b toBgr(const FrameView& frame);

 private:
  FrameView* frame_ = nullptr;
  cv::Rect box_;
  cv::Mat3b ycrcb_;  // scratch for RGB-family frames, box-sized
};

}  // namespace retexture
