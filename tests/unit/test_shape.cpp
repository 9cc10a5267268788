// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests of the shape stage: Lambertian shape from shading and the contour light (NormalField).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "shape/normal_field.hpp"

namespace retexture {
namespace {

constexpr double kAmbient = 0.3, kDiffuse = 0.7, kAlbedo = 0.85;

// A Lambertian sphere (radius r, centred) lit from `light`, with its true normals.
struct Scene {
  cv::Mat1b luma, mask;
  cv::Mat3f truth;
};

Scene sphere(cv::Size size, double r, cv::Vec3d light) {
  Scene s;
  s.luma.create(size);
  s.mask.create(size);
  s.truth.create(size);
  const double cx = (size.width - 1) / 2.0, cy = (size.height - 1) / 2.0;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const double dx = (x - cx) / r, dy = (y - cy) / r, q = dx * dx + dy * dy;
      const bool in = q < 1.0;
      const cv::Vec3d n = in ? cv::Vec3d(dx, dy, std::sqrt(1.0 - q)) : cv::Vec3d(0, 0, 1);
      s.mask(y, x) = in ? 255 : 0;
      s.truth(y, x) = cv::Vec3f(n);
      const double shade = kAmbient + kDiffuse * std::max(0.0, n.dot(light));
      s.luma(y, x) = in ? cv::saturate_cast<uchar>(255 * kAlbedo * shade) : uchar(40);
    }
  return s;
}

// A vertical cylinder (radius r) across the whole frame height, lit from `light`.
Scene cylinder(cv::Size size, double r, cv::Vec3d light) {
  Scene s;
  s.luma.create(size);
  s.mask.create(size);
  s.truth.create(size);
  const double cx = (size.width - 1) / 2.0;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const double dx = (x - cx) / r;
      const bool in = std::abs(dx) < 1.0;
      const cv::Vec3d n = in ? cv::Vec3d(dx, 0, std::sqrt(1.0 - dx * dx)) : cv::Vec3d(0, 0, 1);
      s.mask(y, x) = in ? 255 : 0;
      s.truth(y, x) = cv::Vec3f(n);
      const double shade = kAmbient + kDiffuse * std::max(0.0, n.dot(light));
      s.luma(y, x) = in ? cv::saturate_cast<uchar>(255 * kAlbedo * shade) : uchar(40);
    }
  return s;
}

// Angular errors (degrees) over region pixels whose true slant is below maxSlant.
std::vector<double> angularErrors(const NormalField& f, const Scene& s, double maxSlantDeg) {
  std::vector<double> e;
  const double zMin = std::cos(maxSlantDeg * CV_PI / 180.0);
  for (int y = 0; y < s.mask.rows; ++y)
    for (int x = 0; x < s.mask.cols; ++x) {
      const cv::Vec3f t = s.truth(y, x);
      if (!s.mask(y, x) || t[2] < zMin) continue;
      const cv::Vec3f n = f.at(cv::Point2f(static_cast<float>(x), static_cast<float>(y)));
      e.push_back(std::acos(std::clamp(double(n.dot(t)), -1.0, 1.0)) * 180.0 / CV_PI);
    }
  return e;
}

