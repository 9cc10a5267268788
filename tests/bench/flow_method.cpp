// SPDX-License-Identifier: GPL-3.0-or-later
// FlowMethod: DIS flow accumulation.
#include "flow_method.hpp"

#include <opencv2/imgproc.hpp>

namespace retexture::bench {

Status FlowMethod::track(const synth::ClipFrame& f, bool key, cv::Mat2f& uv, cv::Mat1f& alpha) {
  cv::cvtColor(f.image, gray_, cv::COLOR_BGR2GRAY);
  if (key) {
    dis_ = cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_FAST);
    uv_ = keyUv(f.mask);  // the key mask only, as a user would give it
    f.mask.convertTo(alpha_, CV_32F, 1.0 / 255);
  } else {
    dis_->calc(gray_, previous_, flow_);  // gray_(p) ~ previous_(p + flow(p))
    map_.create(flow_.size());
    for (int y = 0; y < map_.rows; ++y)
      for (int x = 0; x < map_.cols; ++x)
        map_(y, x) = flow_(y, x) + cv::Vec2f(static_cast<float>(x), static_cast<float>(y));
    cv::Mat2f uvNext;
    cv::Mat1f alphaNext;
    cv::remap(uv_, uvNext, map_, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::remap(alpha_, alphaNext, map_, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
    uv_ = uvNext;
    // A hard edge, so that repeated resampling does not blur the outline away.
    cv::threshold(alphaNext, alpha_, 0.5, 1.0, cv::THRESH_BINARY);
  }
  cv::swap(previous_, gray_);
  uv = uv_;
  alpha = alpha_;
  return Status::success();
}

}  // namespace retexture::bench
