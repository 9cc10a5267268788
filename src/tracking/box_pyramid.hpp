// SPDX-License-Identifier: GPL-3.0-or-later
// BoxPyramid: a float luma pyramid with gradients over one box of the frame, built once per frame.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace retexture {

// Only the box around the region is decimated, so the cost follows the region and not the frame.
// The box's origin is aligned to 2^levels, so level l's pixel (x, y) is the frame's
// (x, y) * 2^l + origin exactly, as with a pyramid of the whole frame.
class BoxPyramid {
 public:
  struct Level {
    cv::Mat1f image, gx, gy;  // (high-passed) luma and its central-difference gradient, level px
    cv::Point2f origin;       // the box's origin in this level's px of the whole frame
  };

  // box: frame px; it is grown to the alignment and clipped to the frame. highPassSigma > 0
  // subtracts each level's Gaussian blur (sigma in level px): moving shading on smooth material
  // then no longer drags a registration. Levels below firstLevel are only decimated through.
  void build(const cv::Mat1b& luma, const cv::Rect& box, int levels, double highPassSigma = 0.0,
             int firstLevel = 0);
  int levels() const { return static_cast<int>(levels_.size()); }
  const Level& level(int l) const { return levels_[l]; }
  bool empty() const { return levels_.empty(); }

  // Bilinear value and gradient at a point given in this level's px of the whole frame. False if
  // the point lies outside the box.
  static bool sample(const Level& l, cv::Point2f p, float& value, float& dx, float& dy);

 private:
  std::vector<Level> levels_;
  std::vector<cv::Mat1f> raw_;  // the plain pyramid that the levels are decimated through
  cv::Mat1f low_;
};

}  // namespace retexture
