// SPDX-License-Identifier: GPL-3.0-or-later
// ReturningSurface: which of the key frame's surface points have left view (turned away, gone
// behind an occluder or out of the frame) since the key frame, so that their drift can be told
// apart when they come back.
#pragma once

#include <opencv2/core.hpp>

namespace retexture::metrics {

class ReturningSurface {
 public:
  // The frame's visible region (ground truth and mask); the first frame added is the key frame.
  void add(const cv::Mat2f& gt, const cv::Mat1b& mask);
  // True if the key frame saw the surface point `st` and some later frame did not (by a margin
  // of 2 texture px, so that an outline sliding over the surface does not count).
  bool returned(const cv::Vec2f& st) const;
  // Key-frame points that have been hidden so far (texture px^2).
  int hiddenCount() const { return hidden_.empty() ? 0 : cv::countNonZero(hidden_); }

 private:
  cv::Mat1b visible(const cv::Mat2f& gt, const cv::Mat1b& mask) const;
  cv::Point origin_;
  cv::Mat1b keySeen_, hidden_;
};

}  // namespace retexture::metrics
