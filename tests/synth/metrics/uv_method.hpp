// SPDX-License-Identifier: GPL-3.0-or-later
// UvMethod: a method that yields a UV map and alpha per frame, composited by the reference painter.
#pragma once

#include "metrics/retexture_method.hpp"

namespace retexture::metrics {

class UvMethod : public RetextureMethod {
 public:
  Status start(const MethodContext& context) override;
  Status process(const synth::ClipFrame& frame, cv::Mat3b& coarse, cv::Mat3b& fine,
                 FrameStats& stats) final;

 protected:
  // uv in texture px (finite everywhere) and alpha in 0-1 for this frame; `key` on the first.
  virtual Status track(const synth::ClipFrame& frame, bool key, cv::Mat2f& uv,
                       cv::Mat1f& alpha) = 0;
  // The key frame's texture coordinates: pixel position, shifted so the mask's centroid lands at
  // the texture's centre (textureScale 1, as the engine's default placement).
  cv::Mat2f keyUv(const cv::Mat1b& mask) const;
  const MethodContext& context() const { return context_; }

 private:
  MethodContext context_;
  bool started_ = false;
  cv::Mat2f uv_;
  cv::Mat1f alpha_;
};

}  // namespace retexture::metrics
