// SPDX-License-Identifier: GPL-3.0-or-later
// polygonCoverage: the true fractional coverage of a pixel by a polygon, for outline tests.
#pragma once

#include <opencv2/imgproc.hpp>
#include <vector>

namespace retexture {

// The fraction of pixel (x, y) (its centre at integer coordinates) inside `poly`, from n x n
// sub-samples.
inline float polygonCoverage(const std::vector<cv::Point2f>& poly, int x, int y, int n = 16) {
  int in = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      in += cv::pointPolygonTest(poly, {x - 0.5f + (i + 0.5f) / n, y - 0.5f + (j + 0.5f) / n},
                                 false) >= 0;
  return static_cast<float>(in) / static_cast<float>(n * n);
}

}  // namespace retexture
