// SPDX-License-Identifier: GPL-3.0-or-later
// ClipSceneRun: a rendered scene through the ClipRetexturer (public API), measured from the key
// frame along both passes, with the seam, the extra key frames' surface and the passes' speed.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "generator/scene_config.hpp"
#include "metrics/clip_metrics.hpp"
#include "retexture/clip_retexturer.hpp"

namespace retexture::bench {

struct ClipSceneOptions {
  synth::SceneConfig scene;
  uint64_t keyFrame = 0;
  std::vector<uint64_t> extraKeys;  // each with the true region at that frame as its mask
  std::function<void(ClipConfig&)> tweak;
  bool measure = true;  // false: speed only (the coarse texture once, nothing decoded)
  // The clip played backwards (its frame i is the scene's frame n - 1 - i): the control for the
  // seam, whose forward pass then covers the motion of the unreversed clip's backward pass.
  bool reversed = false;
};

struct ClipSceneResult {
  std::string error;
  // Drift from the key frame: frames key+1.. (forward) and key-1..0 (backward).
  metrics::ClipMetrics forward, backward;
  double jitterMean = 0;  // every frame against its neighbour towards the key frame
  double jitterBefore = 0, jitterAfter = 0;  // frames key-1 and key+1
  // The same from the jitter averaged over 5x5 pixels (FrameMetrics::jitterSmooth), which the
  // code's quantisation floor does not hide.
  double jitterSmoothMean = 0, jitterSmoothBefore = 0, jitterSmoothAfter = 0;
  double iouMin = 0, iouMean = 0;  // over every frame
  // Surface the key frame never saw, against what the last extra key frame showed there: mean
  // over frames (with enough such pixels) of the per-frame median and 90th percentile.
  double extraDriftMedian = 0, extraDriftP90 = 0;
  int extraFrames = 0;
  double trackMs = 0, renderMs = 0;  // wall time per frame: both tracking passes, render pass
  double cpuMs = 0;                  // process CPU time per frame of the whole run (all threads)
  int untrackedFrames = 0;
};

// Jitter above the coordinate code's own floor (the perfect tracker's on the same clip: the fine
// code's 1/4 px quantisation, read twice), as the root of the difference of squares.
double excessJitter(double jitter, double floor);

class ClipSceneRun {
 public:
  explicit ClipSceneRun(ClipSceneOptions options) : options_(std::move(options)) {}
  ClipSceneResult run();

 private:
  ClipSceneOptions options_;
};

}  // namespace retexture::bench
