// SPDX-License-Identifier: GPL-3.0-or-later
// SeamBlender: gradient-domain blending of a quilted texture's patch seams.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "render/quilt_canvas.hpp"
#include "retexture/status.hpp"

namespace retexture {

// What a graph cut cannot hide (in a smooth texture every seam leaves some step) is removed in
// the gradient domain, as in gradient-domain stitching (Levin et al. 2004; Agarwala et al. 2004,
// "Interactive digital photomontage"): the texture is solved for whose neighbour differences are
// its own, except across a seam, where they are one of the two patches' own differences there.
// The least-squares solution is a Poisson equation for the correction; on a wrapping
// canvas the Laplacian is diagonal in the DFT, otherwise (Neumann) in the DCT, so it is one
// exact solve per channel rather than an iteration. It is screened (Bhat et al. 2008,
// "Fourier analysis of the 2D screened Poisson equation"): a small pull of the correction to
// zero keeps each seam's correction within a few reach of it; unscreened, the mismatches of
// thousands of seams add up to blotches of light and dark across the texture.
class SeamBlender {
 public:
  // reach: px over which a seam's correction decays (the screen is 1 / reach^2).
  explicit SeamBlender(double reach = 8.0) : reach_(reach) {}

  // canvas: the quilt, labels: the patch index per canvas pixel (-1 = none), patches: indexed by
  // label, side: the patches' side, wrap: the canvas wraps around (pairs across its edges).
  Status blend(const cv::Mat3b& swatch, int side, const std::vector<PatchPlacement>& patches,
               const cv::Mat1i& labels, bool wrap, cv::Mat3b& canvas);

 private:
  // The divergence of the seams' gradient corrections, per channel, into div_ (already sized).
  void divergence(const cv::Mat3b& swatch, int side, const std::vector<PatchPlacement>& patches,
                  const cv::Mat1i& labels, bool wrap, const cv::Mat3b& canvas);
  // div_[c] := the correction whose Laplacian it is (periodic or Neumann).
  void solve(bool wrap);
  // inverse_ := 1 / the Laplacian's eigenvalues, laid out as solve()'s spectra are.
  void inverseEigenvalues(cv::Size size, bool wrap);

  cv::Mat1f div_[3];
  cv::Mat spectrum_[3];
  double reach_;
  cv::Mat1f inverse_;
  bool inverseWrap_ = false;
};

}  // namespace retexture
