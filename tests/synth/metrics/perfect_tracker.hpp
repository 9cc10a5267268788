// SPDX-License-Identifier: GPL-3.0-or-later
// PerfectTracker: the reference that knows the ground truth; validates the metric (drift ~ 0).
#pragma once

#include "metrics/uv_method.hpp"

namespace retexture::metrics {

// uv_t(p) = gt_t(p) + offset: every surface point shows the coordinate it showed at the key
// frame, exactly; alpha = the true mask.
class PerfectTracker : public UvMethod {
 public:
  std::string name() const override { return "perfect"; }

 protected:
  Status track(const synth::ClipFrame& frame, bool key, cv::Mat2f& uv, cv::Mat1f& alpha) override;

 private:
  cv::Vec2f offset_;
};

}  // namespace retexture::metrics
