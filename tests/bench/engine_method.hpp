// SPDX-License-Identifier: GPL-3.0-or-later
// EngineMethod: the real Engine (public API) run twice per frame, with the coarse and fine codes.
#pragma once

#include <functional>
#include <memory>
#include <opencv2/core.hpp>

#include "metrics/retexture_method.hpp"
#include "retexture/engine.hpp"

namespace retexture::bench {

class EngineMethod : public metrics::RetextureMethod {
 public:
  using Tweak = std::function<void(EngineConfig&)>;
  // `tweak` changes the bench's config (default engine config, coordinate texture, mask region,
  // shading weight 1, clamped wrap, texture offset centring the region).
  EngineMethod(std::string name, Tweak tweak = {});
  std::string name() const override { return name_; }
  Status start(const metrics::MethodContext& context) override;
  Status process(const synth::ClipFrame& frame, cv::Mat3b& coarse, cv::Mat3b& fine,
                 FrameStats& stats) override;
  int latency() const override { return coarse_ ? coarse_->latencyFrames() : 0; }
  Status flush(cv::Mat3b& coarse, cv::Mat3b& fine, FrameStats& stats) override;
  // The config the bench uses for this method, with `texture` and the key mask.
  static EngineConfig benchConfig(const metrics::MethodContext& context,
                                  const std::string& texture);
  // A BGR image as the engine's frame (shares its pixels).
  static FrameView viewOf(cv::Mat3b& bgr);

 private:
  std::string name_;
  Tweak tweak_;
  std::unique_ptr<Engine> coarse_, fine_;
  cv::Mat3b last_;  // the last input: a buffer of the right size for flush()
};

}  // namespace retexture::bench
