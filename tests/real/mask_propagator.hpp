// SPDX-License-Identifier: GPL-3.0-or-later
// MaskPropagator: a surface mask carried from frame to frame (DIS flow, then GrabCut in a band).
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/video/tracking.hpp>

#include "mask_spec.hpp"

namespace retexture::real {

class MaskPropagator {
 public:
  explicit MaskPropagator(const MaskSpec& spec);
  // Frame 0: GrabCut from the spec's rectangle. Later frames: the previous mask moved by the flow
  // and re-cut. `frame` is at the work size; returns the visible surface, `occluder` what covers
  // it.
  cv::Mat1b next(const cv::Mat3b& frame, int index, double toImage, cv::Mat1b& occluder);

 private:
  cv::Mat1b first(const cv::Mat3b& frame, double s);
  cv::Mat1b warped(const cv::Mat3b& frame) const;
  cv::Mat1b cut(const cv::Mat3b& frame, cv::Mat1b trimap);
  static cv::Mat1b tidy(const cv::Mat1b& mask);
  static cv::Mat1b dropSpecks(const cv::Mat1b& mask, int minArea);

  const MaskSpec& spec_;
  cv::Ptr<cv::DISOpticalFlow> flow_;
  cv::Mat3b previousFrame_;
  cv::Mat1b previous_;
  cv::Mat keyModel_;  // the surface's colour GMM at frame 0
};

}  // namespace retexture::real
