// SPDX-License-Identifier: GPL-3.0-or-later
// Tracking stage: LK on stored pyramids, the forward-backward flag, and eq. 13-14 repair.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "tracking/node_repair.hpp"
#include "tracking/node_tracker.hpp"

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
  const std::vector<std::vector<int>> rings = {{1, 2, 3, 4}, {0}, {0}, {0}, {0}};
  // Motions t1 = (1,1), t2 = (1,2), t3 = (0,4); weights 1/1, 1/2, 1/4.
  const double w = 1.0 + 0.5 + 0.25;
  const double tx = (1.0 * 1 + 1.0 * 0.5 + 0.0 * 0.25) / w;
  const double ty = (1.0 * 1 + 2.0 * 0.5 + 4.0 * 0.25) / w;
  cv::Point2f m;
  ASSERT_TRUE(NodeRepair::idwMotion(0, prev, cur, stable, rings[0], m));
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
  const std::vector<std::vector<int>> rings = {{}, {}, {}, {}, {}};
  EXPECT_EQ(NodeRepair::repair(prev, cur, stable, rings), 1);
  EXPECT_NEAR(cur[4].x, 7.0, 1e-3);
  EXPECT_NEAR(cur[4].y, 4.0, 1e-3);
}

}  // namespace
}  // namespace retexture
