// SPDX-License-Identifier: GPL-3.0-or-later
// ScreenedSolver: (lambda L + diag(c)) X = B on a mesh graph, two right-hand sides, every frame.
#include "tracking/screened_solver.hpp"

#include <Eigen/OrderingMethods>
#include <algorithm>
#include <cmath>

namespace retexture {
namespace {

using Vec = std::vector<Eigen::Vector2d>;

// Column-wise dot products of two n x 2 blocks.
Eigen::Vector2d dot(const Vec& a, const Vec& b) {
  Eigen::Vector2d s = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < a.size(); ++i) s += a[i].cwiseProduct(b[i]);
  return s;
}

double maxAbs(const Vec& a) {
  double m = 0;
  for (const Eigen::Vector2d& v : a) m = std::max(m, v.cwiseAbs().maxCoeff());
  return m;
}

// num / den per column, or 0 where a column has already converged exactly.
Eigen::Vector2d ratio(const Eigen::Vector2d& num, const Eigen::Vector2d& den) {
  return Eigen::Vector2d(den.x() != 0.0 ? num.x() / den.x() : 0.0,
                         den.y() != 0.0 ? num.y() / den.y() : 0.0);
}

}  // namespace

void ScreenedSolver::setGraph(const std::vector<std::pair<int, int>>& edges, int nodes,
                              double lambda) {
  nodes_ = std::max(nodes, 0);
  analysed_ = factorised_ = false;
  factored_.clear();
  diagonal_.clear();
  if (nodes_ == 0) return;
  std::vector<double> degree(nodes_, 0.0);
  for (const auto& [a, b] : edges) {
    degree[a] += lambda;
    degree[b] += lambda;
  }
  // The fill-reducing (AMD) ordering of the full pattern, applied to the stored system itself:
  // the factorisation then runs in place with the natural ordering, without a permuted copy.
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(2 * edges.size() + nodes_);
  for (const auto& [a, b] : edges) {
    triplets.emplace_back(a, b, 1.0);
    triplets.emplace_back(b, a, 1.0);
  }
  for (int i = 0; i < nodes_; ++i) triplets.emplace_back(i, i, 1.0);
  Eigen::SparseMatrix<double> pattern(nodes_, nodes_);
  pattern.setFromTriplets(triplets.begin(), triplets.end());
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse;
  Eigen::AMDOrdering<int>()(pattern, inverse);
  order_.resize(nodes_);
  for (int i = 0; i < nodes_; ++i) order_[inverse.indices()[i]] = i;

  triplets.clear();
  for (const auto& [a, b] : edges)
    triplets.emplace_back(std::min(order_[a], order_[b]), std::max(order_[a], order_[b]), -lambda);
  degree_.resize(nodes_);
  for (int i = 0; i < nodes_; ++i) {
    degree_[order_[i]] = degree[i];
    triplets.emplace_back(order_[i], order_[i], degree[i] + 1.0);
  }
  system_.resize(nodes_, nodes_);
  system_.setFromTriplets(triplets.begin(), triplets.end());
  system_.makeCompressed();
  diagonal_.resize(nodes_);
  for (int r = 0; r < nodes_; ++r) diagonal_[r] = &system_.coeffRef(r, r);
  ldlt_.analyzePattern(system_);
  analysed_ = ldlt_.info() == Eigen::Success;
}

void ScreenedSolver::setDiagonal(const std::vector<float>& c) {
  for (int i = 0; i < nodes_; ++i) {
    const int r = order_[i];
    *diagonal_[r] = degree_[r] + c[i] + kRidge;
  }
}

bool ScreenedSolver::factorise(const std::vector<float>& c) {
  if (!analysed_ || static_cast<int>(c.size()) != nodes_) return false;
  setDiagonal(c);
  return refactor(c);
}

bool ScreenedSolver::refactor(const std::vector<float>& c) {
  ldlt_.factorize(system_);
  factorised_ = ldlt_.info() == Eigen::Success;
  if (!factorised_) return false;
  factored_ = c;
  inverseD_ = ldlt_.vectorD().cwiseInverse();
  return true;
}

