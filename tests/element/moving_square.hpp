// SPDX-License-Identifier: GPL-3.0-or-later
// MovingSquare: synthetic frames of a rigid textured square sliding over a flat background.
#pragma once

#include <opencv2/core.hpp>

class MovingSquare {
 public:
  struct Geometry {
    cv::Size frame{320, 240};
    int side = 80;
    cv::Point start{60, 60};
    cv::Point velocity{2, 1};  // px per frame
  };

  MovingSquare() : MovingSquare(Geometry()) {}
  explicit MovingSquare(const Geometry& geometry);

  const Geometry& geometry() const { return geometry_; }
  cv::Rect rect(int index) const;  // where the square is in frame `index`
  cv::Point2d centre(int index) const;
  cv::Mat3b frame(int index) const;  // BGR
  cv::Mat1b mask(int index) const;   // 255 inside the square

  static const cv::Vec3b kBackground;

 private:
  Geometry geometry_;
  cv::Mat3b surface_;  // the square's own texture: smooth random blobs that LK can follow
};
