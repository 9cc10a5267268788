// SPDX-License-Identifier: GPL-3.0-or-later
// UvMap: per-pixel texture coordinates over a box of the frame, with the region's coverage.
#pragma once

#include <opencv2/core.hpp>

namespace retexture {

struct UvMap {
  cv::Rect box;  // in frame coordinates
  cv::Mat2f uv;  // box-sized; texture px (u, v). Valid (extrapolated) outside the region too
  cv::Mat1b
      coverage;  // box-sized; 255 = region, 0 = outside, in between = partial (feathered edge)

  // The texture placement's centre c in unplaced coordinates (see PoissonMapper): with it a new
  // placement can be applied to uv without solving again.
  cv::Point2d placementCentre;

  bool empty() const { return box.empty(); }
};

}  // namespace retexture
