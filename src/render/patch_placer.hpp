// SPDX-License-Identifier: GPL-3.0-or-later
// PatchPlacer: places quilt patches one at a time (match, seam cut, colour correction).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "render/overlap_matcher.hpp"
#include "render/quilt_canvas.hpp"
#include "render/seam_cut.hpp"
#include "retexture/status.hpp"

namespace retexture {

// One worker of SwatchSynthesizer: its scratch and its matcher's spectra are its own, so that
// two placers fill disjoint rows of one canvas at once.
class PatchPlacer {
 public:
  // tolerance, reconcile: SwatchOptions'.
  PatchPlacer(double tolerance, double reconcile);
  PatchPlacer(const PatchPlacer&) = delete;
  PatchPlacer& operator=(const PatchPlacer&) = delete;

  // The swatch (kept by reference count) and the patch side.
  void setSwatch(const cv::Mat3b& swatch, int side);
  // Places patch `id` with its top-left corner at canvas pixel `at`: taken from the swatch place
  // whose pixels best match what it overlaps (drawn among the near-best with rng), joined along
  // the minimum-error seam; placed says where it came from.
  Status place(cv::Point at, int id, cv::RNG& rng, QuiltCanvas& canvas, PatchPlacement& placed);

 private:
  // out = patch plus a smooth correction that cancels its low-frequency mismatch at the seam.
  void reconcile(const cv::Mat3b& patch, const cv::Mat1b& take, cv::Mat3b& out);
  // A swatch place for the patch, given the overlap mask (255 = placed texture) of its window.
  cv::Point choose(const cv::Mat3b& templ, const cv::Mat1b& overlap, cv::RNG& rng);

  double tolerance_, reconcile_;
  cv::Mat3b swatch_;
  int side_ = 0;
  SeamCut cut_;
  QuiltWindow window_;
  cv::Mat1b overlap_, take_;
  cv::Mat3b corrected_;
  OverlapMatcher matcher_;
  cv::Mat1f cost_;
  std::vector<cv::Point> candidates_;
};

}  // namespace retexture
