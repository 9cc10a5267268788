// SPDX-License-Identifier: GPL-3.0-or-later
// SpringLattice: the spring network's nodes over a box of the key frame and their texture coords.
#pragma once

#include <Eigen/Sparse>
#include <opencv2/core.hpp>
#include <vector>

#include "mapping/uv_map.hpp"

namespace retexture {

struct SpringLattice {
  cv::Rect box;  // key-frame coordinates; node (r, c) at box.tl() + spacing * (c, r)
  double spacing = 6.0;
  int rows = 0, cols = 0;
  std::vector<cv::Vec2d> u;  // per node, unplaced texture coordinates

  // Nodes enough to cover the box (the last row and column may lie beyond it).
  void cover(cv::Rect b, double h);
  int index(int r, int c) const { return r * cols + c; }
  cv::Point2f node(int i) const;
  // The four nodes around p (clamped to the lattice) and their bilinear weights.
  void weights(cv::Point2f p, int idx[4], double w[4]) const;
  cv::Vec2d at(cv::Point2f p) const;
  // Per pixel of `area` (inside box), bilinearly from the nodes, then through `affine` (the
  // placement; identity: unplaced).
  void fill(cv::Rect area, cv::Mat2f& uv, const cv::Matx23d& affine = {1, 0, 0, 0, 1, 0}) const;
  // The bilinear interpolation from `coarse`'s nodes to this lattice's, 2 rows per node and 2
  // columns per coarse node (x and y apart).
  Eigen::SparseMatrix<double> basisFrom(const SpringLattice& coarse) const;
};

}  // namespace retexture
