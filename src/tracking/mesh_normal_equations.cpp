// SPDX-License-Identifier: GPL-3.0-or-later
// MeshNormalEquations: the sparse Gauss-Newton system of per-node unknowns coupled by triangles.
#include "tracking/mesh_normal_equations.hpp"

#include <algorithm>
#include <set>

namespace retexture {

void MeshNormalEquations::setMesh(int nodes, const std::vector<cv::Vec3i>& triangles) {
  nodes_ = nodes;
  triangles_ = triangles;
  std::set<std::pair<int, int>> edgeSet;
  for (const cv::Vec3i& t : triangles)
    for (int e = 0; e < 3; ++e) {
      const int a = t[e], b = t[(e + 1) % 3];
      edgeSet.insert({std::min(a, b), std::max(a, b)});
    }
  edges_.assign(edgeSet.begin(), edgeSet.end());
  std::vector<Eigen::Triplet<double>> pattern;
  pattern.reserve((static_cast<size_t>(nodes) + 2 * edges_.size()) * K * K);
  auto block = [&](int a, int b) {
    for (int r = 0; r < K; ++r)
      for (int c = 0; c < K; ++c) pattern.emplace_back(K * a + r, K * b + c, 0.0);
  };
  for (int i = 0; i < nodes; ++i) block(i, i);
  for (const auto& e : edges_) {
    block(e.first, e.second);
    block(e.second, e.first);
  }
  h_.resize(K * nodes, K * nodes);
  h_.setFromTriplets(pattern.begin(), pattern.end());
  h_.makeCompressed();
  g_.setZero(K * nodes);
  auto slots = [&](int a, int b) {
    BlockSlots s;
    for (int c = 0; c < K; ++c) s[c] = index(K * a, K * b + c);
    return s;
  };
  diagonalSlots_.resize(nodes);
  for (int i = 0; i < nodes; ++i) diagonalSlots_[i] = slots(i, i);
  edgeSlots_.resize(edges_.size());
  for (size_t e = 0; e < edges_.size(); ++e) {
    const int i = edges_[e].first, j = edges_[e].second;
    edgeSlots_[e] = {slots(i, i), slots(j, j), slots(i, j), slots(j, i)};
  }
  triangleSlots_.resize(triangles.size());
  for (size_t t = 0; t < triangles.size(); ++t)
    for (int m = 0; m < 3; ++m)
      for (int n = 0; n < 3; ++n)
        triangleSlots_[t][3 * m + n] = slots(triangles[t][m], triangles[t][n]);
  analysed_ = false;
}

int MeshNormalEquations::index(int row, int col) const {
  const int* begin = h_.innerIndexPtr() + h_.outerIndexPtr()[col];
  const int* end = h_.innerIndexPtr() + h_.outerIndexPtr()[col + 1];
  return static_cast<int>(std::lower_bound(begin, end, row) - h_.innerIndexPtr());
}

void MeshNormalEquations::clear() {
  std::fill(h_.valuePtr(), h_.valuePtr() + h_.nonZeros(), 0.0);
  g_.setZero();
}

void MeshNormalEquations::addTriangle(int t, const TriangleBlock& h,
                                      const std::array<double, kTri>& g) {
  double* v = h_.valuePtr();
  const std::array<BlockSlots, 9>& slots = triangleSlots_[t];
  for (int m = 0; m < 3; ++m)
    for (int n = 0; n < 3; ++n)
      for (int c = 0; c < K; ++c) {
        double* col = v + slots[3 * m + n][c];
        const double* src = h.data() + (K * m) * kTri + K * n + c;
        for (int r = 0; r < K; ++r) col[r] += src[r * kTri];
      }
  for (int m = 0; m < 3; ++m)
    for (int r = 0; r < K; ++r) g_[K * triangles_[t][m] + r] += g[K * m + r];
}

void MeshNormalEquations::addEdgeSmoothness(int k, double w, const std::vector<double>& value) {
  double* v = h_.valuePtr();
  for (size_t e = 0; e < edges_.size(); ++e) {
    const int i = edges_[e].first, j = edges_[e].second;
    const std::array<BlockSlots, 4>& s = edgeSlots_[e];
    v[s[0][k] + k] += w;
    v[s[1][k] + k] += w;
    v[s[2][k] + k] -= w;
    v[s[3][k] + k] -= w;
    const double diff = value[i] - value[j];
    g_[K * i + k] -= w * diff;
    g_[K * j + k] += w * diff;
  }
}

void MeshNormalEquations::addDiagonal(int node, int k, double w, double offsetFromTarget) {
  h_.valuePtr()[diagonalSlots_[node][k] + k] += w;
  g_[K * node + k] -= w * offsetFromTarget;
}

double MeshNormalEquations::meanDiagonal(int k) const {
  if (nodes_ == 0) return 0.0;
  double sum = 0.0;
  for (int i = 0; i < nodes_; ++i) sum += h_.valuePtr()[diagonalSlots_[i][k] + k];
  return sum / nodes_;
}

bool MeshNormalEquations::solve(Eigen::VectorXd& d) {
  if (!analysed_) {
    solver_->analyzePattern(h_);
    analysed_ = true;
  }
  solver_->factorize(h_);
  if (solver_->info() != Eigen::Success) return false;
  d = solver_->solve(g_);
  return solver_->info() == Eigen::Success;
}

}  // namespace retexture
