// SPDX-License-Identifier: GPL-3.0-or-later
// LoopCheck: loop closure without ground truth: frames 0..N-1..0 through the engine, and frame 0's
// last output compared with its first.
#pragma once

#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "engine_method.hpp"

namespace retexture::bench {

class LoopCheck {
 public:
  struct Result {
    double medianPx = -1, p90Px = -1;  // |c_last(p) - c_first(p)| of the decoded code, texture px
    double measured = 0;               // fraction of the key region decoded in both
    double meanAbsDiff = -1;           // 8-bit levels in the key region (user texture if given)
    std::string error;
  };
  // Called after every played frame with the outputs (coarse code, fine code, then the user
  // texture's if given) and the coarse engine's stats; `frame` indexes `frames`.
  using StepHook = std::function<void(size_t step, int frame, const std::vector<cv::Mat3b>& outputs,
                                      const FrameStats& stats)>;
  // `userTexture` (optional): also run the engine with it at the default look and report the
  // mean absolute difference of its outputs; otherwise that of the coarse code's outputs.
  static Result run(const std::vector<cv::Mat3b>& frames, const cv::Mat1b& keyMask,
                    const EngineMethod::Tweak& tweak, const std::string& userTexture = {},
                    const StepHook& hook = {});

 private:
  static Result play(const std::vector<cv::Mat3b>& frames, const cv::Mat1b& keyMask,
                     const EngineMethod::Tweak& tweak, const std::string& userTexture,
                     const StepHook& hook);
};

}  // namespace retexture::bench
