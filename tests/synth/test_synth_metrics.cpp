// SPDX-License-Identifier: GPL-3.0-or-later
// Metric validation: the coordinate code decodes exactly, a perfect tracker scores ~0 drift and
// full coverage on every scene, static paste drifts >= 10 px, and known errors are measured as
// such.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include <opencv2/imgproc.hpp>
#include "generator/scene_renderer.hpp"
#include "metrics/clip_runner.hpp"
#include "metrics/code_decoder.hpp"
#include "metrics/coordinate_texture.hpp"
#include "metrics/distortion_meter.hpp"
#include "metrics/loop_closure.hpp"
#include "metrics/perfect_tracker.hpp"
#include "metrics/static_paste.hpp"
#include "metrics/surface_lookup.hpp"
#include "metrics/uv_method.hpp"

using namespace retexture;
using namespace retexture::metrics;
using retexture::synth::ClipFrame;
using retexture::synth::SceneConfig;
using retexture::synth::SceneKind;

namespace {

// An affine UV field over a frame: rotation, scale and offset, as a tracker might show.
cv::Mat2f affineUv(cv::Size size, double angle, double scale, cv::Vec2f offset) {
  cv::Mat2f uv(size);
  const float c = static_cast<float>(scale * std::cos(angle)),
              s = static_cast<float>(scale * std::sin(angle));
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      uv(y, x) = cv::Vec2f(c * x - s * y, s * x + c * y) + offset;
  return uv;
}

// The perfect tracker with a known error: a constant shift from frame 1 on, or alternating.
class ShiftedTracker : public PerfectTracker {
 public:
  ShiftedTracker(cv::Vec2f shift, bool alternate) : shift_(shift), alternate_(alternate) {}
  std::string name() const override { return "shifted"; }

 protected:
  Status track(const ClipFrame& f, bool key, cv::Mat2f& uv, cv::Mat1f& alpha) override {
    Status st = PerfectTracker::track(f, key, uv, alpha);
    const bool on = !key && (!alternate_ || f.index % 2 == 1);
    if (on) uv += cv::Scalar(shift_[0], shift_[1]);
    return st;
  }

 private:
  cv::Vec2f shift_;
  bool alternate_;
};

// Advects the key frame's pixel-position UV map with the true backward flow (from the ground
// truth), as the DIS baseline does with estimated flow: validates that path of the metric.
class FlowOracle : public UvMethod {
 public:
  std::string name() const override { return "flow-oracle"; }

