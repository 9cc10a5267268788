// SPDX-License-Identifier: GPL-3.0-or-later
// The hard scenes' defining properties: the satin's sheen moves and the satin moves fast, the hand
// crosses and leaves, the turned-away surface is hidden then seen again, the exposure changes,
// the h264 clip is compressed at the webcam bitrate, the look-alike table touches only mid-clip;
// and the metrics (occluder textured, returning-surface drift) measure what they say.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "generator/cylinder_surface.hpp"
#include "generator/hand_surface.hpp"
#include "generator/lookalike_surface.hpp"
#include "generator/scene_renderer.hpp"
#include "metrics/clip_runner.hpp"
#include "metrics/perfect_tracker.hpp"
#include "metrics/returning_surface.hpp"
#include "metrics/static_paste.hpp"
#include "metrics/surface_lookup.hpp"

using namespace retexture;
using namespace retexture::synth;

namespace {

// Exact and cheap: no noise, no blur, no supersampling (the truth is the centre sample anyway).
SceneConfig quick(SceneKind kind) {
  SceneConfig c;
  c.kind = kind;
  c.noiseSigma = 0;
  c.blurSamples = 1;
  c.supersample = 1;
  return c;
}

double median(std::vector<float> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

// Image motion of the region's surface points from frame a to frame b (px), per pixel of a.
std::vector<float> imageMotion(const ClipFrame& a, const ClipFrame& b) {
  cv::Mat2f pos(b.mask.size());
  for (int y = 0; y < pos.rows; ++y)
    for (int x = 0; x < pos.cols; ++x) pos(y, x) = cv::Vec2f(float(x), float(y));
  metrics::SurfaceLookup where;
  where.build(b.gt, b.mask, pos);
  std::vector<float> out;
  cv::Vec2f q;
  for (int y = 0; y < a.mask.rows; ++y)
    for (int x = 0; x < a.mask.cols; ++x)
      if (a.mask(y, x) && where.lookup(a.gt(y, x), q))
        out.push_back(static_cast<float>(cv::norm(q - cv::Vec2f(float(x), float(y)))));
  return out;
}

// Fraction of the key frame's visible surface lattice that frame f shows.
double keySurfaceVisible(const ClipFrame& key, const ClipFrame& f) {
  metrics::SurfaceLookup now;
  now.build(f.gt, f.mask, f.gt);
  int seen = 0, total = 0;
  cv::Vec2f unused;
  for (int y = 0; y < key.mask.rows; y += 2)
    for (int x = 0; x < key.mask.cols; x += 2) {
      if (!key.mask(y, x)) continue;
      ++total;
      seen += now.lookup(key.gt(y, x), unused);
    }
  return total ? double(seen) / total : 0;
}

// Mean of (image / 255) over (albedo(gt) * shade) per channel, on unclipped region pixels.
cv::Vec3d measuredGain(const SceneRenderer& r, const ClipFrame& f) {
  cv::Mat2f map = f.gt.clone();
  for (auto& v : map)
    if (!std::isfinite(v[0])) v = cv::Vec2f(0, 0);
  cv::Mat3f albedo;
  cv::remap(r.albedo(), albedo, map, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::Vec3d img(0, 0, 0), ref(0, 0, 0);
  for (int y = 0; y < f.mask.rows; ++y)
    for (int x = 0; x < f.mask.cols; ++x) {
      const cv::Vec3b p = f.image(y, x);
      if (!f.mask(y, x) || std::max({p[0], p[1], p[2]}) >= 250) continue;
      for (int c = 0; c < 3; ++c) {
        img[c] += p[c];
        ref[c] += 255.0 * albedo(y, x)[c] * f.shade(y, x);
      }
    }
  return cv::Vec3d(img[0] / ref[0], img[1] / ref[1], img[2] / ref[2]);
}

}  // namespace

TEST(HardScenes, ListedApartFromTheDefaultList) {
  const std::vector<SceneKind> all = allScenes(), hard = hardScenes();
  EXPECT_EQ(all.size(), 6u);  // the bench's default rows and the gate stay as they were
  EXPECT_EQ(hard.size(), 6u);
  for (SceneKind k : hard) {
    EXPECT_EQ(std::count(all.begin(), all.end(), k), 0) << sceneName(k);
    SceneKind parsed;
    EXPECT_TRUE(parseScene(sceneName(k), parsed));
    EXPECT_EQ(parsed, k);
  }
  EXPECT_EQ(sceneFrames(SceneKind::TurnBack), 120);
  EXPECT_EQ(sceneFrames(SceneKind::Satin), 90);
}

TEST(HardScenes, SatinMovesAbout30PxPerFrameAndIsBlurred) {
  SceneRenderer r(quick(SceneKind::Satin));
  std::vector<float> medians;
  for (int i = 0; i < 60; i += 5)
    medians.push_back(median(imageMotion(r.render(i), r.render(i + 1))));
  const double peak = *std::max_element(medians.begin(), medians.end());
  std::printf("satin: per-frame motion median %.1f px, peak %.1f px\n", median(medians), peak);
  EXPECT_GT(peak, 28.0);
  EXPECT_LT(peak, 45.0);
  EXPECT_GT(median(medians), 14.0);
  // The scene's default shutter blurs: less gradient energy than a single instant.
  SceneConfig blurred = quick(SceneKind::Satin);
  blurred.blurSamples = 0;
  cv::Mat ga, gb;
  cv::Laplacian(SceneRenderer(blurred).render(10).image, ga, CV_32F);
  cv::Laplacian(r.render(10).image, gb, CV_32F);
  EXPECT_LT(cv::norm(ga), 0.8 * cv::norm(gb));
}

TEST(HardScenes, SatinSheenIsBrightAndSlidesOverTheSurface) {
  SceneRenderer r(quick(SceneKind::Satin));
  std::vector<cv::Vec2d> centres;
  for (int i : {0, 8, 16, 24}) {
    const ClipFrame f = r.render(i);
    cv::Vec2d sum(0, 0);
    double weight = 0, peak = 0;
    int lit = 0, region = 0;
    for (int y = 0; y < f.mask.rows; ++y)
      for (int x = 0; x < f.mask.cols; ++x) {
        if (!f.mask(y, x)) continue;
        ++region;
        const double h = f.highlight(y, x);
        peak = std::max(peak, h);
        lit += h > 0.1;
        sum += h * cv::Vec2d(f.gt(y, x));
        weight += h;
      }
    EXPECT_GT(255 * peak, 60.0) << "frame " << i;  // a sheen, not a tint
    EXPECT_GT(lit, region / 50) << "frame " << i;
    centres.push_back(sum / std::max(weight, 1e-9));
  }
  // Where the sheen sits on the cloth (surface coordinates) changes as the folds and view move.
  for (size_t i = 1; i < centres.size(); ++i)
    EXPECT_GT(cv::norm(centres[i] - centres[i - 1]), 8.0)
        << "between samples " << i - 1 << ", " << i;
  // The image carries the sheen: without it the region would be darker where it is lit.
  const ClipFrame f = r.render(8);
  double with = 0, without = 0;
  for (int y = 0; y < f.mask.rows; ++y)
    for (int x = 0; x < f.mask.cols; ++x)
      if (f.mask(y, x) && f.highlight(y, x) > 0.2) {
        with += f.image(y, x)[1];
        without += 255 * 0.58 * f.shade(y, x);  // green albedo about 0.58
      }
  const cv::Mat1b lit = (f.highlight > 0.2) & f.mask;
  EXPECT_GT(with, without + 0.15 * 255 * cv::countNonZero(lit));
}

TEST(HardScenes, HandCrossesTheRegionAndLeaves) {
  SceneRenderer r(quick(SceneKind::Hand));
  const int region = cv::countNonZero(r.render(0).mask);
  std::vector<double> centreX;
  int maxCover = 0;
  for (int i = 0; i < 90; i += 4) {
    const ClipFrame f = r.render(i);
    const int covered = cv::countNonZero(f.occluder);
    if (i < HandSurface::kEnter || i > HandSurface::kLeave) {
      EXPECT_EQ(covered, 0) << "frame " << i;
    }
    maxCover = std::max(maxCover, covered);
    if (covered > region / 50) {
      const cv::Moments m = cv::moments(f.occluder, true);
      centreX.push_back(m.m10 / m.m00);
      // Skin, not the orange knit: far more blue relative to red.
      const cv::Scalar c = cv::mean(f.image, f.occluder);
      EXPECT_GT(c[0] / c[2], 0.45) << "frame " << i;
    }
  }
  EXPECT_GT(maxCover, region / 8);  // a real occlusion, not a graze
  ASSERT_GE(centreX.size(), 3u);
  EXPECT_GT(centreX.front() - centreX.back(), 100.0);  // right to left across the region
  // The surface under the arm's path comes back into view after it has gone.
  metrics::ReturningSurface back;
  for (int i = 0; i < 90; i += 3) {
    const ClipFrame f = r.render(i);
    back.add(f.gt, f.mask);
  }
  EXPECT_GT(back.hiddenCount(), region / 10);
}

TEST(HardScenes, TurnedAwaySurfaceIsHiddenThenSeenAgain) {
  SceneRenderer r(quick(SceneKind::TurnBack));
  const ClipFrame key = r.render(0);
  const double atTurn = keySurfaceVisible(key, r.render(60));
  const double back = keySurfaceVisible(key, r.render(119));
  std::printf("turn-back: key surface visible %.2f at frame 60, %.2f at 119\n", atTurn, back);
  EXPECT_NEAR(CylinderSurface::turnBack(60), 100.0, 1e-9);
  EXPECT_LT(atTurn, 0.55);  // more than half of what the key frame saw has turned away
  EXPECT_GT(back, 0.95);    // and it all comes back
}

TEST(HardScenes, ExposureRampsGainBy40PercentWithAWhiteBalanceShift) {
  SceneRenderer r(quick(SceneKind::Exposure));
  const cv::Vec3d up = measuredGain(r, r.render(22)), down = measuredGain(r, r.render(67));
  const cv::Vec3d key = measuredGain(r, r.render(0));
  std::printf("exposure: gain at 0 %.3f, at 22 %.3f, at 67 %.3f (green)\n", key[1], up[1], down[1]);
  EXPECT_NEAR(key[1], 1.0, 0.03);
  EXPECT_NEAR(up[1], 1.4, 0.05);
  EXPECT_NEAR(down[1], 0.6, 0.05);
  // White balance: blue and red gains part from green by a few % (in opposite directions).
  const cv::Vec3f g = r.gain(40);
  EXPECT_GT(std::fabs(g[0] / g[1] - g[2] / g[1]), 0.05);
  EXPECT_NEAR(r.render(40).gain[0], g[0], 1e-6);
}

TEST(HardScenes, H264IsCompressedAtWebcamBitrateAndReproducible) {
  SceneConfig c;
  c.kind = SceneKind::H264;
  c.frames = 30;
  c.supersample = 1;
  SceneRenderer a(c), b(c);
  const ClipFrame fa = a.render(20), fb = b.render(20);
  const ClipFrame raw = a.renderUncompressed(20);
  const double kbps = a.codedBytes() * 8.0 / 1000 / (c.frames / 30.0);
  const double psnr = cv::PSNR(fa.image, raw.image);
  // High frequencies (the weave) inside the region are what the encoder drops.
  cv::Mat1b inner;
  cv::erode(raw.mask, inner, cv::Mat(), cv::Point(-1, -1), 3);
  cv::Mat lc, lr;
  cv::Laplacian(fa.image, lc, CV_32F);
  cv::Laplacian(raw.image, lr, CV_32F);
  const double detail = cv::norm(lc, cv::NORM_L2, inner) / cv::norm(lr, cv::NORM_L2, inner);
  std::printf("h264: %.0f kbit/s, PSNR %.1f dB, region detail kept %.2f\n", kbps, psnr, detail);
  EXPECT_GT(kbps, 1500 * 0.7);
  EXPECT_LT(kbps, 1500 * 1.3);
  EXPECT_EQ(cv::norm(fa.image, fb.image, cv::NORM_INF), 0.0);  // threads=1: bit-exact
  EXPECT_GT(psnr, 26.0);
  EXPECT_LT(psnr, 40.0);
  EXPECT_LT(detail, 0.8);
  EXPECT_EQ(cv::norm(fa.gt, raw.gt, cv::NORM_INF), 0.0);  // the truth is the camera's
}

TEST(HardScenes, LookalikeTableTouchesTheShirtOnlyMidClip) {
  SceneRenderer r(quick(SceneKind::Lookalike));
  const PinholeCamera& cam = r.camera();
  const int edge = static_cast<int>(
      std::lround(cam.project({0, LookalikeSurface::kTableY, LookalikeSurface::kFar}).y));
  for (int i = 0; i < 90; i += 5) {
    const ClipFrame f = r.render(i);
    // The table touches the shirt where it hides part of it (it is in front).
    const int touching = cv::countNonZero(f.occluder);
    const cv::Rect box = cv::boundingRect(f.mask);
    const int gap = edge - (box.y + box.height);
    const bool mid = i >= 35 && i <= 55;
    if (i <= 20 || i >= 75) {
      EXPECT_EQ(touching, 0) << "frame " << i;
      EXPECT_GE(gap, 8) << "frame " << i;  // wall between the shirt and the table
    }
    if (mid) {
      EXPECT_GT(touching, 500) << "frame " << i;
    }
  }
  // White on white: the table and the shirt differ by a few %, the wall by far more.
  const ClipFrame f = r.render(45);
  cv::Mat1b table = cv::Mat1b::zeros(f.mask.size());
  table(cv::Rect(0, edge + 4, f.mask.cols, f.mask.rows - edge - 4)).setTo(255);
  const cv::Scalar shirt = cv::mean(f.image, f.mask), top = cv::mean(f.image, table);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(top[c] / shirt[c], 1.0, 0.1) << "channel " << c;
  cv::Mat1b wall = ~f.mask;
  wall(cv::Rect(0, edge - 2, f.mask.cols, f.mask.rows - edge + 2)).setTo(0);
  EXPECT_LT(cv::mean(f.image, wall)[2], 0.6 * shirt[2]);
}

TEST(HardScenes, PerfectTrackerLeavesOccludersUntexturedAndReturnsExactly) {
  for (SceneKind k : {SceneKind::Hand, SceneKind::TurnBack}) {
    SceneConfig c = quick(k);
    c.frames = sceneFrames(k);
    c.width = 320;  // every frame is needed: a quarter of the pixels keeps this quick
    c.height = 240;
    metrics::ClipRunner full(c);
    full.add(std::make_unique<metrics::PerfectTracker>());
    full.add(std::make_unique<metrics::StaticPaste>());
    ASSERT_TRUE(full.run());
    const metrics::ClipMetrics& p = full.results()[0].metrics;
    const metrics::ClipMetrics& s = full.results()[1].metrics;
    std::printf(
        "%s perfect: occluder textured %.4f, returned %.3f / %.3f over %d frames; "
        "static: returned %.1f\n",
        sceneName(k), p.occluderTexturedMax, p.returnedMedianMean, p.returnedP90Mean,
        p.returnedFrames, s.returnedMedianMean);
    EXPECT_GT(p.returnedFrames, 20);
    EXPECT_LT(p.returnedMedianMean, 0.2);
    EXPECT_LT(p.returnedP90Mean, 0.6);
    EXPECT_GT(s.returnedMedianMean, 5.0);  // the metric sees a texture that did not follow
    if (k == SceneKind::Hand) {
      EXPECT_GT(p.occludedFrames, 15);
      EXPECT_LT(p.occluderTexturedMax, 0.005);
      EXPECT_GT(s.occluderTexturedMax, 0.3);  // a paste covers the hand
    }
  }
}
