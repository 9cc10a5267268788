// SPDX-License-Identifier: GPL-3.0-or-later
// TriangleRaster: a triangle's x extent over a band of rows.
#include "mesh/triangle_raster.hpp"

namespace retexture {

void TriangleRaster::span(const cv::Point2f* p, float ya, float yb, float& xmin, float& xmax) {
  constexpr float kFar = 1.0e6f;  // keeps far-off corners inside int range
  xmin = kFar, xmax = -kFar;
  for (int i = 0; i < 3; ++i) {
    const cv::Point2f& s = p[i];
    const cv::Point2f& t = p[(i + 1) % 3];
    if (s.y >= ya && s.y <= yb) xmin = std::min(xmin, s.x), xmax = std::max(xmax, s.x);
    if (s.y == t.y) continue;
    for (const float y : {ya, yb}) {
      if ((y - s.y) * (y - t.y) > 0.f) continue;  // the edge does not reach this y
      const float x = s.x + (t.x - s.x) * (y - s.y) / (t.y - s.y);
      xmin = std::min(xmin, x), xmax = std::max(xmax, x);
    }
  }
  xmin = std::max(xmin, -kFar), xmax = std::min(xmax, kFar);
}

}  // namespace retexture
