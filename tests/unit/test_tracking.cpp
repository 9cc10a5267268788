// SPDX-License-Identifier: GPL-3.0-or-later
// Tracking stage: LK on stored pyramids, the forward-backward flag, and eq. 13-14 repair.
#include <gtest/gtest.h>

#include "grid_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "mesh/mesh.hpp"

#include "tracking/band_pass.hpp"
#include "tracking/key_anchor.hpp"
#include "tracking/mesh_stabilizer.hpp"
#include "tracking/motion_smoother.hpp"
#include "tracking/node_repair.hpp"
#include "tracking/node_tracker.hpp"
#include "tracking/outline_snap.hpp"
#include "tracking/patch_sampler.hpp"
#include "tracking/unstable_detector.hpp"

namespace retexture {
namespace {

cv::Mat1b texturedImage(cv::Size size, int seed) {
  cv::RNG rng(seed);
  cv::Mat1b img(size);
  rng.fill(img, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(img, img, cv::Size(0, 0), 2.0);
  return img;
}

cv::Mat1b shifted(const cv::Mat1b& img, cv::Point2f d) {
  cv::Mat1b out;
  const cv::Matx23d m(1, 0, d.x, 0, 1, d.y);
  cv::warpAffine(img, out, m, img.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

TEST(NodeTracker, RecoversSubpixelTranslation) {
  const cv::Mat1b a = texturedImage({320, 240}, 1);
  const cv::Point2f d(3.4f, -2.3f);
  NodeTracker tracker({21, 3, 1.0});
  tracker.pushFrame(a);
  tracker.pushFrame(shifted(a, d));
  std::vector<cv::Point2f> pts;
  for (int y = 60; y <= 180; y += 30)
    for (int x = 60; x <= 260; x += 40) pts.emplace_back(x, y);
  TrackResult r;
  tracker.track(pts, r);
  EXPECT_EQ(r.goodCount, static_cast<int>(pts.size()));
  for (size_t i = 0; i < pts.size(); ++i) {
    EXPECT_NEAR(r.positions[i].x, pts[i].x + d.x, 0.05);
    EXPECT_NEAR(r.positions[i].y, pts[i].y + d.y, 0.05);
    EXPECT_LT(r.fbError[i], 0.1f);
  }
}

// A tracker that starts one level down (processing resolution) reports full-resolution px: the
// same translation at twice the size, within twice the full-resolution tolerance.
TEST(NodeTracker, BaseLevelTracksInFullResolutionPixels) {
  cv::Mat1b a = texturedImage({640, 480}, 3);
  cv::GaussianBlur(a, a, cv::Size(0, 0), 2.0);  // detail that survives one pyrDown
  const cv::Point2f d(6.8f, -4.6f);
  for (const double highPass : {0.0, 4.0}) {
    TrackerOptions options{21, 3, 1.0, highPass, 1};
    NodeTracker tracker(options);
    tracker.pushFrame(a);
    tracker.pushFrame(shifted(a, d));
    std::vector<cv::Point2f> pts;
    for (int y = 120; y <= 360; y += 60)
      for (int x = 120; x <= 520; x += 80) pts.emplace_back(x + 0.5f, y + 0.25f);
    TrackResult r;
    tracker.track(pts, r);
    EXPECT_EQ(r.goodCount, static_cast<int>(pts.size())) << "high pass " << highPass;
    for (size_t i = 0; i < pts.size(); ++i) {
      EXPECT_NEAR(r.positions[i].x, pts[i].x + d.x, 0.1) << "high pass " << highPass;
      EXPECT_NEAR(r.positions[i].y, pts[i].y + d.y, 0.1) << "high pass " << highPass;
    }
    EXPECT_EQ(tracker.currentPyramid()[0].cols, 320) << "LK's first level is half size";
  }
}

TEST(NodeTracker, FlagsPointsWhoseContentVanished) {
  cv::Mat1b a = texturedImage({320, 240}, 2);
  cv::Mat1b b = shifted(a, {2.f, 1.f});
  // The right half of the next frame is replaced by unrelated content.
  texturedImage({160, 240}, 99).copyTo(b(cv::Rect(160, 0, 160, 240)));
  NodeTracker tracker({15, 2, 0.5});
  tracker.pushFrame(a);
  tracker.pushFrame(b);
  const std::vector<cv::Point2f> pts = {{60, 120}, {80, 60}, {250, 120}, {270, 180}};
  TrackResult r;
  tracker.track(pts, r);
  EXPECT_TRUE(r.good[0]);
  EXPECT_TRUE(r.good[1]);
  EXPECT_FALSE(r.good[2]);
  EXPECT_FALSE(r.good[3]);
}

// A low-contrast texture slides under fixed, strong shading (a spot light on a turning surface):
// LK on raw luma is dragged by the shading, LK on the high-passed luma follows the texture.
cv::Mat1b shadedFrame(const cv::Mat1f& albedo, cv::Point2f d) {
  cv::Mat1f moved;
  const cv::Matx23d m(1, 0, d.x, 0, 1, d.y);
  cv::warpAffine(albedo, moved, m, albedo.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  cv::Mat1b out(albedo.size());
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) {
      const double r2 = ((x - 150.0) * (x - 150.0) + (y - 110.0) * (y - 110.0)) / (70.0 * 70.0);
      out(y, x) = cv::saturate_cast<uint8_t>(moved(y, x) * (0.25 + 0.9 * std::exp(-r2)));
    }
  return out;
}

TEST(NodeTracker, HighPassFollowsTextureUnderStaticShading) {
  cv::Mat1f albedo;
  texturedImage({320, 240}, 21).convertTo(albedo, CV_32F, 0.15, 180.0 - 0.15 * 128.0);
  const cv::Point2f d(1.6f, -0.9f);
  std::vector<cv::Point2f> pts;
  for (int y = 50; y <= 170; y += 30)
    for (int x = 70; x <= 250; x += 30) pts.emplace_back(x, y);
  auto meanError = [&](double sigma) {
    NodeTracker tracker({21, 3, 1.0, sigma});
    tracker.pushFrame(shadedFrame(albedo, {0.f, 0.f}));
    tracker.pushFrame(shadedFrame(albedo, d));
    TrackResult r;
    tracker.track(pts, r);
    double sum = 0.0;
    for (size_t i = 0; i < pts.size(); ++i) {
      const cv::Point2f e = r.positions[i] - (pts[i] + d);
      sum += std::sqrt(static_cast<double>(e.dot(e)));
    }
    return sum / static_cast<double>(pts.size());
  };
  const double raw = meanError(0.0), highPassed = meanError(4.0);
  std::printf("static shading: mean error raw %.3f px, high-passed %.3f px\n", raw, highPassed);
  EXPECT_LT(highPassed, 0.3);
  EXPECT_LT(highPassed, 0.5 * raw);
}

TEST(NodeTracker, BandPassPyramidTracksAcrossFramesInItsBox) {
  // From the second track() on, only the box around the nodes is band-passed; points keep
  // tracking a steady translation there, and whatever moves far outside it is not followed.
  const cv::Mat1b a = texturedImage({400, 300}, 4);
  NodeTracker tracker({21, 3, 1.0, 4.0});
  std::vector<cv::Point2f> pts;
  for (int y = 120; y <= 180; y += 30)
    for (int x = 150; x <= 250; x += 50) pts.emplace_back(x, y);
  const cv::Point2f step(1.3f, -0.7f);
  tracker.pushFrame(a);
  std::vector<cv::Point2f> cur = pts;
  for (int f = 1; f <= 4; ++f) {
    tracker.pushFrame(shifted(a, step * static_cast<float>(f)));
    TrackResult r;
    tracker.track(cur, r);
    EXPECT_EQ(r.goodCount, static_cast<int>(pts.size())) << "frame " << f;
    cur = r.positions;
  }
  for (size_t i = 0; i < pts.size(); ++i) {
    EXPECT_NEAR(cur[i].x, pts[i].x + 4 * step.x, 0.1);
    EXPECT_NEAR(cur[i].y, pts[i].y + 4 * step.y, 0.1);
  }
  // A point far from the box sees a flat band image: LK cannot track it.
  TrackResult far;
  tracker.pushFrame(shifted(a, step * 5.f));
  tracker.track({{15.f, 15.f}, cur[0]}, far);
  EXPECT_FALSE(far.good[0]);
  EXPECT_TRUE(far.good[1]);
}

TEST(NodeTracker, ReusesItsPyramidBuffersAndClearsWhatTheyHeld) {
  // The pyramids live in two sets of buffers that alternate. The key frame and the first frame
  // after it are band-passed whole (no nodes tracked yet); when their sets are reused, nothing of
  // them may remain outside the box.
  const cv::Mat1b a = texturedImage({400, 300}, 7);
  NodeTracker tracker({21, 3, 1.0, 4.0});
  const std::vector<cv::Point2f> corners = {{150, 120}, {250, 120}, {250, 180}, {150, 180}};
  const std::vector<cv::Vec3i> triangles = {{0, 1, 2}, {0, 2, 3}};
  tracker.pushFrame(a);
  tracker.restrictTo(corners, triangles);
  tracker.reserve();
  auto flat = [](const cv::Mat& patch) {
    double low, high;
    cv::minMaxLoc(patch, &low, &high);
    return low == 128 && high == 128;
  };
  std::vector<const uchar*> level0;
  std::vector<cv::Point2f> cur = corners;
  for (int f = 0; f <= 3; ++f) {
    if (f > 0) tracker.pushFrame(shifted(a, cv::Point2f(1.f, 0.5f) * static_cast<float>(f)));
    const cv::Mat& image = tracker.currentPyramid()[0];
    level0.push_back(image.datastart);
    // Frames 0 and 1 are whole; from frame 2 on only the box around the tracked nodes is.
    EXPECT_EQ(flat(image(cv::Rect(5, 5, 20, 20))), f >= 2) << "frame " << f;
    EXPECT_EQ(flat(image(cv::Rect(370, 270, 20, 20))), f >= 2) << "frame " << f;
    if (f == 0) continue;
    TrackResult r;
    tracker.track(cur, r, &triangles);
    EXPECT_EQ(r.goodCount, 4) << "frame " << f;
    cur = r.positions;
  }
  EXPECT_NE(level0[1], level0[0]);
  EXPECT_EQ(level0[2], level0[0]) << "the key frame's buffers hold frame 2";
  EXPECT_EQ(level0[3], level0[1]);
  EXPECT_NEAR(cur[0].x, 153.f, 0.1);
  EXPECT_NEAR(cur[0].y, 121.5f, 0.1);
}

// Frame f of a faint textured square sliding by f * step over a static, strongly textured
// background; the square's texture moves with it.
cv::Mat1b slidingSquare(const cv::Rect& square, cv::Point step, int f) {
  cv::Mat1b frame = texturedImage({320, 240}, 5);
  cv::Mat1b surface = texturedImage({320, 240}, 6);
  surface = surface * 0.5 + 64;
  const cv::Rect at = square + step * f;
  shifted(surface, cv::Point2f(step * f))(at).copyTo(frame(at));
  return frame;
}

TEST(NodeTracker, RestrictedTemplatesFollowTheRegionNotTheBackground) {
  // The square's corners: three quarters of each window is background that does not move.
  const cv::Rect square(100, 70, 120, 100);
  const cv::Point step(2, 1);
  const std::vector<cv::Point2f> corners = {{100, 70}, {219, 70}, {219, 169}, {100, 169}};
  const std::vector<cv::Vec3i> triangles = {{0, 1, 2}, {0, 2, 3}};
  auto run = [&](bool restrict) {
    NodeTracker tracker({21, 3, 1.0, 4.0});
    tracker.pushFrame(slidingSquare(square, step, 0));
    if (restrict) tracker.restrictTo(corners, triangles);
    std::vector<cv::Point2f> cur = corners;
    for (int f = 1; f <= 3; ++f) {
      tracker.pushFrame(slidingSquare(square, step, f));
      TrackResult r;
      tracker.track(cur, r, restrict ? &triangles : nullptr);
      cur = r.positions;
      if (restrict) tracker.restrictTo(cur, triangles);
    }
    double worst = 0.0;
    for (size_t i = 0; i < corners.size(); ++i)
      worst = std::max(worst, cv::norm(cur[i] - corners[i] - cv::Point2f(step * 3)));
    return worst;
  };
  EXPECT_GT(run(false), 3.0);  // held back by the background (the truth moved 6.7 px)
  EXPECT_LT(run(true), 1.0);
}

TEST(NodeTracker, NothingToTrackBeforeTwoFrames) {
  NodeTracker tracker({21, 3, 1.0});
  tracker.pushFrame(texturedImage({64, 64}, 3));
  TrackResult r;
  tracker.track({{32, 32}}, r);
  EXPECT_EQ(r.goodCount, 0);
  EXPECT_FALSE(tracker.canTrack());
}

TEST(NodeRepair, IdwMatchesEquations13And14) {
  // p0 at the origin, neighbours at distances 1, 2 and 4 with motions; neighbour 3 is unstable.
  const std::vector<cv::Point2f> prev = {{0, 0}, {1, 0}, {0, 2}, {-4, 0}, {0, -3}};
  std::vector<cv::Point2f> cur = {{50, 50}, {2, 1}, {1, 4}, {-4, 4}, {9, 9}};
  std::vector<uint8_t> stable = {0, 1, 1, 1, 0};
  const NodeRings rings(std::vector<std::vector<int>>{{1, 2, 3, 4}, {0}, {0}, {0}, {0}});
  // Motions t1 = (1,1), t2 = (1,2), t3 = (0,4); weights 1/1, 1/2, 1/4.
  const double w = 1.0 + 0.5 + 0.25;
  const double tx = (1.0 * 1 + 1.0 * 0.5 + 0.0 * 0.25) / w;
  const double ty = (1.0 * 1 + 2.0 * 0.5 + 4.0 * 0.25) / w;
  cv::Point2f m;
  ASSERT_TRUE(NodeRepair::idwMotion(0, prev, cur, stable, rings.ring(0), m));
  EXPECT_NEAR(m.x, tx, 1e-6);
  EXPECT_NEAR(m.y, ty, 1e-6);
  const int repaired = NodeRepair::repair(prev, cur, stable, rings);
  EXPECT_EQ(repaired, 2);
  EXPECT_NEAR(cur[0].x, prev[0].x + tx, 1e-5);
  EXPECT_NEAR(cur[0].y, prev[0].y + ty, 1e-5);
  // Node 4's only neighbour is node 0, repaired in the first round: the repair propagates.
  EXPECT_NEAR(cur[4].x, prev[4].x + tx, 1e-5);
  EXPECT_NEAR(cur[4].y, prev[4].y + ty, 1e-5);
  EXPECT_TRUE(std::all_of(stable.begin(), stable.end(), [](uint8_t s) { return s == 1; }));
}

TEST(NodeRepair, IsolatedNodesFollowTheGlobalModel) {
  // Stable nodes translate by (2, -1); node 4 has no neighbours at all.
  const std::vector<cv::Point2f> prev = {{0, 0}, {10, 0}, {0, 10}, {10, 10}, {5, 5}};
  std::vector<cv::Point2f> cur = {{2, -1}, {12, -1}, {2, 9}, {12, 9}, {40, 40}};
  std::vector<uint8_t> stable = {1, 1, 1, 1, 0};
  const NodeRings rings(std::vector<std::vector<int>>(5));
  EXPECT_EQ(NodeRepair::repair(prev, cur, stable, rings), 1);
  EXPECT_NEAR(cur[4].x, 7.0, 1e-3);
  EXPECT_NEAR(cur[4].y, 4.0, 1e-3);
}

// A 3x3 grid of nodes 20 px apart, 8 triangles, counter-clockwise (y down).
struct GridMesh {
  std::vector<cv::Point2f> pos;
  std::vector<cv::Vec3i> tris;
  std::vector<std::vector<int>> rings;
  std::vector<double> areas;
  GridMesh() {
    for (int y = 0; y < 3; ++y)
      for (int x = 0; x < 3; ++x) pos.emplace_back(100 + 20 * x, 100 + 20 * y);
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x) {
        const int a = y * 3 + x, b = a + 1, c = a + 3, d = a + 4;
        tris.emplace_back(a, b, c);
        tris.emplace_back(b, d, c);
      }
    rings.resize(pos.size());
    for (const cv::Vec3i& t : tris)
      for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 3; ++j)
          if (j != k) rings[t[k]].push_back(t[j]);
    for (auto& r : rings) {
      std::sort(r.begin(), r.end());
      r.erase(std::unique(r.begin(), r.end()), r.end());
    }
    for (const cv::Vec3i& t : tris) areas.push_back(Mesh::signedArea(pos, t));
  }
};

TEST(UnstableDetector, GridIsCounterClockwise) {
  const GridMesh m;
  for (double a : m.areas) EXPECT_GT(a, 0.0);
}

TEST(UnstableDetector, FlippedTriangleFlagsItsNodes) {
  const GridMesh m;
  std::vector<cv::Point2f> cur = m.pos;
  cur[4] = {150, 150};  // the centre node jumps past the corner: its triangles fold
  UnstableDetector d({});
  std::vector<uint8_t> flags(cur.size(), kStable);
  EXPECT_GT(d.orientation(cur, m.tris, m.areas, flags), 0);
  EXPECT_TRUE(flags[4] & kFlipped);
  std::vector<uint8_t> none(cur.size(), kStable);
  EXPECT_EQ(d.orientation(m.pos, m.tris, m.areas, none), 0);
  EXPECT_TRUE(std::all_of(none.begin(), none.end(), [](uint8_t f) { return f == kStable; }));
}

TEST(UnstableDetector, OutlierMotionIsFlaggedOthersAreNot) {
  const GridMesh m;
  std::vector<cv::Point2f> cur = m.pos;
  for (auto& p : cur) p += cv::Point2f(3.f, 1.f);
  cur[4] += cv::Point2f(6.f, 0.f);  // 6 px off its neighbours' median motion
  UnstableDetector d({});
  std::vector<uint8_t> flags(cur.size(), kStable);
  d.relativeMotion(m.pos, cur, NodeRings(m.rings), flags);
  EXPECT_TRUE(flags[4] & kOddMotion);
  for (int i : {0, 2, 6, 8}) EXPECT_EQ(flags[i], kStable) << i;
  // The per-frame bound.
  DetectorOptions o;
  o.maxMotion = 2.0;
  std::vector<uint8_t> bounded(cur.size(), kStable);
  UnstableDetector(o).relativeMotion(m.pos, cur, NodeRings(m.rings), bounded);
  EXPECT_TRUE(
      std::all_of(bounded.begin(), bounded.end(), [](uint8_t f) { return f & kOddMotion; }));
}

TEST(UnstableDetector, RelativeMotionUsesTheRingsUpperMedian) {
  // Random rings of 2..24 nodes (inline and spilled), motions on a 0.25 px grid so that ties occur,
  // against the definition: flagged iff the motion is more than motion-threshold px, or over 1 px
  // and over relative-motion times the median's length, off the component-wise upper median.
  cv::RNG rng(21);
  const int n = 400;
  std::vector<cv::Point2f> previous(n), current(n);
  std::vector<std::vector<int>> rings(n);
  for (int i = 0; i < n; ++i) {
    previous[i] = cv::Point2f(rng.uniform(0.f, 600.f), rng.uniform(0.f, 400.f));
    cv::Point2f motion(3.f + 0.25f * rng.uniform(-4, 5), -1.f + 0.25f * rng.uniform(-4, 5));
    if (rng.uniform(0, 10) == 0) motion += cv::Point2f(rng.uniform(-12, 13), rng.uniform(-12, 13));
    current[i] = previous[i] + motion;
    const int size = rng.uniform(2, 25);
    for (int k = 0; k < size; ++k) rings[i].push_back(rng.uniform(0, n));
  }
  const DetectorOptions o;
  std::vector<uint8_t> flags(n, kStable);
  UnstableDetector(o).relativeMotion(previous, current, NodeRings(rings), flags);
  int flagged = 0;
  for (int i = 0; i < n; ++i) {
    std::vector<float> xs, ys;
    for (int j : rings[i]) {
      xs.push_back(current[j].x - previous[j].x);
      ys.push_back(current[j].y - previous[j].y);
    }
    const size_t k = xs.size() / 2;
    std::nth_element(xs.begin(), xs.begin() + k, xs.end());
    std::nth_element(ys.begin(), ys.begin() + k, ys.end());
    const cv::Point2f median(xs[k], ys[k]);
    const cv::Point2f d = current[i] - previous[i] - median;
    const double dev = std::hypot(d.x, d.y);
    const bool odd = dev > o.motionThreshold ||
                     (dev > 1.0 && dev > o.relativeMotion * std::hypot(median.x, median.y));
    EXPECT_EQ((flags[i] & kOddMotion) != 0, odd) << i;
    flagged += odd;
  }
  EXPECT_GT(flagged, 20);
  EXPECT_LT(flagged, n / 2);
}

TEST(UnstableDetector, MismatchedPatchIsFlagged) {
  cv::Mat3b img(200, 200);
  cv::randu(img, 0, 255);
  FrameView v;
  v.format = PixelFormat::BGR;
  v.width = 200;
  v.height = 200;
  v.data[0] = img.data;
  v.stride[0] = static_cast<int>(img.step[0]);
  const auto a = PatchSampler::sample(v, {50, 50});
  const auto same = PatchSampler::sample(v, {50.2f, 49.9f});
  const auto other = PatchSampler::sample(v, {120, 80});
  EXPECT_EQ(PatchSampler::difference(a, same), 0.f);
  EXPECT_GT(PatchSampler::difference(a, other), 30.f);
  EXPECT_FALSE(PatchSampler::sample(v, {1, 1}).valid);
  UnstableDetector d({});
  std::vector<uint8_t> flags(3, kStable);
  d.matching({PatchSampler::difference(a, same), PatchSampler::difference(a, other), 0.f},
             {1, 1, 0}, flags);
  EXPECT_EQ(flags[0], kStable);
  EXPECT_TRUE(flags[1] & kMismatch);
  EXPECT_TRUE(flags[2] & kMismatch);  // LK's own failure counts as a mismatch
}

TEST(MeshStabilizer, RepairsAFoldedNodeAndLeavesNoFlip) {
  const GridMesh m;
  cv::Mat3b img(300, 300, cv::Vec3b(90, 90, 90));
  FrameView v;
  v.format = PixelFormat::BGR;
  v.width = 300;
  v.height = 300;
  v.data[0] = img.data;
  v.stride[0] = static_cast<int>(img.step[0]);
  std::vector<PatchSampler::Patch> patches;
  PatchSampler::sampleAll(v, m.pos, patches);
  TrackResult r;
  r.positions = m.pos;
  for (auto& p : r.positions) p += cv::Point2f(2.f, -1.f);
  r.positions[4] = {150, 150};
  r.good.assign(m.pos.size(), 1);
  r.fbError.assign(m.pos.size(), 0.f);
  MeshStabilizer s({});
  s.setMesh(m.tris, m.rings, m.areas);
  std::vector<uint8_t> flags;
  const StabilizeReport rep = s.run(v, m.pos, patches, r, flags);
  EXPECT_GE(rep.unstable, 1);
  EXPECT_GE(rep.repaired, 1);
  EXPECT_NEAR(r.positions[4].x, 122.f, 1e-3);
  EXPECT_NEAR(r.positions[4].y, 119.f, 1e-3);
  for (size_t t = 0; t < m.tris.size(); ++t) EXPECT_GT(Mesh::signedArea(r.positions, m.tris[t]), 0);
}

TEST(BandPass, MaskedHighPassLeavesNoOutline) {
  // A dim, shaded region on a bright background: the plain high-pass rings along the outline,
  // the masked one keeps only the region's own detail (a small spot) and is flat outside.
  cv::Mat1b image(80, 80, uint8_t{200}), mask(80, 80, uint8_t{0});
  cv::rectangle(mask, cv::Rect(20, 20, 40, 40), cv::Scalar(255), cv::FILLED);
  for (int y = 20; y < 60; ++y)
    for (int x = 20; x < 60; ++x) image(y, x) = static_cast<uint8_t>(60 + x);
  image(40, 40) = 140;
  cv::Mat1b blur, plain, masked;
  cv::GaussianBlur(image, blur, cv::Size(0, 0), 4.0);
  subtractLowPass(image, blur, plain);
  maskedHighPass(image, mask, 4.0, masked);
  auto ring = [](const cv::Mat1b& m) {
    int worst = 0;
    for (int y = 16; y < 64; ++y)
      for (int x = 16; x < 64; ++x)
        if (std::abs(x - 40) + std::abs(y - 40) > 4)
          worst = std::max(worst, std::abs(m(y, x) - 128));
    return worst;
  };
  EXPECT_GT(ring(plain), 60);
  EXPECT_LT(ring(masked), 8);
  EXPECT_GT(masked(40, 40), 128 + 60);  // the spot survives
  EXPECT_EQ(masked(5, 5), 128);
}

TEST(BandPass, ReusedBuffersGiveWhatFreshOnesGive) {
  // Kept buffers are larger than the image and hold an earlier image's pixels around it; the
  // result must not see them.
  const cv::Mat1b big = texturedImage({200, 160}, 8), image = texturedImage({120, 90}, 9);
  cv::Mat1b bigMask(big.size(), uchar(255)), mask(image.size(), uchar(0));
  cv::ellipse(mask, {60, 45}, {50, 35}, 0, 0, 360, cv::Scalar(255), cv::FILLED);
  HighPassBuffers buffers;
  cv::Mat1b first, kept, fresh;
  maskedHighPass(big, bigMask, 4.0, first, buffers);
  maskedHighPass(image, mask, 4.0, kept, buffers);
  maskedHighPass(image, mask, 4.0, fresh);
  EXPECT_EQ(cv::norm(kept, fresh, cv::NORM_INF), 0.0);
}

TEST(KeyAnchor, RemovesAccumulatedDrift) {
  // The current frame is the key frame shifted by (3.3, 2.1); the tracked nodes drifted and sit
  // at the right place plus an error of up to a pixel. Anchoring must take the error out.
  const cv::Mat1b key = texturedImage({320, 240}, 5);
  cv::Mat1b region(key.size(), uchar(0));
  region(cv::Rect(60, 50, 201, 141)).setTo(255);
  std::vector<cv::Point2f> keyPos;
  std::vector<cv::Vec3i> tris;
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 6; ++x) keyPos.emplace_back(60 + 40 * x, 50 + 35 * y);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 5; ++x) {
      const int a = y * 6 + x;
      tris.emplace_back(a, a + 1, a + 6);
      tris.emplace_back(a + 1, a + 7, a + 6);
    }
  const cv::Point2f shift(3.3f, 2.1f);
  const cv::Mat1b cur = shifted(key, shift);
  cv::RNG rng(11);
  std::vector<cv::Point2f> pos = keyPos;
  for (cv::Point2f& p : pos)
    p += shift + cv::Point2f(rng.uniform(-0.6f, 0.6f), rng.uniform(-0.6f, 0.6f));
  for (int level : {0, 1}) {
    AnchorOptions o;
    o.level = level;
    KeyAnchor anchor(o);
    std::vector<uint8_t> boundary(keyPos.size(), 0);
    for (int y = 0; y < 5; ++y)
      for (int x = 0; x < 6; ++x) boundary[y * 6 + x] = x == 0 || y == 0 || x == 5 || y == 4;
    anchor.setKey(key, region, keyPos, boundary, tris);
    auto meanError = [&](const std::vector<cv::Point2f>& p) {
      double sum = 0.0;
      for (size_t i = 0; i < p.size(); ++i) {
        const cv::Point2f e = p[i] - (keyPos[i] + shift);
        sum += std::sqrt(static_cast<double>(e.dot(e)));
      }
      return sum / static_cast<double>(p.size());
    };
    std::vector<cv::Point2f> refined = pos;
    // One round per frame in the engine; each is referenced to the key frame, so they converge.
    // 40 probes: 12 interior nodes and the 28 triangles with an outline node; nearly all measure.
    for (int round = 0; round < 4; ++round) EXPECT_GE(anchor.refine(cur, refined), 36);
    EXPECT_LT(meanError(refined), 0.35 * meanError(pos)) << "level " << level;
  }
}

}  // namespace
}  // namespace retexture

