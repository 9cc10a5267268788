// SPDX-License-Identifier: GPL-3.0-or-later
// Render-stage look (issue 20): ratio shading, fractional outline coverage and mip level choice.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "owned_frame.hpp"
#include "polygon_coverage.hpp"
#include "render/compositor.hpp"
#include "render/mip_sampler.hpp"
#include "render/shade_field.hpp"
#include "render/texture.hpp"
#include "render/uv_warper.hpp"
#include "visibility/feather.hpp"

using namespace retexture;

namespace {

FrameView grayView(cv::Mat1b& m) {
  FrameView v;
  v.format = PixelFormat::GRAY8;
  v.width = m.cols;
  v.height = m.rows;
  v.data[0] = m.data;
  v.stride[0] = static_cast<int>(m.step[0]);
  return v;
}

// A smooth shade field between 0.45 and 1.0 (folds about 60 px apart).
float shadeAt(int x, int y) {
  return static_cast<float>(0.725 + 0.25 * std::sin(x / 9.0) * std::cos(y / 11.0) +
                            0.025 * std::cos(x / 5.0));
}

// Full coverage over `box`, uv = texel (x, y) * scale.
UvMap identityMap(cv::Rect box, float scale, uint8_t coverage = 255) {
  UvMap m;
  m.box = box;
  m.uv.create(box.size());
  for (int y = 0; y < box.height; ++y)
    for (int x = 0; x < box.width; ++x) m.uv(y, x) = cv::Vec2f(x * scale, y * scale);
  m.coverage = cv::Mat1b(box.size(), coverage);
  return m;
}

}  // namespace

// ---- Ratio shading ----

TEST(RatioShading, TransfersAKnownShadeField) {
  // image = albedo 210 * shade; a grey texture of luma 120 at weight 0 must come out as
  // 120 * shade / (the shade's median): the ratio follows the field within 3 %.
  cv::Mat1b image(120, 160);
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x)
      image(y, x) = cv::saturate_cast<uint8_t>(210.f * shadeAt(x, y));
  const cv::Mat1b original = image.clone();
  Texture texture;
  ASSERT_TRUE(texture.fromBgr(cv::Mat3b(32, 32, cv::Vec3b(120, 120, 120))));
  CompositeOptions o;
  o.shading = ShadingModel::Ratio;
  o.shadingWeight = 0.0;
  const cv::Rect box(0, 0, image.cols, image.rows);
  FrameView v = grayView(image);
  Compositor().composite(identityMap(box, 1.f), texture, o, v);

  std::vector<float> shades;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) shades.push_back(shadeAt(x, y));
  std::nth_element(shades.begin(), shades.begin() + shades.size() / 2, shades.end());
  const float level = shades[shades.size() / 2];
  double worst = 0, sum = 0;
  int n = 0;
  for (int y = 6; y < image.rows - 6; ++y)
    for (int x = 6; x < image.cols - 6; ++x) {
      const float ratio = image(y, x) / 120.f, expected = shadeAt(x, y) / level;
      if (expected > 1.25f) continue;  // above the 97th percentile: the highlight term's
      const double e = std::abs(ratio / expected - 1.f);
      worst = std::max(worst, e), sum += e, ++n;
    }
  EXPECT_LT(sum / n, 0.015);
  EXPECT_LT(worst, 0.05);
  // At weight 1 the texture keeps its own luma exactly.
  cv::Mat1b again = original.clone();
  FrameView w = grayView(again);
  o.shadingWeight = 1.0;
  Compositor().composite(identityMap(box, 1.f), texture, o, w);
  EXPECT_EQ(cv::countNonZero(again != 120), 0);
}

