// SPDX-License-Identifier: GPL-3.0-or-later
// DistortionMeter: how far a mapped texture's local scale and shear are from the true surface's.
#pragma once

#include <opencv2/core.hpp>

#include "generator/clip_frame.hpp"
#include "generator/scene_config.hpp"
#include "metrics/decoded_frame.hpp"

namespace retexture::metrics {

struct DistortionResult {
  double median = 0, p90 = 0;  // per-pixel distortion (log units, see DistortionMeter)
  double scale = 0;            // the texture px per surface px removed as a global scale
  int pixels = 0;              // measured
};

// Per pixel of the true region: J_map = d(u, v)/d(x, y) of the decoded texture coordinates and
// the true metric M = J_st^T G J_st, G being the first fundamental form of the scene's 3-D
// surface in its (s, t) coordinates (exact for any parameterisation, isometric or not) and J_st
// the ground truth's d(s, t)/d(x, y). The singular values s1, s2 of the map from the surface to
// the texture are the square roots of the eigenvalues of M^-1 J_map^T J_map. One global scale
// (the median of sqrt(s1 s2): the placement's texture scale is a choice, not a distortion) is
// divided out; distortion = sqrt(log^2 s1 + log^2 s2), 0 for an isometry, log 2 = 0.69 for a
// texture stretched 2x one way. Derivatives are least-squares planes over 7x7 windows of pixels
// valid in both (decoded codes are quantised to 1/4 px).
class DistortionMeter {
 public:
  explicit DistortionMeter(const synth::SceneConfig& config);
  DistortionResult measure(const synth::ClipFrame& truth, const DecodedFrame& decoded) const;
  // The true surface metric (G_ss, G_st, G_tt) at a surface coordinate.
  cv::Vec3d metric(cv::Vec2f st) const;

 private:
  cv::Mat3d metric_;  // per (t, s) grid vertex at the key frame's time
};

}  // namespace retexture::metrics