namespace retexture {
namespace {

TEST(MotionSmoother, RemovesNoiseAboutAHomographyAndFillsUnreliableNodes) {
  // A 6x6 grid moved by a homography; measurements carry +-0.5 px noise, one node is garbage
  // and marked unreliable.
  std::vector<cv::Point2f> prev;
  std::vector<cv::Vec3i> tris;
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 6; ++x) prev.emplace_back(100 + 30 * x, 80 + 30 * y);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 5; ++x) {
      const int a = y * 6 + x;
      tris.emplace_back(a, a + 1, a + 6);
      tris.emplace_back(a + 1, a + 7, a + 6);
    }
  const cv::Matx33d h(1.02, 0.05, 3.0, -0.04, 0.99, -2.0, 1e-4, -5e-5, 1.0);
  std::vector<cv::Point2f> truth(prev.size()), measured(prev.size());
  cv::RNG rng(3);
  for (size_t i = 0; i < prev.size(); ++i) {
    const cv::Vec3d p = h * cv::Vec3d(prev[i].x, prev[i].y, 1.0);
    truth[i] = cv::Point2f(static_cast<float>(p[0] / p[2]), static_cast<float>(p[1] / p[2]));
    measured[i] = truth[i] + cv::Point2f(rng.uniform(-0.5f, 0.5f), rng.uniform(-0.5f, 0.5f));
  }
  std::vector<float> confidence(prev.size(), 1.f);
  measured[14] += cv::Point2f(9.f, -7.f);
  confidence[14] = 0.f;
  auto meanError = [&](const std::vector<cv::Point2f>& p) {
    double sum = 0.0;
    for (size_t i = 0; i < p.size(); ++i) sum += cv::norm(p[i] - truth[i]);
    return sum / static_cast<double>(p.size());
  };
  const double before = meanError(measured);
  MotionSmoother smoother;
  smoother.setMesh(tris, static_cast<int>(prev.size()));
  ASSERT_TRUE(smoother.smooth(prev, measured, confidence));
  EXPECT_LT(meanError(measured), 0.5 * before);
  EXPECT_LT(cv::norm(measured[14] - truth[14]), 0.5);
  // Too few reliable nodes: no model, positions untouched.
  std::vector<float> none(prev.size(), 0.f);
  std::vector<cv::Point2f> untouched = truth;
  EXPECT_FALSE(smoother.smooth(prev, untouched, none));
  EXPECT_EQ(untouched, truth);
}