// Every pixel, whatever path draws it (16-lane groups with full coverage, groups with a gap,
// the row's tail) and on an odd-sized box, equals the ratio formula evaluated per pixel from the
// same ShadeField: Y = Yi + a * (Yt * f + (1 - m) * max(0, Yi - knee) - Yi), f = m + (1 - m) g.
TEST(RatioShading, EveryPixelFollowsTheFormulaOnAnOddBox) {
  cv::Mat1b image(121, 173);
  cv::RNG rng(7);
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x)
      image(y, x) = cv::saturate_cast<uint8_t>(230.f * shadeAt(x, y) + rng.uniform(-6, 6));
  cv::Mat3b pattern(64, 64);
  rng.fill(pattern, cv::RNG::UNIFORM, 0, 256);
  Texture texture;
  ASSERT_TRUE(texture.fromBgr(pattern));
  const cv::Rect box(3, 2, 167, 117);  // odd width and height
  UvMap map = identityMap(box, 1.f);
  for (int y = 0; y < box.height; y += 3) map.coverage(y, 37) = 0;   // mixed 16-lane groups
  for (int y = 1; y < box.height; y += 4) map.coverage(y, 70) = 90;  // fractional coverage
  CompositeOptions o;
  o.shading = ShadingModel::Ratio;
  o.shadingWeight = 0.3;
  o.filter = TextureFilter::Bilinear;
  ShadeField field;
  field.estimate(image(box).clone(), map.coverage, 0);
  ASSERT_TRUE(field.valid());
  ASSERT_EQ(field.gain().size(), box.size());
  cv::Mat1b out = image.clone();
  FrameView v = grayView(out);
  Compositor().composite(map, texture, o, v);
  const float m = 0.3f;
  int wrong = 0;
  for (int y = 0; y < box.height; ++y)
    for (int x = 0; x < box.width; ++x) {
      const int yi = image(box.y + y, box.x + x);
      const float yt = texture.bgryLevels()[0].at<cv::Vec4b>(y % 64, x % 64)[3];
      const float f = m + (1.f - m) * field.gain()(y, x);
      const float target = yt * f + (1.f - m) * field.highlight(static_cast<float>(yi));
      const float a = map.coverage(y, x) / 255.f;
      const int expected = cvRound(yi + (std::min(std::max(cvRound(target), 0), 255) - yi) * a);
      wrong += std::abs(out(box.y + y, box.x + x) - expected) > 1;
    }
  EXPECT_EQ(wrong, 0);
  // Outside the box nothing changed.
  cv::Mat1b outside = out != image;
  outside(box).setTo(0);
  EXPECT_EQ(cv::countNonZero(outside), 0);
}

// Subsampled chroma, whatever path draws it (16-sample groups, groups with a gap, the row's tail)
// in the planar, the interleaved and the packed layout: C = Ci + a (clamp(round(128 + f (Ct -
// 128))) - Ci), a the block's mean coverage and f = m + (1 - m) g at the block's first pixel.
TEST(RatioShading, EveryChromaSampleFollowsTheFormula) {
  cv::Mat3b cells(32, 32), pattern;
  cv::RNG(11).fill(cells, cv::RNG::UNIFORM, 0, 256);
  cv::resize(cells, pattern, {64, 64}, 0, 0, cv::INTER_NEAREST);  // constant over 2x2 texels
  Texture texture;
  ASSERT_TRUE(texture.fromBgr(pattern));
  const cv::Mat3b& yuv = texture.yuv(YuvMatrix::Bt601, true);
  const cv::Rect box(4, 2, 150, 100);  // even origin: chroma blocks lie inside the box
  UvMap map = identityMap(box, 1.f);
  for (int y = 0; y < box.height; y += 5) map.coverage(y, 41) = 0;  // mixed groups, a < 1
  CompositeOptions o;
  o.shading = ShadingModel::Ratio, o.shadingWeight = 0.3, o.filter = TextureFilter::Bilinear;
  const float m = 0.3f;
  for (const PixelFormat format : {PixelFormat::I420, PixelFormat::NV12, PixelFormat::YUY2}) {
    SCOPED_TRACE(toString(format));
    OwnedFrame frame(format, 160, 106, 3);
    const OwnedFrame before = frame;
    FrameView v = frame.view();
    cv::Mat1b luma(frame.height, frame.width);
    for (int y = 0; y < frame.height; ++y)
      for (int x = 0; x < frame.width; ++x) luma(y, x) = before.planes[0][before.pixel(x, y)];
    ShadeField field;
    field.estimate(luma(box).clone(), map.coverage, 16);
    ASSERT_TRUE(field.valid());
    const cv::Mat1f gain = field.gain();
    Compositor().composite(map, texture, o, v);
    const int sy = frame.chromaSy();
    int wrong = 0, checked = 0;
    for (int by = 0; by < box.height / sy; ++by)
      for (int bx = 0; bx < box.width / 2; ++bx) {
        int sum = 0;
        for (int y = by * sy; y < by * sy + sy; ++y)
          for (int x = 2 * bx; x < 2 * bx + 2; ++x) sum += map.coverage(y, x);
        const int n = 2 * sy, alphaByte = (sum + n / 2) / n;
        const float a = alphaByte / 255.f, f = m + (1.f - m) * gain(by * sy, 2 * bx);
        for (int c = 0; c < 2; ++c) {
          const auto [plane, off] = frame.chroma(box.x / 2 + bx, box.y / sy + by, c);
          const int ci = before.planes[plane][off];
          const float ct = yuv((by * sy) % 64 / 2 * 2, (2 * bx) % 64)[1 + c];
          const int target = std::min(std::max(cvRound(128.f + f * (ct - 128.f)), 0), 255);
          const int expected = cvRound(ci + (target - ci) * a);
          wrong += std::abs(frame.planes[plane][off] - expected) > 1;
          ++checked;
        }
      }
    EXPECT_GT(checked, 2 * 70 * 45);
    EXPECT_EQ(wrong, 0);
  }
}