void ScreenedSolver::precondition(const Vec& r, Vec& z) const {
  // L is unit lower triangular, its strict lower part stored by columns; both right-hand sides
  // go through it together, which halves the index traffic of a column-by-column solve. Raw
  // restrict pointers let the compiler keep z's base and each column's end in registers: through
  // the vector, every store might have changed them.
  const Eigen::SparseMatrix<double>& l = ldlt_.matrixL().nestedExpression();
  const int* __restrict start = l.outerIndexPtr();
  const int* __restrict row = l.innerIndexPtr();
  const double* __restrict value = l.valuePtr();
  const double* __restrict inverseD = inverseD_.data();
  z = r;
  Eigen::Vector2d* __restrict y = z.data();
  // Forward: L y = r, then y /= D as each entry becomes final.
  for (int j = 0; j < nodes_; ++j) {
    const Eigen::Vector2d yj = y[j];
    const int end = start[j + 1];
    for (int p = start[j]; p < end; ++p) y[row[p]] -= value[p] * yj;
    y[j] = yj * inverseD[j];
  }
  // Backward: L^T z = y. Two partial sums halve the chain of dependent subtractions per column.
  for (int j = nodes_ - 1; j >= 0; --j) {
    Eigen::Vector2d even = y[j], odd = Eigen::Vector2d::Zero();
    const int end = start[j + 1];
    int p = start[j];
    for (; p + 1 < end; p += 2) {
      even -= value[p] * y[row[p]];
      odd -= value[p + 1] * y[row[p + 1]];
    }
    if (p < end) even -= value[p] * y[row[p]];
    y[j] = even + odd;
  }
}

void ScreenedSolver::multiply(const Vec& x, Vec& y) const {
  const int* start = system_.outerIndexPtr();
  const int* row = system_.innerIndexPtr();
  const double* value = system_.valuePtr();
  y.assign(nodes_, Eigen::Vector2d::Zero());
  for (int j = 0; j < nodes_; ++j) {
    Eigen::Vector2d yj = y[j];
    for (int p = start[j]; p < start[j + 1]; ++p) {
      const int i = row[p];
      yj += value[p] * x[i];
      if (i != j) y[i] += value[p] * x[j];
    }
    y[j] = yj;
  }
}

bool ScreenedSolver::solve(const std::vector<float>& c, const std::vector<cv::Point2d>& rhs,
                           std::vector<cv::Point2d>& x, ScreenedSolverStats* stats) {
  ScreenedSolverStats local;
  ScreenedSolverStats& s = stats ? *stats : local;
  s = {};
  const int n = nodes_;
  if (!analysed_ || static_cast<int>(c.size()) != n || static_cast<int>(rhs.size()) != n)
    return false;
  setDiagonal(c);
  int changed = 0;
  b_.resize(n);
  for (int i = 0; i < n; ++i) {
    b_[order_[i]] = Eigen::Vector2d(rhs[i].x, rhs[i].y);
    changed += factorised_ && c[i] != factored_[i];
  }
  const bool stale = !factorised_ || changed > kMaxChangedFraction * n;
  if (stale) {
    if (!refactor(c)) return false;
    s.refactored = true;
  }
  precondition(b_, x_);  // exact when the kept factor is this system's own
  if (!stale && changed > 0) {
    // Preconditioned conjugate gradients, one recursion per column. z = M^-1 r estimates the
    // error of x, since M is close to the system. M x = b, so b - A x = (M - A) x: only the
    // changed diagonal entries contribute.
    r_.resize(n);
    for (int i = 0; i < n; ++i) {
      const int r = order_[i];
      r_[r] = (static_cast<double>(factored_[i]) - c[i]) * x_[r];
    }
    precondition(r_, z_);
    Eigen::Vector2d rz = dot(r_, z_);
    p_.assign(n, Eigen::Vector2d::Zero());
    Eigen::Vector2d beta = Eigen::Vector2d::Zero();
    while (maxAbs(z_) > kTolerance) {
      if (s.iterations == kMaxIterations) {
        // Not converging: the kept factor is too far from this system.
        if (!refactor(c)) return false;
        s.refactored = true;
        precondition(b_, x_);
        break;
      }
      ++s.iterations;
      for (int i = 0; i < n; ++i) p_[i] = z_[i] + beta.cwiseProduct(p_[i]);
      multiply(p_, q_);
      const Eigen::Vector2d alpha = ratio(rz, dot(p_, q_));
      for (int i = 0; i < n; ++i) {
        x_[i] += alpha.cwiseProduct(p_[i]);
        r_[i] -= alpha.cwiseProduct(q_[i]);
      }
      precondition(r_, z_);
      const Eigen::Vector2d next = dot(r_, z_);
      beta = ratio(next, rz);
      rz = next;
    }
    // z estimates the error left in x: adding it is one more preconditioned Richardson step,
    // which leaves a small fraction of the tolerance.
    if (!s.refactored)
      for (int i = 0; i < n; ++i) x_[i] += z_[i];
  }
  x.resize(n);
  for (int i = 0; i < n; ++i) x[i] = cv::Point2d(x_[order_[i]].x(), x_[order_[i]].y());
  return true;
}

}  // namespace retexture
