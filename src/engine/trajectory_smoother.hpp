// SPDX-License-Identifier: GPL-3.0-or-later
// TrajectorySmoother: look-ahead smoothing of one node's positions over time, in both directions.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace retexture {

// RotoTexture smooths each frame's mapping once with the partial Laplacian
// X(t) += w/2 (X(t-1) - 2 X(t) + X(t+1)) (w = 0.1). Offline, the whole trajectory is known, so
// this solves the filter's steady state instead: minimise
//   sum_t c_t |x_t - p_t|^2 + lambda sum_t |x_{t-1} - 2 x_t + x_{t+1}|^2
// (Whittaker), which removes the frame-to-frame noise that one pass leaves, keeps uniform motion
// and accelerations that last longer than a few frames, and has no lag in either direction.
// c_t is 1, or kPinned for a frame that must stay where it is (a key frame).
class TrajectorySmoother {
 public:
  static constexpr double kPinned = 1e6;
  explicit TrajectorySmoother(double lambda) : lambda_(lambda) {}
  // Smooths `positions` in place; `pinned` (may be empty) marks frames that keep their position.
  void smooth(std::vector<cv::Point2f>& positions, const std::vector<uint8_t>& pinned) const;

 private:
  double lambda_;
};

}  // namespace retexture
