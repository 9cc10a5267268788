// SPDX-License-Identifier: GPL-3.0-or-later
// MotionSmoother: a robust global homography plus a smooth, confidence-weighted local residual.
#pragma once

#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "tracking/screened_solver.hpp"

namespace retexture {

struct SmootherOptions {
  double stiffness = 4.0;        // lambda: weight of residual differences along mesh edges
  double ransacThreshold = 1.5;  // px, for the global homography
};

// Beyond the paper: LK on low-texture surfaces is noisy, and noise chained frame to frame is a
// random walk. Each frame the motion is split into a homography fitted robustly to all reliable
// nodes (exact for a planar patch, a good prior for the rest) and per-node residuals. The residuals
// are re-estimated by minimising sum c_i |r_i - m_i|^2 + lambda sum_edges |r_i - r_j|^2, where m_i
// is the measured residual and c_i its confidence (0 for unreliable nodes, which then take the
// harmonic interpolation of their neighbours). Folds and creases larger than a few mesh cells
// survive; measurement noise does not.
class MotionSmoother {
 public:
  explicit MotionSmoother(const SmootherOptions& options = {}) : options_(options) {}

  // The system's sparsity pattern and fill-reducing ordering depend on the topology only: they are
  // computed here, once per mesh (see ScreenedSolver for what each frame costs).
  void setMesh(const std::vector<cv::Vec3i>& triangles, int nodes);
  void setOptions(const SmootherOptions& options);

  // previous -> current for every node; confidence per node in [0, 1]. current is replaced.
  // Returns false (current untouched) when there are too few reliable nodes to fit a model.
  bool smooth(const std::vector<cv::Point2f>& previous, std::vector<cv::Point2f>& current,
              const std::vector<float>& confidence);

  // h applied to p (with the perspective divide).
  static cv::Point2f apply(const cv::Matx33d& h, cv::Point2f p);

  // RANSAC homography from -> to: 4-point hypotheses scored by reprojection error < threshold,
  // then least squares on the inliers of a subset, then one Gauss-Newton step on the reprojection
  // error of all inliers. Deterministic. False when no model has 4+ inliers.
  static bool fitHomography(const std::vector<cv::Point2f>& from,
                            const std::vector<cv::Point2f>& to, double threshold, cv::Matx33d& h);

  // Least squares on every point (algebraic, then one Gauss-Newton step on the reprojection
  // error), no outlier rejection: a model that moves smoothly with its points. False when the
  // points are too few or degenerate.
  static bool fitLeastSquares(const std::vector<cv::Point2f>& from,
                              const std::vector<cv::Point2f>& to, cv::Matx33d& h);

  // The homography taking src[k] to dst[k], k = 0..3, with h22 = 1, as cv::getPerspectiveTransform
  // gives it but without its allocations and 8x8 solve. False for a degenerate configuration.
  static bool fourPoint(const cv::Point2f* src, const cv::Point2f* dst, cv::Matx33d& m);

  // Factorises the new mesh's system for these confidences ahead of the next smooth().
  bool prepare(const std::vector<float>& confidence) { return solver_.factorise(confidence); }

  // How the last smooth() solved its system.
  const ScreenedSolverStats& lastSolve() const { return lastSolve_; }

 private:
  SmootherOptions options_;
  std::vector<std::pair<int, int>> edges_;
  int nodes_ = 0;
  ScreenedSolver solver_;
  ScreenedSolverStats lastSolve_;
  // Per-frame scratch, kept to avoid reallocating.
  std::vector<cv::Point2f> from_, to_, model_;
  std::vector<cv::Point2d> rhs_, residual_;
};

}  // namespace retexture
