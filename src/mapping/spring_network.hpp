// SPDX-License-Identifier: GPL-3.0-or-later
// SpringNetwork: Fang & Hart's rectilinear spring model, solved by Gauss-Newton on Eigen.
#pragma once

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <opencv2/core.hpp>
#include <vector>

namespace retexture {

// A point of the texture held at a place: sum_k w[k] U[node[k]] = target (a feature point,
// Fang & Hart sec. III-C, or its tapered neighbourhood), with energy weight * |residual|^2.
struct SpringAnchor {
  int node[4] = {0, 0, 0, 0};
  double w[4] = {0, 0, 0, 0};
  cv::Vec2d target;
  double weight = 0.0;
};

// Nodes on a rows x cols lattice; springs join each node to its right, lower and both diagonal
// neighbours (axis springs alone let a cell shear freely). A spring's rest length is the surface
// length of its screen vector, ||P(X_j - X_i)||, P projecting through the springs' averaged
// normal N_ij; the unknowns are the nodes' texture coordinates U. That is the paper's energy
// E_ij = (||P(X_i - X_j)|| - l)^2 with the roles of the two spaces swapped: the lattice is fixed
// on the surface as the frame shows it and the texture moves, so the map is read directly per
// pixel and the normals are sampled where the nodes are, with no re-sampling as they move.
class SpringNetwork {
 public:
  void setLattice(int rows, int cols);
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  int nodes() const { return rows_ * cols_; }
  int index(int r, int c) const { return r * cols_ + c; }

  // Rest lengths from the nodes' screen positions and the normal field; springs with an end
  // outside the region (inside[i] == 0) get `outsideWeight` so that the extrapolated map follows
  // the region rather than holding it.
  // normals: one per node (unit, z to the viewer).
  void setRestLengths(const std::vector<cv::Point2f>& screen, const std::vector<cv::Vec3d>& normals,
                      const std::vector<uint8_t>& inside, double outsideWeight);

  // `iterations` Gauss-Newton steps on U (one per node). With `basis` (2 nodes x 2 params,
  // U = basis * p + offset) the parameters are p: the coarse lattice's affine interpolation,
  // the energy still measured on every spring (the paper's coarse grid solution). Returns the
  // final energy.
  double solve(std::vector<cv::Vec2d>& u, const std::vector<SpringAnchor>& anchors, int iterations,
               const Eigen::SparseMatrix<double>* basis = nullptr);
  double energy(const std::vector<cv::Vec2d>& u, const std::vector<SpringAnchor>& anchors) const;

  struct Spring {
    int a, b;
    double rest, weight;
  };
  // The springs as set (for a solver comparison: tests/bench/spring_solver_bench.cpp).
  const std::vector<Spring>& springs() const { return springs_; }

 private:
  void buildPattern();
  // Gauss-Newton normal equations at u into hessian_ (values only) and gradient_.
  void assemble(const std::vector<cv::Vec2d>& u, const std::vector<SpringAnchor>& anchors);
  void addBlock(int a, int b, double w, const cv::Matx22d& m);

  int rows_ = 0, cols_ = 0;
  std::vector<Spring> springs_;
  Eigen::SparseMatrix<double> hessian_;  // pattern fixed by the lattice
  Eigen::VectorXd gradient_;
  // For each ordered node pair (a, b) in the pattern, the value offset of its 2x2 block's (0, 0)
  // entry per column: block entries at offsets[col] + row.
  std::vector<std::vector<std::pair<int, int>>> blockStart_;  // per node a: (b, offset of col 2b)
};

}  // namespace retexture
