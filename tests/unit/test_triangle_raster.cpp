// SPDX-License-Identifier: GPL-3.0-or-later
// TriangleRaster: the filled pixels are the ones a triangle touches, and a mesh leaves no gaps.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mesh/triangle_raster.hpp"

namespace retexture {
namespace {

float cross(cv::Point2f a, cv::Point2f b, cv::Point2f c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

bool inside(const cv::Point2f* t, cv::Point2f q) {
  const float a = cross(t[0], t[1], q), b = cross(t[1], t[2], q), c = cross(t[2], t[0], q);
  return (a >= 0 && b >= 0 && c >= 0) || (a <= 0 && b <= 0 && c <= 0);
}

// Distance from q to the triangle (0 inside).
double distance(const cv::Point2f* t, cv::Point2f q) {
  if (inside(t, q)) return 0.0;
  double best = 1e9;
  for (int i = 0; i < 3; ++i) {
    const cv::Point2f a = t[i], b = t[(i + 1) % 3], d = b - a;
    const float s = std::clamp((q - a).dot(d) / d.dot(d), 0.f, 1.f);
    best = std::min(best, cv::norm(q - (a + s * d)));
  }
  return best;
}

TEST(TriangleRaster, FillsWhatTheTriangleTouchesAndNothingFar) {
  cv::RNG rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    cv::Point2f t[3];
    for (cv::Point2f& p : t) p = {rng.uniform(-5.f, 45.f), rng.uniform(-5.f, 45.f)};
    if (std::abs(cross(t[0], t[1], t[2])) < 1.f) continue;
    cv::Mat1b img(40, 40, uchar(0));
    TriangleRaster::fill(img, t, uchar(255));
    for (int y = 0; y < img.rows; ++y)
      for (int x = 0; x < img.cols; ++x) {
        const cv::Point2f c(static_cast<float>(x), static_cast<float>(y));
        if (inside(t, c)) {
          ASSERT_EQ(img(y, x), 255) << "centre inside, trial " << trial;
        }
        // A pixel square [x +- 1/2] touches the triangle only within half its diagonal.
        if (img(y, x)) {
          ASSERT_LE(distance(t, c), 0.7072) << "trial " << trial;
        }
      }
  }
}

TEST(TriangleRaster, TwoTrianglesOfAQuadLeaveNoGapAndRowBandsAddUp) {
  const cv::Point2f a(3.3f, 2.7f), b(30.6f, 5.1f), c(28.2f, 33.9f), d(1.8f, 27.4f);
  const cv::Point2f t0[3] = {a, b, c}, t1[3] = {a, c, d};
  cv::Mat1i whole(40, 40, 0), bands(40, 40, 0);
  TriangleRaster::fill(whole, t0, 1);
  TriangleRaster::fill(whole, t1, 2);
  for (int b0 = 0; b0 < 40; b0 += 7) {
    TriangleRaster::fill(bands, t0, 1, b0, b0 + 7);
    TriangleRaster::fill(bands, t1, 2, b0, b0 + 7);
  }
  EXPECT_EQ(cv::countNonZero(whole != bands), 0);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) {
      const cv::Point2f q(static_cast<float>(x), static_cast<float>(y));
      if (inside(t0, q) || inside(t1, q)) {
        EXPECT_NE(whole(y, x), 0) << x << "," << y;
      }
    }
}

}  // namespace
}  // namespace retexture
