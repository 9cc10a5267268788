// SPDX-License-Identifier: GPL-3.0-or-later
// TrajectorySmoother: the banded normal equations (C + lambda D2' D2) x = C p, solved by LDL'.
#include "engine/trajectory_smoother.hpp"

#include <Eigen/Sparse>

namespace retexture {

void TrajectorySmoother::smooth(std::vector<cv::Point2f>& positions,
                                const std::vector<uint8_t>& pinned) const {
  const int n = static_cast<int>(positions.size());
  if (n < 3 || lambda_ <= 0.0) return;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(n) * 9);
  Eigen::MatrixX2d rhs(n, 2);
  for (int t = 0; t < n; ++t) {
    const double c = !pinned.empty() && pinned[t] ? kPinned : 1.0;
    entries.emplace_back(t, t, c);
    rhs(t, 0) = c * positions[t].x;
    rhs(t, 1) = c * positions[t].y;
  }
  // D2' D2: every second difference (t-1, t, t+1) with weights (1, -2, 1).
  const double w[3] = {1.0, -2.0, 1.0};
  for (int t = 1; t + 1 < n; ++t)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) entries.emplace_back(t - 1 + a, t - 1 + b, lambda_ * w[a] * w[b]);
  Eigen::SparseMatrix<double> m(n, n);
  m.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(m);
  if (solver.info() != Eigen::Success) return;
  const Eigen::MatrixX2d x = solver.solve(rhs);
  if (solver.info() != Eigen::Success) return;
  for (int t = 0; t < n; ++t)
    positions[t] = cv::Point2f(static_cast<float>(x(t, 0)), static_cast<float>(x(t, 1)));
}

}  // namespace retexture