// The field keeps its buffers across frames; a smaller box after a larger one is a view into
// them. Its gain must not depend on what the larger frame left beyond the view: two fields that
// first saw a black and a white larger frame give the same gain on the next, smaller one.
TEST(RatioShading, GainDoesNotDependOnWhatAnEarlierFrameLeft) {
  cv::Mat1b next(61, 87);
  for (int y = 0; y < next.rows; ++y)
    for (int x = 0; x < next.cols; ++x)
      next(y, x) = cv::saturate_cast<uint8_t>(200.f * shadeAt(x, y));
  const cv::Mat1b full(next.size(), 255);
  ShadeField afterBlack, afterWhite;
  afterBlack.estimate(cv::Mat1b(120, 160, uint8_t(0)), cv::Mat1b(120, 160, 255), 0);
  afterWhite.estimate(cv::Mat1b(120, 160, 250), cv::Mat1b(120, 160, 255), 0);
  afterBlack.estimate(next, full, 0);
  afterWhite.estimate(next, full, 0);
  ASSERT_TRUE(afterBlack.valid() && afterWhite.valid());
  EXPECT_EQ(cv::norm(afterBlack.gain(), afterWhite.gain(), cv::NORM_INF), 0.0);
}

// The estimate runs in bands of rows, one per thread: the field must not depend on how many.
TEST(RatioShading, GainIsTheSameForAnyThreadCount) {
  cv::Mat1b luma(600, 540);
  for (int y = 0; y < luma.rows; ++y)
    for (int x = 0; x < luma.cols; ++x)
      luma(y, x) = cv::saturate_cast<uint8_t>(200.f * shadeAt(x / 4, y / 4) + ((x ^ y) & 7));
  cv::Mat1b coverage(luma.size(), uint8_t(0));
  cv::ellipse(coverage, {270, 300}, {250, 290}, 0, 0, 360, 255, cv::FILLED);
  const int threads = cv::getNumThreads();
  cv::Mat1f gains[2];
  float knees[2];
  for (int k = 0; k < 2; ++k) {
    cv::setNumThreads(k == 0 ? 1 : 4);
    ShadeField field;
    field.estimate(luma, coverage, 16);
    ASSERT_TRUE(field.valid());
    gains[k] = field.gain(), knees[k] = field.knee();
  }
  cv::setNumThreads(threads);
  EXPECT_EQ(knees[0], knees[1]);
  EXPECT_EQ(cv::norm(gains[0], gains[1], cv::NORM_INF), 0.0);
}

TEST(RatioShading, AFinePrintStaysOutOfTheShade) {
  // A 2 px weave of +-20 % on a flat shade: the low-pass keeps it out of the gain.
  cv::Mat1b luma(80, 80);
  for (int y = 0; y < luma.rows; ++y)
    for (int x = 0; x < luma.cols; ++x) luma(y, x) = ((x / 2 + y / 2) & 1) ? 180 : 120;
  ShadeField field;
  field.estimate(luma, cv::Mat1b(luma.size(), 255), 0);
  ASSERT_TRUE(field.valid());
  double minGain = 10, maxGain = 0;
  for (int y = 8; y < 72; ++y)
    for (int x = 8; x < 72; ++x)
      minGain = std::min<double>(minGain, field.gain()(y, x)),
      maxGain = std::max<double>(maxGain, field.gain()(y, x));
  EXPECT_GT(minGain, 0.93);
  EXPECT_LT(maxGain, 1.07);
}

