// SPDX-License-Identifier: GPL-3.0-or-later
// SurfaceLookup: what one frame showed at each surface point, by inverting its ground truth.
#pragma once

#include <opencv2/core.hpp>

namespace retexture::metrics {

class SurfaceLookup {
 public:
  // Scatters the frame's pixel grid into (s, t) space: each 2x2 block of usable pixels whose
  // ground truth is continuous gives two triangles carrying `coord`, rasterised onto a lattice
  // of 1 texture px. `use` selects pixels (visible region with a decoded code).
  void build(const cv::Mat2f& gt, const cv::Mat1b& use, const cv::Mat2f& coord);
  // Bilinear in the lattice; false if the point was not seen (all four lattice points needed).
  bool lookup(const cv::Vec2f& st, cv::Vec2f& coord) const;
  bool empty() const { return filled_.empty(); }

 private:
  void triangle(const cv::Vec2f* p, const cv::Vec2f* c);
  cv::Point2f origin_;
  cv::Mat2f values_;
  cv::Mat1b filled_;
};

}  // namespace retexture::metrics