double quantile(std::vector<double> v, double q) {
  const size_t k = static_cast<size_t>(q * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

TEST(NormalField, SphereLitFromTheViewerWithTheLightSet) {
  const Scene s = sphere({240, 240}, 90, {0, 0, 1});
  ShapeOptions o;
  o.light = {0, 0, 1};
  NormalField f(o);
  ASSERT_TRUE(f.compute(s.luma, s.mask, cv::Rect(0, 0, 240, 240)));
  const std::vector<double> e = angularErrors(f, s, 60);
  ASSERT_GT(e.size(), 10000u);
  EXPECT_LT(quantile(e, 0.5), 8.0);
  EXPECT_LT(quantile(e, 0.9), 15.0);
}

TEST(NormalField, SphereLightEstimatedFromTheContour) {
  const cv::Vec3d light = cv::normalize(cv::Vec3d(-0.35, -0.45, 0.82));
  const Scene s = sphere({240, 240}, 90, light);
  NormalField f;
  ASSERT_TRUE(f.compute(s.luma, s.mask, cv::Rect(0, 0, 240, 240)));
  const LightModel& l = f.light();
  EXPECT_TRUE(l.fromContour);
  EXPECT_GT(l.contourFit, 0.8);
  const double angle = std::acos(std::clamp(l.direction.dot(light), -1.0, 1.0)) * 180 / CV_PI;
  EXPECT_LT(angle, 12.0);
  // The outline pixels still see a little of the lit interior through the light low-pass.
  EXPECT_NEAR(l.ambient, 255 * kAlbedo * kAmbient, 25.0);
  const std::vector<double> e = angularErrors(f, s, 60);
  EXPECT_LT(quantile(e, 0.5), 14.0);
}

TEST(NormalField, CylinderSlantFollowsTheShading) {
  const Scene s = cylinder({240, 160}, 100, {0, 0, 1});
  ShapeOptions o;
  o.light = {0, 0, 1};
  NormalField f(o);
  ASSERT_TRUE(f.compute(s.luma, s.mask, cv::Rect(0, 0, 240, 160)));
  // The true slant at x = 0.5 r is 30 degrees, at 0.8 r 53 degrees; y stays 0.
  for (double k : {-0.8, -0.5, 0.5, 0.8}) {
    const cv::Vec3f n = f.at(cv::Point2f(static_cast<float>(119.5 + k * 100), 80.f));
    EXPECT_NEAR(n[0], k, 0.08) << k;
    EXPECT_NEAR(n[1], 0.0, 0.03) << k;
  }
}

// Where the outline's luma varies but not with its normal (here a rectangle cut out of a lit
// cylinder: its outline is no occluding contour), the shading is not trusted as shape: the
// normals lean less than with the floor as set. The whole cylinder, whose sides are occluding,
// keeps its slant with the light estimated.
TEST(NormalField, AnOutlineThatDoesNotFollowItsNormalsLeansLess) {
  const Scene s = cylinder({240, 160}, 100, cv::normalize(cv::Vec3d(-0.4, 0, 0.9)));
  const auto lean = [&](const cv::Mat1b& mask, double power, LightModel* light = nullptr) {
    ShapeOptions o;
    o.fitFloorPower = power;
    NormalField f(o);
    EXPECT_TRUE(f.compute(s.luma, mask, cv::Rect(0, 0, 240, 160)));
    if (light) *light = f.light();
    double sum = 0;
    for (double k : {-0.5, -0.3, 0.3, 0.5})
      sum += std::abs(f.at(cv::Point2f(static_cast<float>(119.5 + k * 100), 80.f))[0]);
    return sum / 4;
  };
  LightModel whole;
  EXPECT_GT(lean(s.mask, 3.0, &whole), 0.25) << "true mean |n_x| 0.4";
  cv::Mat1b inner(s.mask.size(), uchar(0));
  inner(cv::Rect(50, 30, 140, 100)).setTo(255);
  LightModel cut;
  const double trusted = lean(inner, 0.0), doubted = lean(inner, 3.0, &cut);
  EXPECT_FALSE(cut.fromContour);
  EXPECT_LT(cut.contourFit, 0.6);
  EXPECT_GT(trusted, 0.15);
  EXPECT_LT(doubted, 0.5 * trusted);
}

TEST(NormalField, BoundedNeverPastMaxSlantAndFlatOutside) {
  const Scene s = sphere({240, 240}, 90, {0, 0, 1});
  ShapeOptions o;
  o.light = {0, 0, 1};
  o.maxSlantDeg = 50;
  NormalField f(o);
  ASSERT_TRUE(f.compute(s.luma, s.mask, cv::Rect(10, 10, 220, 220)));
  const float zMin = static_cast<float>(std::cos(50 * CV_PI / 180));
  for (int y = 0; y < f.normals().rows; ++y)
    for (int x = 0; x < f.normals().cols; ++x) {
      const cv::Vec3f n = f.normals()(y, x);
      ASSERT_NEAR(cv::norm(n), 1.0, 1e-4);
      ASSERT_GE(n[2], zMin - 1e-4f);
    }
  EXPECT_EQ(f.at({2.f, 2.f}), cv::Vec3f(0, 0, 1));    // outside the box
  EXPECT_EQ(f.at({15.f, 15.f}), cv::Vec3f(0, 0, 1));  // outside the region
}

TEST(NormalField, FlatRegionWithoutContourFacesTheViewer) {
  cv::Mat1b luma(120, 160, uchar(150)), mask(120, 160, uchar(255));
  NormalField f;
  ASSERT_TRUE(f.compute(luma, mask, cv::Rect(0, 0, 160, 120)));
  EXPECT_FALSE(f.light().fromContour);
  EXPECT_GT(f.at({80.f, 60.f})[2], 0.99f);
}

TEST(ShapeOptions, Check) {
  EXPECT_TRUE(ShapeOptions().check());
  ShapeOptions o;
  o.maxSlantDeg = 95;
  EXPECT_FALSE(o.check());
  o = ShapeOptions();
  o.light = {0, 0, -1};
  EXPECT_FALSE(o.check());
  o = ShapeOptions();
  o.lumaSigma = 0.1;
  EXPECT_FALSE(o.check());
  o = ShapeOptions();
  o.gradientFloor = 0;
  EXPECT_FALSE(o.check());
  o = ShapeOptions();
  o.contourFloorScale = 0;
  EXPECT_FALSE(o.check());
  o = ShapeOptions();
  o.fitFloorPower = -1;
  EXPECT_FALSE(o.check());
}

}  // namespace
}  // namespace retexture