TEST(RatioShading, HighlightsAreAdded) {
  // A bright spot above the diffuse fit's knee: a dark texture there gets the excess as light.
  cv::Mat1b image(80, 80, 100);
  cv::circle(image, {40, 40}, 3, 250, cv::FILLED);
  Texture texture;
  ASSERT_TRUE(texture.fromBgr(cv::Mat3b(16, 16, cv::Vec3b(40, 40, 40))));
  CompositeOptions o;
  o.shadingWeight = 0.0;
  FrameView v = grayView(image);
  Compositor().composite(identityMap({0, 0, 80, 80}, 1.f), texture, o, v);
  EXPECT_NEAR(image(10, 10), 40, 1);   // diffuse: gain 1
  EXPECT_GT(image(40, 40), 40 + 100);  // the spot's excess over the knee is added
}

// ---- Fractional coverage ----

TEST(OutlineCoverage, FeatheredPolygonMatchesItsArea) {
  // A slanted quadrilateral rasterised at pixel centres (a staircase), feathered: along the
  // outline the coverage follows the true pixel-area fraction.
  const std::vector<cv::Point2f> poly = {
      {20.3f, 14.7f}, {97.6f, 25.2f}, {84.1f, 90.4f}, {28.8f, 72.9f}};
  cv::Mat1b mask(110, 120), coverage;
  cv::Mat1f truth(mask.size());
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      mask(y, x) = cv::pointPolygonTest(poly, cv::Point2f(x, y), false) >= 0 ? 255 : 0;
      truth(y, x) = polygonCoverage(poly, x, y);
    }
  ASSERT_TRUE(Feather().apply(mask, coverage));
  double feathered = 0, hard = 0;
  int n = 0;
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x) {
      if (truth(y, x) <= 0.f || truth(y, x) >= 1.f) continue;
      feathered += std::abs(coverage(y, x) / 255.f - truth(y, x));
      hard += std::abs(mask(y, x) / 255.f - truth(y, x));
      ++n;
    }
  ASSERT_GT(n, 200);
  EXPECT_LT(feathered / n, 0.12);
  EXPECT_LT(feathered / n, 0.6 * hard / n);  // the staircase is about twice as far off
}

TEST(OutlineCoverage, WarpedCoverageFollowsASubPixelShift) {
  // The feathered key coverage of a square, moved by (0.4, 0.3) px through a two-triangle mesh:
  // the warped coverage matches the shifted square's true coverage.
  const std::vector<cv::Point2f> key = {{20, 20}, {60, 20}, {60, 60}, {20, 60}};
  cv::Mat1b mask(80, 80, uint8_t{0}), coverage;
  mask(cv::Rect(20, 20, 41, 41)) = 255;
  ASSERT_TRUE(Feather().apply(mask, coverage));
  UvMap keyMap = identityMap({0, 0, 80, 80}, 1.f);
  keyMap.coverage = coverage;
  std::vector<cv::Point2f> cur;
  for (const cv::Point2f& p : key) cur.push_back(p + cv::Point2f(0.4f, 0.3f));
  UvMap out;
  UvWarper().warp(keyMap, key, cur, {{0, 1, 2}, {0, 2, 3}}, {80, 80}, out);
  ASSERT_FALSE(out.empty());
  const std::vector<cv::Point2f> square = {{19.5f + 0.4f, 19.5f + 0.3f},
                                           {60.5f + 0.4f, 19.5f + 0.3f},
                                           {60.5f + 0.4f, 60.5f + 0.3f},
                                           {19.5f + 0.4f, 60.5f + 0.3f}};
  double err = 0;
  int n = 0;
  for (int y = out.box.y; y < out.box.br().y; ++y)
    for (int x = out.box.x; x < out.box.br().x; ++x) {
      const float t = polygonCoverage(square, x, y);
      if (t <= 0.f || t >= 1.f) continue;
      err += std::abs(out.coverage(y - out.box.y, x - out.box.x) / 255.f - t);
      ++n;
    }
  ASSERT_GT(n, 100);
  EXPECT_LT(err / n, 0.12);  // acceptance: 0.15
}

// ---- Mip levels ----

TEST(MipLevel, FollowsTheUvScale) {
  for (const float scale : {0.5f, 1.f, 2.f, 4.f, 8.f})
    EXPECT_FLOAT_EQ(MipSampler::level({scale, 0}, {0, scale}), std::log2(scale)) << scale;
  for (const float scale : {1.3f, 3.f, 5.5f})
    EXPECT_NEAR(MipSampler::level({scale, 0}, {0, scale}), std::log2(scale), 0.01) << scale;
  // The longer axis of the footprint decides (isotropic trilinear), rotated or not.
  EXPECT_NEAR(MipSampler::level({1.f, 0}, {0, 4.f}), 2.f, 1e-6);
  EXPECT_NEAR(MipSampler::level({2.f * 0.6f, 2.f * 0.8f}, {-0.8f, 0.6f}), 1.f, 1e-6);
}

