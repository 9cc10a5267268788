// SPDX-License-Identifier: GPL-3.0-or-later
// TriangleRaster: the pixels a mesh triangle touches, filled without allocating.
#pragma once

#include <algorithm>
#include <climits>
#include <cmath>
#include <opencv2/core.hpp>

namespace retexture {

// cv::fillConvexPoly allocates on every call (it widens the points into a std::vector), which is
// one heap allocation per triangle per frame for every mask the stages draw from the mesh. This
// fills every pixel whose square touches the triangle (pixel centres at integers): like
// fillConvexPoly's LINE_8 outline, pixels whose centre lies just outside still count, so masks
// drawn from adjacent triangles have no gaps.
class TriangleRaster {
 public:
  // p: the corners in img's px. Rows [rowBegin, rowEnd) only, so bands can be filled in parallel.
  template <typename T>
  static void fill(cv::Mat_<T>& img, const cv::Point2f* p, T value, int rowBegin = 0,
                   int rowEnd = INT_MAX) {
    const float ymin = std::min({p[0].y, p[1].y, p[2].y});
    const float ymax = std::max({p[0].y, p[1].y, p[2].y});
    if (!(ymin <= ymax)) return;  // NaN corners
    const int r0 = std::max({0, rowBegin, static_cast<int>(std::ceil(ymin - 0.5f))});
    const int r1 = std::min({img.rows - 1, rowEnd - 1, static_cast<int>(std::floor(ymax + 0.5f))});
    for (int r = r0; r <= r1; ++r) {
      float xmin, xmax;
      span(p, std::max(r - 0.5f, ymin), std::min(r + 0.5f, ymax), xmin, xmax);
      const int c0 = std::max(0, static_cast<int>(std::ceil(xmin - 0.5f)));
      const int c1 = std::min(img.cols - 1, static_cast<int>(std::floor(xmax + 0.5f)));
      if (c0 <= c1) std::fill(img[r] + c0, img[r] + c1 + 1, value);
    }
  }

 private:
  // The triangle's x extent over the band of rows [ya, yb].
  static void span(const cv::Point2f* p, float ya, float yb, float& xmin, float& xmax);
};

}  // namespace retexture
