// SPDX-License-Identifier: GPL-3.0-or-later
// ShadeField: the surface's shading in the frame, as the ratio of its luma to an albedo estimate.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace retexture {

class ShadeField {
 public:
  // Intrinsic split of the region's luma (RotoTexture: image brightness modulates the diffuse
  // reflection). luma and coverage are box-sized (8-bit, coverage 0-255); black is the luma code
  // of black (16 for limited range, else 0). The diffuse shading is the coverage-weighted
  // Gaussian low-pass of the luma inside the region (sigma about 2 px, computed at half
  // resolution): it keeps folds and the fall-off towards the sides but not a fine print or
  // weave, and no background leaks in at the outline. The albedo is a robust mean: the median
  // of that low-pass over the region, so gain() is 1 where the surface is as bright as usual.
  // Luma above the 97th percentile of the low-pass is highlight (sheen, specular), added rather
  // than multiplied: the gain is capped there and highlight() gives the luma above it.
  void estimate(const cv::Mat1b& luma, const cv::Mat1b& coverage, int black);

  bool valid() const { return albedo_ > 0.f; }
  // Row y of the box-sized gain, diffuse shade / albedo, into out[0, box width): the half-size
  // field brought up with cv::resize's INTER_LINEAR weights at exactly 2x, a strip at a time where
  // it is used, so that no box-sized float image is written and read back (0.15 ms at 720p). An
  // odd last row or column takes its neighbour's gain. `scratch` grows to half the box's width.
  // out = offset + scale * gain, e.g. the compositor's texture factor m + (1 - m) gain.
  void gainRow(int y, float* out, std::vector<float>& scratch, float scale = 1.f,
               float offset = 0.f) const;
  // The whole box-sized gain, row by row (for tests and diagnostics).
  cv::Mat1f gain() const;
  float albedo() const { return albedo_; }  // black-relative luma of the albedo
  // Black-relative luma y above the diffuse fit's knee, 0 below it.
  float highlight(float y) const { return y > knee_ ? y - knee_ : 0.f; }
  float knee() const { return knee_; }  // black-relative

 private:
  // One band of half rows [j0, j1) of estimate(): its ring of rows and its level histograms.
  struct Band {
    std::vector<float> rows;  // kept across frames
    int hist[4][256];
    int total = 0;
  };
  void estimateBand(const cv::Mat1b& luma, const cv::Mat1b& coverage, float black, int j0, int j1,
                    Band& band);

  cv::Mat1f smooth_;         // the half-size low-pass, then the half-size gain
  std::vector<Band> bands_;  // one per chunk of estimate()'s rows
  cv::Size box_;
  float albedo_ = 0.f, knee_ = 0.f;
};

}  // namespace retexture