 protected:
  Status track(const ClipFrame& f, bool key, cv::Mat2f& uv, cv::Mat1f& alpha) override {
    if (key) {
      uv_ = keyUv(f.mask);
      f.mask.convertTo(alpha_, CV_32F, 1.0 / 255);
    } else {
      cv::Mat2f pos(f.mask.size());
      for (int y = 0; y < pos.rows; ++y)
        for (int x = 0; x < pos.cols; ++x) pos(y, x) = cv::Vec2f(float(x), float(y));
      SurfaceLookup previous;
      previous.build(gt_, mask_, pos);
      cv::Mat2f map(f.mask.size(), cv::Vec2f(-10, -10));
      for (int y = 0; y < map.rows; ++y)
        for (int x = 0; x < map.cols; ++x) {
          cv::Vec2f q;
          if (f.mask(y, x) && previous.lookup(f.gt(y, x), q)) map(y, x) = q;
        }
      cv::Mat2f nextUv;
      cv::Mat1f nextAlpha;
      cv::remap(uv_, nextUv, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
      cv::remap(alpha_, nextAlpha, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
      uv_ = nextUv;
      cv::threshold(nextAlpha, alpha_, 0.5, 1.0, cv::THRESH_BINARY);
    }
    gt_ = f.gt.clone();
    mask_ = f.mask.clone();
    uv = uv_;
    alpha = alpha_;
    return Status::success();
  }

 private:
  cv::Mat2f uv_, gt_;
  cv::Mat1f alpha_;
  cv::Mat1b mask_;
};

SceneConfig shortClip(SceneKind kind) {
  SceneConfig c;
  c.kind = kind;
  c.frames = 30;
  c.speed = 3.0;  // the whole 90-frame motion in 30 frames
  return c;
}

}  // namespace

TEST(CoordinateCode, DecodesAnAffineFieldToAFractionOfAPixel) {
  const CoordinateTexture tex(1024);
  const CodeDecoder dec(tex.size());
  const cv::Size size(320, 240);
  const cv::Mat2f uv = affineUv(size, 0.4, 1.3, {300.3f, 150.7f});
  const cv::Mat1f alpha(size, 1.0f);
  cv::Mat3b coarse(size, cv::Vec3b(90, 160, 40)), fine = coarse.clone();
  CoordinateTexture::paint(tex.coarse(), uv, alpha, coarse);
  CoordinateTexture::paint(tex.fine(), uv, alpha, fine);
  const DecodedFrame d = dec.decode(coarse, fine);
  int valid = 0;
  double worst = 0;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      EXPECT_NEAR(d.alpha(y, x), 1.0f, 1e-6);
      if (!d.valid(y, x)) continue;
      ++valid;
      worst = std::max(worst, double(cv::norm(d.coord(y, x) - uv(y, x))));
    }
  EXPECT_GT(valid, 0.8 * size.area());  // only the fine code's wrap seams are dropped
  EXPECT_LT(worst, 0.25);
}

TEST(CoordinateCode, AlphaIsExactAndPartialPixelsAreNotValid) {
  const CoordinateTexture tex(1024);
  const cv::Size size(64, 48);
  const cv::Mat2f uv = affineUv(size, 0.0, 1.0, {500, 500});
  cv::Mat1f alpha(size, 0.3f);
  alpha(cv::Rect(0, 0, 32, 48)) = 1.0f;
  cv::Mat3b coarse(size, cv::Vec3b(200, 30, 120)), fine = coarse.clone();
  CoordinateTexture::paint(tex.coarse(), uv, alpha, coarse);
  CoordinateTexture::paint(tex.fine(), uv, alpha, fine);
  const DecodedFrame d = CodeDecoder(tex.size()).decode(coarse, fine);
  EXPECT_NEAR(d.alpha(20, 50), 0.3f, 0.01f);
  EXPECT_EQ(d.valid(20, 50), 0);
  EXPECT_EQ(d.valid(20, 10), 255);
}

TEST(CoordinateCode, CoordinatesOffTheTextureAreNotValid) {
  const CoordinateTexture tex(1024);
  const cv::Size size(64, 48);
  const cv::Mat2f uv = affineUv(size, 0.0, 1.0, {-100, 500});  // clamped at u = 0
  const cv::Mat1f alpha(size, 1.0f);
  cv::Mat3b coarse(size), fine(size);
  CoordinateTexture::paint(tex.coarse(), uv, alpha, coarse);
  CoordinateTexture::paint(tex.fine(), uv, alpha, fine);
  EXPECT_EQ(cv::countNonZero(CodeDecoder(tex.size()).decode(coarse, fine).valid), 0);
}

TEST(SurfaceLookup, InvertsASmoothGroundTruth) {
  const cv::Size size(200, 150);
  const cv::Mat2f gt = affineUv(size, 0.3, 0.9, {40, 60});
  const cv::Mat2f coord = affineUv(size, -0.2, 1.1, {500, 400});
  SurfaceLookup lookup;
  lookup.build(gt, cv::Mat1b(size, 255), coord);
  cv::RNG rng(7);
  for (int i = 0; i < 200; ++i) {
    const float x = rng.uniform(5.f, 195.f), y = rng.uniform(5.f, 145.f);
    const float c = 0.9f * std::cos(0.3f), s = 0.9f * std::sin(0.3f);
    const cv::Vec2f st(c * x - s * y + 40, s * x + c * y + 60);
    cv::Vec2f got;
    ASSERT_TRUE(lookup.lookup(st, got));
    const float c2 = 1.1f * std::cos(-0.2f), s2 = 1.1f * std::sin(-0.2f);
    EXPECT_NEAR(got[0], c2 * x - s2 * y + 500, 2e-3);
    EXPECT_NEAR(got[1], s2 * x + c2 * y + 400, 2e-3);
  }
  cv::Vec2f got;
  EXPECT_FALSE(lookup.lookup({-50, -50}, got));
}

// The panel is flat and frontal at the key frame: its metric is the identity in (s, t). A map
// equal to the truth scores 0 whatever its global scale; one stretched 2x along x scores
// sqrt(2) * log(sqrt 2) = 0.49 (the global scale sqrt 2 removed); the cylinder's metric is the
// identity too (s is arc length) while the sphere's G_ss shrinks with the latitude.
TEST(DistortionMeter, ZeroForTheTruthAndLog2ForAStretch) {
  synth::SceneConfig c;
  c.kind = synth::SceneKind::Panel;
  const DistortionMeter panel(c);
  const cv::Vec3d g = panel.metric({100.f, 80.f});
  EXPECT_NEAR(g[0], 1.0, 1e-3);
  EXPECT_NEAR(g[1], 0.0, 1e-3);
  EXPECT_NEAR(g[2], 1.0, 1e-3);
  synth::ClipFrame truth;
  truth.mask = cv::Mat1b(60, 80, uchar(255));
  truth.gt.create(60, 80);
  DecodedFrame same, stretched;
  same.coord.create(60, 80);
  stretched.coord.create(60, 80);
  same.valid = stretched.valid = cv::Mat1b(60, 80, uchar(255));
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x) {
      truth.gt(y, x) = cv::Vec2f(50.f + x, 40.f + y);
      same.coord(y, x) = cv::Vec2f(3.f * x, 3.f * y);  // scale only
      stretched.coord(y, x) = cv::Vec2f(2.f * x, 1.f * y);
    }
  const DistortionResult a = panel.measure(truth, same);
  EXPECT_GT(a.pixels, 3000);
  EXPECT_NEAR(a.median, 0.0, 1e-3);
  EXPECT_NEAR(a.scale, 3.0, 1e-3);
  const DistortionResult b = panel.measure(truth, stretched);
  EXPECT_NEAR(b.median, std::sqrt(2.0) * std::log(std::sqrt(2.0)), 1e-3);
  c.kind = synth::SceneKind::Cylinder;
  EXPECT_NEAR(DistortionMeter(c).metric({300.f, 100.f})[0], 1.0, 0.01);
  c.kind = synth::SceneKind::Sphere;
  const DistortionMeter sphere(c);
  const double equator = sphere.metric({200.f, 147.f})[0], high = sphere.metric({200.f, 20.f})[0];
  EXPECT_NEAR(equator, 1.0, 0.02);
  EXPECT_NEAR(high, 0.31, 0.03);  // cos^2(56 deg)
}

