// SPDX-License-Identifier: GPL-3.0-or-later
// StaticPaste: baseline (i), no tracking: the key frame's retextured region on every frame.
#pragma once

#include "metrics/uv_method.hpp"

namespace retexture::metrics {

class StaticPaste : public UvMethod {
 public:
  std::string name() const override { return "static"; }

 protected:
  Status track(const synth::ClipFrame& frame, bool key, cv::Mat2f& uv, cv::Mat1f& alpha) override;

 private:
  cv::Mat2f uv_;
  cv::Mat1f alpha_;
};

}  // namespace retexture::metrics
