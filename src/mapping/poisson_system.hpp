// SPDX-License-Identifier: GPL-3.0-or-later
// PoissonSystem: the sparse normal equations of Guo et al. eq. 8 over a region's pixels.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <opencv2/core.hpp>
#include <unordered_map>
#include <utility>
#include <vector>

#include "mapping/poisson_mapper.hpp"
#include "mesh/mesh.hpp"
#include "retexture/status.hpp"

namespace retexture {

// The unknowns are displacements d = (û - u0, v̂ - v0) from the flat layout u0 = x - x_min,
// v0 = y - y_min, one per region pixel that is not fixed. This is the system in û, v̂ with the
// flat layout subtracted on both sides (L û = b_û  <=>  L d = b_û - L u0 = b), so CG from d = 0 is
// CG from û = u0; the subtraction is done exactly in the assembly instead of in floating point on
// coordinates of hundreds of px, and a flat image gives b = 0 and d = 0 exactly. The tolerance is
// the relative residual of the û system, |L û - b_û| / |b_û| = |L d - b| / |b_û|.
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
  // assembles L and b. Each part of the region is its own system with its own gauge: mesh-edge
  // pixels pin a part to eq. 7 about the flat layout, an anchor only fixes L's null space (see
  // centreAnchoredParts).
  Status build(const cv::Mat1b& luma, const cv::Mat1b& mask, const Mesh& mesh,
               const PoissonOptions& options);

  const cv::Rect& bbox() const { return bbox_; }     // the region's bounding box, frame px
  const cv::Mat1i& index() const { return index_; }  // bbox-sized: unknown index or kOutside/kFixed
  // L, symmetric: only its lower triangle is stored (use selfadjointView<Eigen::Lower>()).
  const Eigen::SparseMatrix<double>& matrix() const { return matrix_; }
  const Rhs& rhs() const { return rhs_; }  // b: du, dv columns
  int unknowns() const { return static_cast<int>(rhs_.rows()); }

  // Conjugate gradients on both columns of b (initial guess 0, i.e. û = u0), with the options'
  // tolerance and iteration limit; an error if either column does not converge. Fills report's
  // iterations (max) and residual (max |L x - b| / |b_û|, computed after the solve). Throws only
  // std::bad_alloc.
  Status solve(const PoissonOptions& options, Rhs& x, SolveReport& report) const;

  // Shifts the solution of every anchored part (one without mesh-edge pixels) so that its mean
  // displacement is zero: its mean coordinate is then the flat layout's at its centroid, what
  // the key frame's image-plane placement gives there. The flat layout runs on across the gaps
  // between parts, so parts of one surface split by an occluder (a shirt on both sides of a tie)
  // continue each other's coordinates, as a single anchor pixel with its eq. 7 value would not:
  // the displacement integrated from it drifts across the part. Parts of one pixel stay as they
  // are. Call after solve(), before displacementAt().
  void centreAnchoredParts(Rhs& x);

  // The displacement (du, dv) of bbox pixel (row i, column j) given the solution x (unknowns x 2):
  // x at an unknown, eq. 7 at a fixed pixel (plus its part's shift at an anchor), 0 outside.
  cv::Vec2d displacementAt(const Rhs& x, int i, int j) const {
    const int k = index_(i, j);
    if (k >= 0) return {x(k, 0), x(k, 1)};
    if (k != kFixed) return cv::Vec2d(0.0, 0.0);
    if (anchorShift_.empty()) return fixedValue(i, j);
    const auto it = anchorShift_.find(i * bbox_.width + j);
    return it == anchorShift_.end() ? fixedValue(i, j) : fixedValue(i, j) + it->second;
  }

  // The eq. 7 displacement of bbox pixel (row i, column j).
  cv::Vec2d fixedValue(int i, int j) const;

 private:
  Status markMeshEdges(const Mesh& mesh);
  void anchorFreeParts(const cv::Mat1b& region);
  void assemble();

  cv::Rect bbox_;
  // Anchored parts (see anchorFreeParts): 4-connected labels over the bbox (kept only when there
  // is an anchor), each anchor's bbox pixel and label, and after centring each anchor's shift by
  // its bbox offset i * width + j.
  cv::Mat1i parts_;
  std::vector<std::pair<cv::Point, int>> anchors_;
  std::unordered_map<int, cv::Vec2d> anchorShift_;
  cv::Mat1b luma_;  // the frame (a header); differences are read from it, not stored
  cv::Mat1i index_;
  double lut1_[511];  // sqrt(1 + (k1 d / 255)^2) - 1 for d = -255..255
  double lut2_[511];  // same with k2
  Eigen::SparseMatrix<double> matrix_;
  Rhs rhs_;
  double absNorm2_[2] = {0.0, 0.0};  // |b|^2 of the û and v̂ forms (what the tolerance refers to)
};

}  // namespace retexture
