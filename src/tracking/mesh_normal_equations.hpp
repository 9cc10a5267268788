// SPDX-License-Identifier: GPL-3.0-or-later
// MeshNormalEquations: the sparse Gauss-Newton system of per-node unknowns coupled by triangles.
#pragma once

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

namespace retexture {

// K unknowns per node (dense registration: x, y, gain, bias). Pixels couple the three nodes of a
// triangle, the regularisers couple the two nodes of an edge, so the pattern is the mesh's
// 1-ring graph in KxK blocks. It is built and analysed (ordering, elimination tree) once per mesh;
// each Gauss-Newton step only refills the values and factorises again.
class MeshNormalEquations {
 public:
  static constexpr int K = 4;
  static constexpr int kTri = 3 * K;
  using TriangleBlock = std::array<double, kTri * kTri>;  // row-major, full

  void setMesh(int nodes, const std::vector<cv::Vec3i>& triangles);
  int nodes() const { return nodes_; }

  // Starts a new system: every value and the right-hand side to zero.
  void clear();
  // Adds a triangle's 12x12 block and 12-vector, ordered node-major as in the triangle.
  void addTriangle(int t, const TriangleBlock& h, const std::array<double, kTri>& g);
  // Adds w * (u_i - u_j)^2 for unknown k of every edge (i, j): a graph-Laplacian regulariser.
  // value[i] is the current value of u at node i relative to its reference, so the right-hand side
  // gets the Laplacian's pull back towards the reference.
  void addEdgeSmoothness(int k, double w, const std::vector<double>& value);
  // Adds w * (u_i - target_i)^2 for unknown k of node i: a prior, and damping.
  void addDiagonal(int node, int k, double w, double offsetFromTarget);
  // The mean diagonal entry of unknown k over the nodes: the scale regularisers are set against.
  double meanDiagonal(int k) const;

  // Solves H d = g; false if the factorisation failed.
  bool solve(Eigen::VectorXd& d);

 private:
  int index(int row, int col) const;  // value slot of (row, col) in the pattern

  int nodes_ = 0;
  std::vector<cv::Vec3i> triangles_;
  Eigen::SparseMatrix<double> h_;
  Eigen::VectorXd g_;
  // Within column K*b + c, the rows K*a .. K*a + K-1 of a block are contiguous: a block is found
  // by the slot of its first row in each of its K columns.
  using BlockSlots = std::array<int, K>;
  std::vector<std::array<BlockSlots, 9>> triangleSlots_;  // per triangle, node pair (m, n)
  std::vector<std::pair<int, int>> edges_;
  std::vector<std::array<BlockSlots, 4>> edgeSlots_;  // blocks (i, i), (j, j), (i, j), (j, i)
  std::vector<BlockSlots> diagonalSlots_;             // block (i, i)
  // Held by pointer: Eigen's solvers cannot move, and a key frame's state is built aside and
  // moved into the engine.
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> solver_ =
      std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>();
  bool analysed_ = false;
};

}  // namespace retexture