TEST(MipLevel, MinifiedCheckerSamplesItsLevel) {
  // A 1-texel checker at 2 and 4 texels per pixel: trilinear reads levels 1 and 2 (grey), where
  // bilinear reads level 0 and aliases; at 1 texel per pixel both read level 0 alike.
  cv::Mat3b checker(64, 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      checker(y, x) = ((x + y) & 1) ? cv::Vec3b(220, 220, 220) : cv::Vec3b(20, 20, 20);
  Texture texture;
  ASSERT_TRUE(texture.fromBgr(checker));
  ASSERT_GE(texture.bgryLevels().size(), 5u);
  EXPECT_EQ(texture.bgryLevels()[1].size(), cv::Size(32, 32));
  for (const float scale : {2.f, 4.f}) {
    const UvMap map = identityMap({0, 0, 24, 24}, scale);
    cv::Mat tri(24, 24, CV_8UC4), bil(24, 24, CV_8UC4);
    MipSampler::sampleRows(texture.bgryLevels(), map.uv, map.coverage, 0, 24, TextureWrap::Repeat,
                           true, tri);
    MipSampler::sampleRows(texture.bgryLevels(), map.uv, map.coverage, 0, 24, TextureWrap::Repeat,
                           false, bil);
    double triMin, triMax;
    cv::minMaxLoc(tri.reshape(1), &triMin, &triMax);
    EXPECT_GE(triMin, 115) << scale;
    EXPECT_LE(triMax, 125) << scale;
    // Bilinear hits one colour of the checker at every even texel: aliased to black.
    EXPECT_GT(std::abs(cv::mean(bil)[0] - 120.0), 80.0) << scale;
  }
  const UvMap unit = identityMap({0, 0, 24, 24}, 1.f);
  cv::Mat tri(24, 24, CV_8UC4), bil(24, 24, CV_8UC4);
  MipSampler::sampleRows(texture.bgryLevels(), unit.uv, unit.coverage, 0, 24, TextureWrap::Repeat,
                         true, tri);
  MipSampler::sampleRows(texture.bgryLevels(), unit.uv, unit.coverage, 0, 24, TextureWrap::Repeat,
                         false, bil);
  EXPECT_EQ(cv::norm(tri, bil, cv::NORM_INF), 0.0);
}

// Trilinear sampling of a strip whose scale varies from 1.3 to 6 texels per pixel (several levels,
// blocks that read one level and blocks that blend two, undrawn columns on the footprint grid):
// every drawn pixel equals the blend, at its 16-column block's level, of bilinear samples of the
// two levels around it. The block's level is that of the largest footprint among its drawn pixels
// at every 4th column and row, and the blend fraction ramps over the middle half of each level.
// Luma planes sample the one-channel pyramids: every level must be the luma channel of the
// colour pyramid's level, and sampling it must give that channel of the colour samples, so that
// YUV and GRAY8 frames get the same luma as before.
TEST(MipLevel, LumaPyramidSamplesTheColourPyramidsLuma) {
  cv::Mat3b pattern(96, 80);
  cv::RNG(5).fill(pattern, cv::RNG::UNIFORM, 0, 256);
  Texture texture;
  ASSERT_TRUE(texture.fromBgr(pattern));
  const auto& yuv = texture.yuvLevels(YuvMatrix::Bt709, true);
  const auto& luma = texture.yuvLumaLevels(YuvMatrix::Bt709, true);
  const auto& bgry = texture.bgryLevels();
  const auto& gray = texture.grayLevels();
  ASSERT_EQ(luma.size(), yuv.size());
  ASSERT_EQ(gray.size(), bgry.size());
  auto channelOf = [](const cv::Mat& m, int c) {
    cv::Mat out;
    cv::extractChannel(m, out, c);
    return out;
  };
  for (size_t k = 0; k < yuv.size(); ++k) {
    ASSERT_EQ(luma[k].type(), CV_8UC1);
    EXPECT_EQ(cv::norm(luma[k], channelOf(yuv[k], 0), cv::NORM_INF), 0.0) << "level " << k;
  }
  for (size_t k = 0; k < bgry.size(); ++k)
    EXPECT_EQ(cv::norm(gray[k], channelOf(bgry[k], 3), cv::NORM_INF), 0.0) << "level " << k;
  // Minified along x from 1.2 to 5 texels per pixel: blocks read one level or blend two.
  const cv::Size size(90, 8);
  cv::Mat2f uv(size);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      uv(y, x) = cv::Vec2f(1.f + 1.2f * x + 3.8f * x * x / (2.f * size.width), 2.f + 3.f * y);
  const cv::Mat1b coverage(size, 255);
  cv::Mat colour(size, CV_8UC3), alone(size, CV_8UC1);
  MipSampler::sampleRows(yuv, uv, coverage, 0, size.height, TextureWrap::Repeat, true, colour);
  MipSampler::sampleRows(luma, uv, coverage, 0, size.height, TextureWrap::Repeat, true, alone);
  EXPECT_EQ(cv::norm(alone, channelOf(colour, 0), cv::NORM_INF), 0.0);
}

TEST(MipLevel, EveryDrawnPixelBlendsTheTwoLevelsAroundItsBlocksFootprint) {
  cv::Mat3b pattern(128, 128);
  cv::RNG(3).fill(pattern, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(pattern, pattern, cv::Size(3, 3), 0.8);
  Texture texture;
  ASSERT_TRUE(texture.fromBgr(pattern));
  const auto& levels = texture.bgryLevels();
  const cv::Size size(101, 9);
  cv::Mat2f uv(size);
  cv::Mat1b coverage(size, 255);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const float s = 1.3f + 4.7f * x / (size.width - 1);  // texels per pixel along x and y
      uv(y, x) = cv::Vec2f(2.f + 1.3f * x + 4.7f * x * x / (2.f * (size.width - 1)), 3.f + s * y);
    }
  for (int x = 5; x < size.width; x += 23) coverage.col(x).setTo(0);
  cv::Mat tri(size, CV_8UC4);
  MipSampler::sampleRows(levels, uv, coverage, 0, size.height, TextureWrap::Clamp, true, tri);
  const int block = MipSampler::kBlockColumns;
  std::vector<float> blockLambda((size.width + block - 1) / block, 0.f);
  // The sampler's footprint grid: every 8th column of every 4th row.
  for (int y = 0; y < size.height; y += 4)
    for (int x = 0; x < size.width; x += 8) {
      if (!coverage(y, x)) continue;
      const int xn = x + 1 < size.width ? x + 1 : x - 1, yn = y + 1 < size.height ? y + 1 : y - 1;
      const float lambda = MipSampler::level(uv(y, xn) - uv(y, x), uv(yn, x) - uv(y, x));
      blockLambda[x / block] = std::max(blockLambda[x / block], lambda);
    }
  int wrong = 0, checked = 0;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      if (!coverage(y, x)) continue;
      const float lambda = blockLambda[x / block];
      const int a = std::min(static_cast<int>(lambda), static_cast<int>(levels.size()) - 2);
      // The blend ramps over the middle of a level: kPureBand around a whole level reads that
      // level alone.
      const float band = MipSampler::kPureBand;
      const float f =
          std::min(std::max((std::min(lambda - a, 1.f) - band) / (1.f - 2.f * band), 0.f), 1.f);
      cv::Vec4f sample[2];
      for (int k = 0; k < 2; ++k) {
        const cv::Mat& lv = levels[a + k];
        const float sx = float(lv.cols) / levels[0].cols, sy = float(lv.rows) / levels[0].rows;
        cv::Mat1f mx(1, 1, (uv(y, x)[0] + 0.5f) * sx - 0.5f),
            my(1, 1, (uv(y, x)[1] + 0.5f) * sy - 0.5f);
        cv::Mat out;
        cv::remap(lv, out, mx, my, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
        sample[k] = cv::Vec4f(out.at<cv::Vec4b>(0, 0));
      }
      const uint8_t* got = tri.ptr<uint8_t>(y) + 4 * x;
      for (int c = 0; c < 4; ++c)
        wrong += std::abs(got[c] - (sample[0][c] + (sample[1][c] - sample[0][c]) * f)) > 2.f;
      ++checked;
    }
  EXPECT_GT(checked, 700);
  EXPECT_EQ(wrong, 0);
  // The strip has blocks that read one level and blocks that blend two, over three levels.
  int pure = 0, blending = 0;
  for (const float lambda : blockLambda) {
    const float frac = lambda - std::floor(lambda);
    (frac > MipSampler::kPureBand && frac < 1.f - MipSampler::kPureBand ? blending : pure) += 1;
  }
  EXPECT_GE(pure, 2);
  EXPECT_GE(blending, 2);
  EXPECT_GE(std::floor(blockLambda.back()) - std::floor(blockLambda.front()), 2.f);
}
