// SPDX-License-Identifier: GPL-3.0-or-later
// Generator tests: determinism, ground truth consistent with the image, scale, exact homography.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "generator/scene_renderer.hpp"

using namespace retexture::synth;

namespace {

SceneConfig quiet(SceneKind kind) {
  SceneConfig c;
  c.kind = kind;
  c.noiseSigma = 0;
  c.blurSamples = 1;
  return c;
}

bool sameBits(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  return true;
}

// |image - 255 * gain * (albedo(gt) * shade + highlight)| over the region, away from its outline
// (saturating at 255, as the camera does).
std::vector<float> residuals(const SceneRenderer& r, const ClipFrame& f, cv::Vec2f shift) {
  cv::Mat1b inner;
  cv::erode(f.mask, inner, cv::Mat(), cv::Point(-1, -1), 2);
  cv::Mat2f map = f.gt.clone();
  for (auto& v : map) v = std::isfinite(v[0]) ? v + shift : cv::Vec2f(0, 0);
  cv::Mat3f albedo;
  cv::remap(r.albedo(), albedo, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  std::vector<float> out;
  for (int y = 0; y < f.mask.rows; ++y)
    for (int x = 0; x < f.mask.cols; ++x) {
      if (!inner(y, x)) continue;
      const float lit = f.highlight.empty() ? 0.0f : f.highlight(y, x);
      const cv::Vec3f expect = albedo(y, x) * f.shade(y, x) + cv::Vec3f::all(lit);
      for (int c = 0; c < 3; ++c)
        out.push_back(std::fabs(f.image(y, x)[c] - std::min(255.0f, 255 * f.gain[c] * expect[c])));
    }
  return out;
}

double quantile(std::vector<float> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[static_cast<size_t>(q * (v.size() - 1))];
}

double mean(const std::vector<float>& v) {
  double s = 0;
  for (float x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

class EveryScene : public ::testing::TestWithParam<SceneKind> {};

}  // namespace

TEST_P(EveryScene, DeterministicForASeedAndInAnyOrder) {
  SceneConfig c;
  c.kind = GetParam();
  SceneRenderer a(c), b(c);
  const ClipFrame a17 = a.render(17);
  b.render(30);
  const ClipFrame b17 = b.render(17);
  EXPECT_TRUE(sameBits(a17.image, b17.image));
  EXPECT_TRUE(sameBits(a17.gt, b17.gt));
  EXPECT_TRUE(sameBits(a17.mask, b17.mask));
  c.seed = 2;
  SceneRenderer other(c);
  EXPECT_FALSE(sameBits(a17.image, other.render(17).image));
}

TEST_P(EveryScene, GroundTruthIsFiniteExactlyInsideTheMaskAndWithinTheExtent) {
  SceneRenderer r(quiet(GetParam()));
  const cv::Size2d ext = r.extent();
  for (int i : {0, 45, 89}) {
    const ClipFrame f = r.render(i);
    int region = 0;
    for (int y = 0; y < f.mask.rows; ++y)
      for (int x = 0; x < f.mask.cols; ++x) {
        const cv::Vec2f g = f.gt(y, x);
        const bool finite = std::isfinite(g[0]) && std::isfinite(g[1]);
        ASSERT_EQ(finite, f.mask(y, x) != 0) << "at " << x << "," << y << " frame " << i;
        if (!finite) continue;
        ++region;
        EXPECT_GE(g[0], -1e-3);
        EXPECT_LE(g[0], ext.width + 1e-3);
        EXPECT_GE(g[1], -1e-3);
        EXPECT_LE(g[1], ext.height + 1e-3);
      }
    EXPECT_GT(region, 5000) << "frame " << i;
  }
}

TEST_P(EveryScene, ImageIsTheAlbedoAtTheGroundTruthTimesShading) {
  SceneRenderer r(quiet(GetParam()));
  const ClipFrame f = r.render(40);
  const std::vector<float> res = residuals(r, f, {0, 0});
  ASSERT_GT(res.size(), 10000u);
  // Supersampling averages 3x3 sub-samples, the truth is the centre one: a fraction of a level.
  EXPECT_LT(mean(res), 0.8);
  EXPECT_LT(quantile(res, 0.99), 4.0);
}

TEST_P(EveryScene, KeyFrameScaleIsAboutOneTexturePxPerImagePx) {
  SceneRenderer r(quiet(GetParam()));
  const ClipFrame f = r.render(0);
  std::vector<float> scale;
  for (int y = 1; y + 1 < f.gt.rows; ++y)
    for (int x = 1; x + 1 < f.gt.cols; ++x) {
      if (!f.mask(y, x - 1) || !f.mask(y, x + 1) || !f.mask(y - 1, x) || !f.mask(y + 1, x))
        continue;
      const cv::Vec2f dx = 0.5f * (f.gt(y, x + 1) - f.gt(y, x - 1));
      const cv::Vec2f dy = 0.5f * (f.gt(y + 1, x) - f.gt(y - 1, x));
      scale.push_back(std::sqrt(std::fabs(dx[0] * dy[1] - dx[1] * dy[0])));
    }
  const double median = quantile(scale, 0.5);
  EXPECT_GT(median, 0.85);
  EXPECT_LT(median, 1.25);
}

INSTANTIATE_TEST_SUITE_P(Scenes, EveryScene, ::testing::ValuesIn(allScenes()),
                         [](const auto& info) {
                           std::string n = sceneName(info.param);
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

// The hard scenes, except h264 (its image is the codec's; its truth is the fabric cloth's, tested
// in test_synth_hard_scenes).
std::vector<SceneKind> uncompressedHardScenes() {
  std::vector<SceneKind> out = hardScenes();
  out.erase(std::remove(out.begin(), out.end(), SceneKind::H264), out.end());
  return out;
}

INSTANTIATE_TEST_SUITE_P(HardScenes, EveryScene, ::testing::ValuesIn(uncompressedHardScenes()),
                         [](const auto& info) {
                           std::string n = sceneName(info.param);
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

TEST(Generator, ShiftedGroundTruthDoesNotMatchTheImage) {
  // The consistency check above can fail: 3 px off, a textured albedo no longer matches.
  for (SceneKind k : {SceneKind::ClothFabric, SceneKind::Fast}) {
    SceneRenderer r(quiet(k));
    const ClipFrame f = r.render(20);
    EXPECT_GT(mean(residuals(r, f, {3, 0})), 3 * mean(residuals(r, f, {0, 0})) + 0.5)
        << sceneName(k);
  }
}

TEST(Generator, PanelIsAnExactHomographyOfItsSurfaceCoordinates) {
  SceneRenderer r(quiet(SceneKind::Panel));
  for (int i : {0, 33, 77}) {
    const ClipFrame f = r.render(i);
    std::vector<cv::Point2f> src, dst;
    for (int y = 0; y < f.mask.rows; y += 3)
      for (int x = 0; x < f.mask.cols; x += 3)
        if (f.mask(y, x)) {
          src.emplace_back(f.gt(y, x)[0], f.gt(y, x)[1]);
          dst.emplace_back(static_cast<float>(x), static_cast<float>(y));
        }
    const cv::Mat h = cv::findHomography(src, dst, 0);
    ASSERT_FALSE(h.empty());
    std::vector<cv::Point2f> proj;
    cv::perspectiveTransform(src, proj, h);
    double worst = 0;
    for (size_t j = 0; j < proj.size(); ++j)
      worst = std::max(worst, double(cv::norm(proj[j] - dst[j])));
    EXPECT_LT(worst, 0.02) << "frame " << i;
  }
}

TEST(Generator, SurfaceMovesBetweenFrames) {
  // The surface seen at a pixel changes, on average over the clip, by well over 10 px.
  for (SceneKind k : allScenes()) {
    SceneRenderer r(quiet(k));
    const ClipFrame a = r.render(0);
    double sum = 0;
    int n = 0;
    for (int i = 15; i < 90; i += 15, ++n) {
      const ClipFrame b = r.render(i);
      std::vector<float> moved;
      for (int y = 0; y < a.mask.rows; ++y)
        for (int x = 0; x < a.mask.cols; ++x)
          if (a.mask(y, x) && b.mask(y, x))
            moved.push_back(static_cast<float>(cv::norm(a.gt(y, x) - b.gt(y, x))));
      sum += quantile(moved, 0.5);
    }
    EXPECT_GT(sum / n, 12.0) << sceneName(k);
    std::printf("%s: mean median motion %.1f px\n", sceneName(k), sum / n);
  }
}

TEST(Generator, FastSceneIsMotionBlurred) {
  SceneConfig blurred = quiet(SceneKind::Fast);
  blurred.blurSamples = 0;  // scene default
  SceneRenderer a(blurred), b(quiet(SceneKind::Fast));
  const ClipFrame fa = a.render(10), fb = b.render(10);
  EXPECT_TRUE(sameBits(fa.gt, fb.gt));  // truth at the shutter's centre
  // Blur removes high frequencies: less gradient energy.
  cv::Mat ga, gb;
  cv::Laplacian(fa.image, ga, CV_32F);
  cv::Laplacian(fb.image, gb, CV_32F);
  EXPECT_LT(cv::norm(ga), 0.8 * cv::norm(gb));
}

TEST(Generator, ScalesWithTheFrameSize) {
  SceneConfig small = quiet(SceneKind::ClothFabric), big = small;
  big.width = 1280;
  big.height = 720;
  big.supersample = 1;
  const ClipFrame a = SceneRenderer(small).render(0), b = SceneRenderer(big).render(0);
  const double ratio = double(cv::countNonZero(b.mask)) / cv::countNonZero(a.mask);
  EXPECT_NEAR(ratio, 1.5 * 1.5, 0.1);
}
