// SPDX-License-Identifier: GPL-3.0-or-later
// DriftMeter: accumulates drift, coverage and jitter over a clip, frame by frame.
#pragma once

#include <vector>

#include "generator/clip_frame.hpp"
#include "metrics/clip_metrics.hpp"
#include "metrics/decoded_frame.hpp"
#include "metrics/returning_surface.hpp"
#include "metrics/surface_lookup.hpp"

namespace retexture::metrics {

// Drift at frame t: for each pixel p of the true region with a valid code c_t(p), the surface
// point gt_t(p) showed c_0 at the key frame (looked up through the key frame's inverted ground
// truth); drift = |c_t(p) - c_0(gt_t(p))|. Only points visible and decoded at both frames count.
// Jitter is the same against frame t - 1. The same drift over the returning surface alone (points
// that were out of view since the key frame) and the share of occluder pixels that were textured
// are reported separately.
class DriftMeter {
 public:
  // The first frame added is the key frame.
  FrameMetrics add(const synth::ClipFrame& truth, const DecodedFrame& decoded);
  ClipMetrics summary() const;
  const std::vector<FrameMetrics>& frames() const { return frames_; }

 private:
  void measureOccluder(const synth::ClipFrame& truth, const DecodedFrame& decoded,
                       FrameMetrics& m) const;
  // Median norm of change_ averaged over 5x5 pixels where most of them were measured.
  double smoothedJitter();

  SurfaceLookup key_, previous_;
  ReturningSurface returning_;
  std::vector<FrameMetrics> frames_;
  std::vector<float> drift_, jitter_, returned_;
  // Where measured: (c_t(p) - c_{t-1}(gt_t(p)), 1), else 0: one box filter sums both.
  cv::Mat3f change_;
};

}  // namespace retexture::metrics
