// SPDX-License-Identifier: GPL-3.0-or-later
// ScreenedSolver: (lambda L + diag(c)) X = B on a mesh graph, two right-hand sides, every frame.
#pragma once

#include <Eigen/Core>
#include <Eigen/Sparse>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

namespace retexture {

struct ScreenedSolverStats {
  bool refactored = false;  // this solve factorised the system anew
  int iterations = 0;       // conjugate-gradient iterations on the kept factorisation
};

// The MotionSmoother's system changes from frame to frame only in its diagonal, where the
// confidences of a few nodes flip. Factorising it anew every frame was most of the stabiliser's
// cost at 720p. Instead the factorisation of one frame's system preconditions conjugate gradients
// on the next frames' systems. A difference of a few diagonal entries leaves the preconditioned
// system the identity plus a low-rank term, so CG converges in a few iterations, each one solve
// with the kept factor. When too many confidences have changed, or CG does not converge, the
// system is factorised again.
class ScreenedSolver {
 public:
  // Undirected edges (i, j) of a graph of `nodes` nodes; lambda > 0 is the edge weight. The
  // sparsity pattern and its fill-reducing ordering are computed here, once per mesh.
  void setGraph(const std::vector<std::pair<int, int>>& edges, int nodes, double lambda);

  // Solves (lambda L + diag(c + ridge)) x = rhs, all in node order, with x within `tolerance` of
  // the exact solution (in the units of x). A tiny ridge keeps the system definite where a whole
  // patch has zero confidence. False when the graph is unset, the sizes differ or the
  // factorisation fails.
  bool solve(const std::vector<float>& c, const std::vector<cv::Point2d>& rhs,
             std::vector<cv::Point2d>& x, ScreenedSolverStats* stats = nullptr);

  // Factorises the system for confidences c now, so that the solves of the next frames start from
  // it: a new mesh's first frame then iterates instead of factorising. False as for solve().
  bool factorise(const std::vector<float>& c);

  static constexpr double kRidge = 1e-6;
  // On z = M^-1 r, CG's estimate of the error in x; adding z at the end leaves a fraction of it.
  static constexpr double kTolerance = 5e-3;
  // Past this fraction of changed confidences the kept factor is a poor preconditioner.
  static constexpr double kMaxChangedFraction = 0.5;
  static constexpr int kMaxIterations = 8;

 private:
  bool refactor(const std::vector<float>& c);
  void setDiagonal(const std::vector<float>& c);
  // z = M^-1 r with the kept factor M = L D L^T, both columns at once.
  void precondition(const std::vector<Eigen::Vector2d>& r, std::vector<Eigen::Vector2d>& z) const;
  // y = A x with the current system (upper triangle stored).
  void multiply(const std::vector<Eigen::Vector2d>& x, std::vector<Eigen::Vector2d>& y) const;

  int nodes_ = 0;
  // Upper triangle of lambda * L + diag(c + ridge), rows in a fill-reducing order; only the
  // diagonal changes per frame.
  Eigen::SparseMatrix<double> system_;
  std::vector<int> order_;         // node -> row of system_
  std::vector<double> degree_;     // lambda * node degree, per row
  std::vector<double*> diagonal_;  // per row, into system_'s values
  std::vector<float> factored_;    // the confidences the kept factor was computed with
  bool analysed_ = false, factorised_ = false;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>>
      ldlt_;
  Eigen::VectorXd inverseD_;  // 1 / D of the kept factor: multiplies, not divisions, per solve
  // Per-solve scratch in row order, kept to avoid reallocating.
  std::vector<Eigen::Vector2d> b_, x_, r_, z_, p_, q_;
};

}  // namespace retexture
