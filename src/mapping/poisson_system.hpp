// SPDX-License-Identifier: GPL-3.0-or-later
// PoissonSystem: the sparse normal equations of Guo et al. eq. 8 over a region's pixels.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <opencv2/core.hpp>

#include "mapping/poisson_mapper.hpp"
#include "mesh/mesh.hpp"
#include "retexture/status.hpp"

namespace retexture {

// The unknowns are displacements d = (û - u0, v̂ - v0) from the flat layout u0 = x - x_min,
// v0 = y - y_min, one per region pixel that is not fixed. Working with displacements is the same
// system as the one in û, v̂ (the flat layout is subtracted on both sides), but its right-hand side
// holds only the image-induced part, so the relative tolerance measures what matters and a flat
// image gives b = 0 and d = 0 exactly. A zero initial guess is the initial guess û = u0.
//
// Per 4-neighbour edge q -> p between region pixels (p is the right / lower one) the target of
// d_p - d_q is the eq. 2-5 offset minus the flat step of u0 (v0):
//   horizontal: du = sqrt(1 + (k1 I_x)^2) - 1,  dv = sqrt(1 + (k2 I_x)^2) - 1
//   vertical:   du = sqrt(1 + (k2 I_y)^2) - 1,  dv = sqrt(1 + (k1 I_y)^2) - 1
// (I_x, I_y: backward differences at p, I = luma / 255). The flat steps are constant, so their
// divergence is zero and the interior equations are eq. 9, Δu = div D_u, literally. Minimising
// the sum of squared edge errors gives L d = b with L the graph Laplacian of the region (missing
// neighbours outside the outline give the natural Neumann condition) and
//   b_p = sum(targets into p) - sum(targets out of p) + sum(fixed neighbours' d).
// Fixed pixels carry eq. 7: du = sqrt(1 + (k1 I_x)^2) - 1, dv = sqrt(1 + (k1 I_y)^2) - 1.
class PoissonSystem {
 public:
  static constexpr int kOutside = -1;  // index() value outside the region
  static constexpr int kFixed = -2;    // index() value of a Dirichlet pixel

  using Rhs = Eigen::Matrix<double, Eigen::Dynamic, 2>;

  // Validates the inputs, picks the Dirichlet pixels (mesh edges in MeshEdges mode, plus one anchor
  // pixel nearest the centroid of every 4-connected part of the region that has none) and
  // assembles L and b.
  Status build(const cv::Mat1b& luma, const cv::Mat1b& mask, const Mesh& mesh,
               const PoissonOptions& options);

  const cv::Rect& bbox() const { return bbox_; }  // the region's bounding box, frame px
  const cv::Mat1i& index() const { return index_; }  // bbox-sized: unknown index or kOutside/kFixed
  const Eigen::SparseMatrix<double>& matrix() const { return matrix_; }  // L, full (both halves)
  const Rhs& rhs() const { return rhs_; }                                // b: du, dv columns
  int unknowns() const { return static_cast<int>(rhs_.rows()); }

  // Conjugate gradients on both columns of b (initial guess 0, i.e. û = u0), with the options'
  // tolerance and iteration limit; an error if either column does not converge. Fills report's
  // iterations (max) and residual (max |L x - b| / |b|, computed after the solve).
  Status solve(const PoissonOptions& options, Rhs& x, SolveReport& report) const;

  // The displacement field over the bbox: fixed values, the solution x (unknowns x 2) at the
  // unknowns, 0 outside the region.
  cv::Mat2d displacement(const Rhs& x) const;

 private:
  Status markMeshEdges(const Mesh& mesh);
  void fix(int i, int j);  // makes bbox pixel (i, j) a Dirichlet pixel with its eq. 7 value
  void anchorFreeParts();
  void assemble();

  cv::Rect bbox_;
  cv::Mat1b region_;     // bbox-sized copy of mask != 0
  cv::Mat1s dx_, dy_;    // bbox-sized backward luma differences (0 at the image's first column/row)
  cv::Mat1i index_;
  cv::Mat2d fixed_;      // bbox-sized eq. 7 displacement (valid where index_ == kFixed)
  double lut1_[511];     // sqrt(1 + (k1 d / 255)^2) - 1 for d = -255..255
  double lut2_[511];     // same with k2
  Eigen::SparseMatrix<double> matrix_;
  Rhs rhs_;
};

}  // namespace retexture
