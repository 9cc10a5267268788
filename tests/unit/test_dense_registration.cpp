// SPDX-License-Identifier: GPL-3.0-or-later
// Dense registration: known warps of a rendered image are recovered, with occluders and from afar.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <opencv2/imgproc.hpp>

#include "mesh/mesh_builder.hpp"
#include "tracking/box_pyramid.hpp"
#include "tracking/dense_registrar.hpp"

namespace retexture {
namespace {

using Warp = std::function<cv::Point2f(cv::Point2f)>;

// Detail at every scale, as in camera images: noise blurred at 2, 4, 8 and 16 px, summed.
cv::Mat1b texturedImage(cv::Size size, int seed, double blur = 2.0) {
  cv::RNG rng(seed);
  cv::Mat1f sum = cv::Mat1f::zeros(size);
  for (double sigma = blur; sigma <= 8 * blur; sigma *= 2) {
    cv::Mat1f layer(size);
    rng.fill(layer, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::GaussianBlur(layer, layer, cv::Size(0, 0), sigma);
    cv::normalize(layer, layer, 0.0, 1.0, cv::NORM_MINMAX);
    sum += layer;
  }
  cv::Mat1b img;
  cv::normalize(sum, img, 10, 245, cv::NORM_MINMAX, CV_8U);
  return img;
}

// current(f(x)) = key(x): the inverse of f is found per pixel by fixed-point iteration, which
// converges for the mild warps used here.
cv::Mat1b render(const cv::Mat1b& key, const Warp& f) {
  cv::Mat2f map(key.size());
  for (int y = 0; y < key.rows; ++y)
    for (int x = 0; x < key.cols; ++x) {
      const cv::Point2f target(static_cast<float>(x), static_cast<float>(y));
      cv::Point2f q = target;
      for (int k = 0; k < 30; ++k) q += target - f(q);
      map(y, x) = cv::Vec2f(q.x, q.y);
    }
  cv::Mat1b out;
  cv::remap(key, out, map, cv::noArray(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  return out;
}

struct Scene {
  cv::Mat1b key, region;
  Mesh mesh;
};

Scene makeScene(int seed) {
  Scene s;
  s.key = texturedImage({320, 240}, seed);
  s.region = cv::Mat1b::zeros(s.key.size());
  cv::ellipse(s.region, cv::Point(160, 120), cv::Size(90, 70), 0, 0, 360, 255, cv::FILLED);
  EXPECT_TRUE(MeshBuilder({16, 50, 150}).build(s.key, s.region, s.mesh).ok());
  return s;
}

struct Errors {
  double rms = 0, max = 0;
};

Errors errors(const std::vector<cv::Point2f>& got, const std::vector<cv::Point2f>& truth,
              const std::vector<uint8_t>* select = nullptr, bool want = true) {
  Errors e;
  int n = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    if (select && (*select)[i] != want) continue;
    const double d = cv::norm(got[i] - truth[i]);
    e.rms += d * d;
    e.max = std::max(e.max, d);
    ++n;
  }
  e.rms = n ? std::sqrt(e.rms / n) : 0.0;
  return e;
}

// Registers `current` from the key positions moved by `start`.
RegistrationResult registerTo(const Scene& s, const cv::Mat1b& current,
                              std::vector<cv::Point2f>& positions, const Warp& start,
                              RegistrationOptions options = {}) {
  DenseRegistrar registrar(options);
  registrar.setKey(s.key, s.region, s.mesh.positions, s.mesh.triangles);
  positions.clear();
  for (const cv::Point2f& p : s.mesh.positions) positions.push_back(start(p));
  BoxPyramid pyramid;
  registrar.buildPyramid(current, cv::Rect(cv::Point(), current.size()), pyramid);
  return registrar.run(pyramid, positions);
}

std::vector<cv::Point2f> truthOf(const Scene& s, const Warp& f) {
  std::vector<cv::Point2f> t;
  for (const cv::Point2f& p : s.mesh.positions) t.push_back(f(p));
  return t;
}

const Warp kIdentity = [](cv::Point2f p) { return p; };

cv::Point2f affine(cv::Point2f p) {
  const double a = 4.0 * CV_PI / 180.0, k = 1.04;
  const cv::Point2f c(160, 120), d = p - c;
  return c + cv::Point2f(static_cast<float>(k * (std::cos(a) * d.x - std::sin(a) * d.y) + 6.5),
                         static_cast<float>(k * (std::sin(a) * d.x + std::cos(a) * d.y) - 3.25));
}

cv::Point2f homography(cv::Point2f p) {
  const cv::Matx33d h(1.02, 0.03, 4.0, -0.02, 0.98, 2.5, 1.2e-4, -0.8e-4, 1.0);
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
  return {static_cast<float>(q[0] / q[2]), static_cast<float>(q[1] / q[2])};
}

cv::Point2f smooth(cv::Point2f p) {
  return p + cv::Point2f(static_cast<float>(2.5 * std::sin(p.y / 45.0) + 1.0),
                         static_cast<float>(2.0 * std::cos(p.x / 55.0)));
}

TEST(DenseRegistrar, RecoversAnAffineWarp) {
  const Scene s = makeScene(1);
  std::vector<cv::Point2f> p;
  const RegistrationResult r = registerTo(s, render(s.key, affine), p, kIdentity);
  const Errors e = errors(p, truthOf(s, affine));
  std::printf("affine: rms %.3f max %.3f px, inliers %.2f, %d iterations\n", e.rms, e.max,
              r.inlierFraction, r.iterations);
  ASSERT_TRUE(r.solved);
  EXPECT_LT(e.rms, 0.1);
  EXPECT_LT(e.max, 0.25);
  EXPECT_GT(r.inlierFraction, 0.95);
  EXPECT_GT(r.correlation, 0.95);
}

TEST(DenseRegistrar, RecoversAHomography) {
  const Scene s = makeScene(2);
  std::vector<cv::Point2f> p;
  const RegistrationResult r = registerTo(s, render(s.key, homography), p, kIdentity);
  const Errors e = errors(p, truthOf(s, homography));
  std::printf("homography: rms %.3f max %.3f px\n", e.rms, e.max);
  ASSERT_TRUE(r.solved);
  EXPECT_LT(e.rms, 0.1);
  EXPECT_LT(e.max, 0.25);
}

TEST(DenseRegistrar, RecoversASmoothWarp) {
  const Scene s = makeScene(3);
  std::vector<cv::Point2f> p;
  const RegistrationResult r = registerTo(s, render(s.key, smooth), p, kIdentity);
  const Errors e = errors(p, truthOf(s, smooth));
  std::printf("smooth: rms %.3f max %.3f px\n", e.rms, e.max);
  ASSERT_TRUE(r.solved);
  EXPECT_LT(e.rms, 0.1);
  EXPECT_LT(e.max, 0.25);
}

TEST(DenseRegistrar, AbsorbsASmoothShadingChange) {
  const Scene s = makeScene(4);
  cv::Mat1b current = render(s.key, affine);
  // Darker on the left, brighter on the right, and a lower contrast: gain and bias per node.
  cv::Mat1f f;
  current.convertTo(f, CV_32F);
  for (int y = 0; y < f.rows; ++y)
    for (int x = 0; x < f.cols; ++x) f(y, x) = f(y, x) * (0.6f + 0.0015f * x) + 15.f;
  f.convertTo(current, CV_8U);
  std::vector<cv::Point2f> p;
  const RegistrationResult r = registerTo(s, current, p, kIdentity);
  const Errors e = errors(p, truthOf(s, affine));
  std::printf("shading: rms %.3f max %.3f px, key inliers %.2f\n", e.rms, e.max,
              r.keyInlierFraction);
  EXPECT_LT(e.rms, 0.1);
  EXPECT_GT(r.keyInlierFraction, 0.9);
}

TEST(DenseRegistrar, HoldsWithAThirdOfTheRegionOccluded) {
  const Scene s = makeScene(5);
  cv::Mat1b current = render(s.key, affine);
  // An occluder with its own texture over the left 30 % of the region.
  const cv::Rect occluder(60, 30, 74, 190);
  texturedImage(current.size(), 99, 4.0)(occluder).copyTo(current(occluder));
  const double share =
      cv::countNonZero(s.region(occluder)) / static_cast<double>(cv::countNonZero(s.region));
  std::vector<uint8_t> hidden;
  for (const cv::Point2f& q : truthOf(s, affine))
    hidden.push_back(occluder.contains(cv::Point(cvRound(q.x), cvRound(q.y))));
  std::vector<cv::Point2f> p;
  const RegistrationResult r = registerTo(s, current, p, kIdentity);
  const std::vector<cv::Point2f> truth = truthOf(s, affine);
  const Errors seen = errors(p, truth, &hidden, false), under = errors(p, truth, &hidden, true);
  std::printf(
      "occluded %.0f%%: visible rms %.3f max %.3f, hidden rms %.3f max %.3f, inliers %.2f\n",
      100 * share, seen.rms, seen.max, under.rms, under.max, r.inlierFraction);
  ASSERT_GT(share, 0.28);
  EXPECT_LT(seen.rms, 0.1);
  // The hidden nodes see only the occluder and are carried by the membrane from the visible ones.
  EXPECT_LT(under.rms, 1.0);
  EXPECT_LT(r.inlierFraction, 0.8);  // the occluder shows up as outliers
}

TEST(DenseRegistrar, ConvergesFrom40PxAwayWithBlur) {
  const Scene s = makeScene(6);
  const Warp far = [](cv::Point2f p) { return affine(p) + cv::Point2f(36.f, -18.f); };
  cv::Mat1b current = render(s.key, far);
  // Motion blur along the motion: a 9 px box kernel in x.
  cv::blur(current, current, cv::Size(9, 1));
  std::vector<cv::Point2f> p;
  const RegistrationResult r = registerTo(s, current, p, kIdentity);
  const Errors e = errors(p, truthOf(s, far));
  std::printf("40 px + blur: rms %.3f max %.3f px\n", e.rms, e.max);
  ASSERT_TRUE(r.solved);
  // The blur is only in the current frame, so the outline's pixels mix in the background: a few
  // outline nodes keep up to 2 px of error, the rest converge.
  EXPECT_LT(e.rms, 0.5);
  EXPECT_LT(e.max, 2.0);
}

TEST(RegistrationOptions, CheckExplainsWhatIsWrong) {
  EXPECT_TRUE(RegistrationOptions().check().ok());
  RegistrationOptions o;
  o.finestLevel = o.levels;
  EXPECT_NE(o.check().message().find("finest"), std::string::npos);
  o = RegistrationOptions();
  o.minGain = 1.5;
  EXPECT_NE(o.check().message().find("gain"), std::string::npos);
}

TEST(DenseRegistrar, FailsVisiblyOnTheWrongImage) {
  const Scene s = makeScene(7);
  std::vector<cv::Point2f> p;
  const RegistrationResult r = registerTo(s, texturedImage(s.key.size(), 1234), p, kIdentity);
  std::printf("wrong image: key inliers %.2f, inliers %.2f, correlation %.2f\n",
              r.keyInlierFraction, r.inlierFraction, r.correlation);
  EXPECT_LT(r.keyInlierFraction, 0.5);
  EXPECT_LT(r.correlation, 0.6);
}

}  // namespace
}  // namespace retexture