// A bright square whose key mesh is a 10 px grid over it; the current frame shows the square
// 2.4 px further right and 1.6 px lower, the mesh where it was (a tracker that lost the outline).
// Over a few frames the left and right outline nodes move right by about 2.4 px, the top and
// bottom ones down by about 1.6, and no interior node moves.
TEST(OutlineSnap, OutlineNodesFollowTheEdgeAlongTheirNormal) {
  auto square = [](float dx, float dy, int contrast) {
    cv::Mat1f f(120, 120, 60.f);
    for (int y = 0; y < f.rows; ++y)
      for (int x = 0; x < f.cols; ++x) {
        // Anti-aliased: coverage of the pixel by [30, 90) shifted.
        auto span = [](float a, float b, int p) {
          return std::max(0.f, std::min(b, p + 0.5f) - std::max(a, p - 0.5f));
        };
        f(y, x) += contrast * span(30 + dx, 90 + dx, x) * span(30 + dy, 90 + dy, y);
      }
    cv::Mat1b out;
    f.convertTo(out, CV_8U);
    return out;
  };
  const Mesh mesh = gridMesh({30, 30, 60, 60}, 10);
  OutlineSnap snap;
  snap.setKey(square(0, 0, 120), mesh.positions, mesh.triangles);
  ASSERT_TRUE(snap.ready());
  std::vector<cv::Point2f> p = mesh.positions;
  // Half the shift per frame (a damped loop): a few frames on the same image converge.
  const cv::Mat1b moved = square(2.4f, 1.6f, 120);
  EXPECT_GT(snap.refine(moved, p), 16);
  for (int frame = 1; frame < 8; ++frame) snap.refine(moved, p);
  int checked = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const cv::Point2f k = mesh.positions[i], d = p[i] - k;
    const bool side = k.x == 30 || k.x == 90, topBottom = k.y == 30 || k.y == 90;
    if (side && topBottom) continue;  // corners: a diagonal normal
    // Next to a corner the normals tilt a little: 0.2 px along the outline is allowed.
    const cv::Point2f want(side ? 2.4f : 0.f, topBottom ? 1.6f : 0.f);
    const cv::Point2f tolerance(side        ? 0.35f
                                : topBottom ? 0.2f
                                            : 0.f,
                                topBottom ? 0.35f
                                : side    ? 0.2f
                                          : 0.f);
    EXPECT_LE(std::abs(d.x - want.x), tolerance.x) << k << " moved " << d;
    EXPECT_LE(std::abs(d.y - want.y), tolerance.y) << k << " moved " << d;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(p.size()) - 4);
  // Tracking can fold the outline's triangles: the interior column next to the right side
  // crosses it. The right side's normals stay outward, so its nodes still follow the edge.
  std::vector<cv::Point2f> folded = mesh.positions;
  for (cv::Point2f& q : folded)
    if (q.x == 80.f) q.x = 96.f;
  for (int frame = 0; frame < 8; ++frame) snap.refine(moved, folded);
  for (size_t i = 0; i < folded.size(); ++i) {
    const cv::Point2f k = mesh.positions[i];
    if (k.x != 90.f || k.y == 30.f || k.y == 90.f) continue;
    EXPECT_NEAR(folded[i].x - k.x, 2.4f, 0.35f) << k << " on the folded side";
  }
  // A weak edge is left to the tracker; so is a mesh that changed since the key frame.
  OutlineSnap weak;
  weak.setKey(square(0, 0, 8), mesh.positions, mesh.triangles);
  EXPECT_FALSE(weak.ready());
  std::vector<cv::Point2f> more = mesh.positions;
  more.emplace_back(1.f, 1.f);
  EXPECT_EQ(snap.refine(square(2.4f, 1.6f, 120), more), 0);
}

}  // namespace
}  // namespace retexture
