// SPDX-License-Identifier: GPL-3.0-or-later
// MotionSmoother: a robust global homography plus a smooth, confidence-weighted local residual.
#pragma once

#include <Eigen/Sparse>
#include <opencv2/core.hpp>
#include <vector>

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

  void setMesh(const std::vector<cv::Vec3i>& triangles, int nodes);
  void setOptions(const SmootherOptions& options) { options_ = options; }

  // previous -> current for every node; confidence per node in [0, 1]. current is replaced.
  // Returns false (current untouched) when there are too few reliable nodes to fit a model.
  bool smooth(const std::vector<cv::Point2f>& previous, std::vector<cv::Point2f>& current,
              const std::vector<float>& confidence);

 private:
  SmootherOptions options_;
  std::vector<std::pair<int, int>> edges_;
  int nodes_ = 0;
  std::vector<Eigen::Triplet<double>> triplets_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver_;
};

}  // namespace retexture
