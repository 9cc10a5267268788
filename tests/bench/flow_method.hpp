// SPDX-License-Identifier: GPL-3.0-or-later
// FlowMethod: baseline (ii), dense optical flow (OpenCV DIS, preset fast) advecting the key UV map.
#pragma once

#include <opencv2/video/tracking.hpp>

#include "metrics/uv_method.hpp"

namespace retexture::bench {

class FlowMethod : public metrics::UvMethod {
 public:
  std::string name() const override { return "dis-flow"; }

 protected:
  // Backward flow from frame t to t-1 pulls last frame's UV and mask forward by remapping.
  Status track(const synth::ClipFrame& frame, bool key, cv::Mat2f& uv, cv::Mat1f& alpha) override;

 private:
  cv::Ptr<cv::DISOpticalFlow> dis_;
  cv::Mat1b previous_, gray_;
  cv::Mat2f uv_, flow_, map_;
  cv::Mat1f alpha_;
};

}  // namespace retexture::bench