TEST(LoopClosure, PalindromeAndDifference) {
  EXPECT_EQ(LoopClosure::palindrome(3), (std::vector<int>{0, 1, 2, 1, 0}));
  cv::Mat3b a(10, 10, cv::Vec3b(10, 20, 30)), b = a.clone();
  EXPECT_DOUBLE_EQ(LoopClosure::meanAbsDiff(a, b), 0.0);
  b(cv::Rect(0, 0, 5, 10)) = cv::Vec3b(16, 26, 36);
  EXPECT_DOUBLE_EQ(LoopClosure::meanAbsDiff(a, b), 3.0);
}

class EveryScene : public ::testing::TestWithParam<SceneKind> {};

TEST_P(EveryScene, PerfectTrackerScoresNoDriftAndFullCoverageStaticPasteDrifts) {
  ClipRunner runner(shortClip(GetParam()));
  runner.add(std::make_unique<PerfectTracker>());
  runner.add(std::make_unique<StaticPaste>());
  runner.add(std::make_unique<FlowOracle>());
  ASSERT_TRUE(runner.run());
  const MethodResult& perfect = runner.results()[0];
  const MethodResult& still = runner.results()[1];
  ASSERT_TRUE(perfect.error.empty()) << perfect.error;
  const ClipMetrics& p = perfect.metrics;
  std::printf(
      "%s perfect: drift %.3f / p90 %.3f, iou min %.4f, measured %.2f; static: drift %.1f\n",
      synth::sceneName(GetParam()), p.driftMedianMean, p.driftP90Mean, p.iouMin, p.measuredMean,
      still.metrics.driftMedianMean);
  for (const FrameMetrics& f : p.frames) {
    EXPECT_LT(f.driftMedian, 1.0) << "frame " << f.index;
    EXPECT_GT(f.iou, 0.99) << "frame " << f.index;
  }
  EXPECT_LT(p.driftMedianMean, 0.2);
  EXPECT_LT(p.driftP90Mean, 0.5);
  EXPECT_LT(p.jitterMean, 0.2);
  // The code's quantisation is white across pixels: a 5x5 mean of the change all but removes it.
  EXPECT_LT(p.jitterSmoothMean, 0.05);
  EXPECT_GT(p.measuredMean, 0.5);  // the metric sees most of the region
  EXPECT_GE(still.metrics.driftMedianMean, 10.0);
  EXPECT_LT(still.metrics.iouMin, 0.9);
  // Pixel-position UV advected by the true flow: the metric's other path, also ~0.
  const ClipMetrics& oracle = runner.results()[2].metrics;
  std::printf("  flow oracle: drift %.3f / p90 %.3f, iou min %.4f\n", oracle.driftMedianMean,
              oracle.driftP90Mean, oracle.iouMin);
  EXPECT_LT(oracle.driftMedianMean, 0.3);
  EXPECT_LT(oracle.driftP90Mean, 1.0);
}

INSTANTIATE_TEST_SUITE_P(Scenes, EveryScene, ::testing::ValuesIn(synth::allScenes()),
                         [](const auto& info) {
                           std::string n = synth::sceneName(info.param);
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(DriftMeter, MeasuresAKnownShiftAndJitter) {
  SceneConfig c = shortClip(SceneKind::ClothFabric);
  c.frames = 12;
  ClipRunner runner(c);
  runner.add(std::make_unique<ShiftedTracker>(cv::Vec2f(3, 4), false));
  runner.add(std::make_unique<ShiftedTracker>(cv::Vec2f(0, 2), true));
  ASSERT_TRUE(runner.run());
  const ClipMetrics& shifted = runner.results()[0].metrics;
  const ClipMetrics& alternating = runner.results()[1].metrics;
  EXPECT_NEAR(shifted.driftMedianMean, 5.0, 0.15);
  EXPECT_NEAR(shifted.driftP90Mean, 5.0, 0.3);
  EXPECT_NEAR(shifted.jitterMean, 0.0 + 5.0 / (c.frames - 1), 0.2);  // only frame 1 jumps
  EXPECT_NEAR(alternating.jitterMean, 2.0, 0.15);
  // A shift is smooth over the surface: the 5x5 mean keeps it whole.
  EXPECT_NEAR(alternating.jitterSmoothMean, 2.0, 0.1);
  EXPECT_NEAR(shifted.jitterSmoothMean, 5.0 / (c.frames - 1), 0.1);
  EXPECT_NEAR(alternating.driftMedianLast, 2.0 * ((c.frames - 1) % 2), 0.15);
}
