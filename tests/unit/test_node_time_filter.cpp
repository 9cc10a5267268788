// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of NodeTimeFilter: eq. 4 on tracked nodes, global motion and node noise apart.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "tracking/motion_smoother.hpp"
#include "tracking/node_time_filter.hpp"

namespace retexture {
namespace {

// A 12 x 9 grid of key positions, ids 0..n-1.
struct Nodes {
  std::vector<cv::Point2f> key;
  std::vector<int> ids;
};

Nodes grid() {
  Nodes n;
  for (int y = 0; y < 9; ++y)
    for (int x = 0; x < 12; ++x) {
      n.key.emplace_back(100.f + 20.f * x, 80.f + 20.f * y);
      n.ids.push_back(static_cast<int>(n.ids.size()));
    }
  return n;
}

// A hand-held shake: a homography that jumps from frame to frame.
cv::Matx33d shake(int t) {
  const double s[3] = {-9.0, 7.0, -4.0};
  return cv::Matx33d(1.0 + 0.002 * t, 0.01 * t, s[t], -0.008 * t, 1.0, 0.6 * s[t], 1e-5 * t,
                     -2e-5 * t, 1.0);
}

std::vector<cv::Point2f> moved(const Nodes& n, const cv::Matx33d& h) {
  std::vector<cv::Point2f> p;
  for (const cv::Point2f& k : n.key) p.push_back(MotionSmoother::apply(h, k));
  return p;
}

NodeFrame frameOf(const Nodes& n, const std::vector<cv::Point2f>& p) {
  NodeFrame f;
  f.positions = &p, f.ids = &n.ids;
  f.hasGlobal = NodeTimeFilter::fitGlobal(n.key, p, f.global);
  return f;
}

double meanDistance(const std::vector<cv::Point2f>& a, const std::vector<cv::Point2f>& b) {
  double s = 0.0;
  for (size_t i = 0; i < a.size(); ++i) s += cv::norm(a[i] - b[i]);
  return s / static_cast<double>(a.size());
}

TEST(NodeTimeFilter, FollowsAShakeThatThePlainFilterSmooths) {
  const Nodes n = grid();
  const std::vector<cv::Point2f> a = moved(n, shake(0)), c = moved(n, shake(1)),
                                 b = moved(n, shake(2));
  const NodeFrame fa = frameOf(n, a), fc = frameOf(n, c), fb = frameOf(n, b);
  ASSERT_TRUE(fa.hasGlobal && fc.hasGlobal && fb.hasGlobal);
  NodeTimeFilter filter;
  std::vector<cv::Point2f> out;
  // No node noise: with w = 0 the strongest node weight leaves every node where it is.
  filter.smooth(&fa, fc, &fb, n.key, 0.0, 1.0, out);
  EXPECT_LT(meanDistance(out, c), 1e-3);
  // Without global models it is the plain filter, which moves the nodes off the shake.
  NodeFrame plainA = fa, plainC = fc, plainB = fb;
  plainA.hasGlobal = plainC.hasGlobal = plainB.hasGlobal = false;
  filter.smooth(&plainA, plainC, &plainB, n.key, 0.5, 1.0, out);
  EXPECT_GT(meanDistance(out, c), 2.0);
}

TEST(NodeTimeFilter, HalvesNodeNoiseWithTheBinomialWeight) {
  const Nodes n = grid();
  const std::vector<cv::Point2f> a = moved(n, shake(0)), truth = moved(n, shake(1)),
                                 b = moved(n, shake(2));
  std::vector<cv::Point2f> c = truth;
  cv::RNG rng(7);
  for (cv::Point2f& p : c) p += cv::Point2f(rng.gaussian(0.5), rng.gaussian(0.5));
  const NodeFrame fa = frameOf(n, a), fc = frameOf(n, c), fb = frameOf(n, b);
  NodeTimeFilter filter;
  std::vector<cv::Point2f> out;
  // nodeW = 0.5: r += 0.25 (0 - 2 r + 0) = r / 2 about the fitted model.
  filter.smooth(&fa, fc, &fb, n.key, 0.0, 0.5, out);
  const double before = meanDistance(c, truth), after = meanDistance(out, truth);
  EXPECT_GT(after, 0.4 * before);
  EXPECT_LT(after, 0.6 * before);
  // nodeW = 0 and w = 0 change nothing.
  filter.smooth(&fa, fc, &fb, n.key, 0.0, 0.0, out);
  EXPECT_LT(meanDistance(out, c), 1e-4);
}

TEST(NodeTimeFilter, FindsNeighboursByIdentityAndSkipsMissingOnes) {
  const Nodes n = grid();
  const std::vector<cv::Point2f> a = moved(n, shake(0)), b = moved(n, shake(2));
  std::vector<cv::Point2f> c = moved(n, shake(1));
  c[5] += cv::Point2f(2.f, 0.f);  // one noisy node
  // The previous frame lists its nodes in reverse order and lacks node 5.
  Nodes reversed;
  std::vector<cv::Point2f> ra;
  for (size_t i = n.ids.size(); i-- > 0;) {
    if (n.ids[i] == 5) continue;
    reversed.key.push_back(n.key[i]);
    reversed.ids.push_back(n.ids[i]);
    ra.push_back(a[i]);
  }
  NodeFrame fa;
  fa.positions = &ra, fa.ids = &reversed.ids;
  fa.hasGlobal = NodeTimeFilter::fitGlobal(reversed.key, ra, fa.global);
  const NodeFrame fc = frameOf(n, c), fb = frameOf(n, b);
  NodeTimeFilter filter;
  std::vector<cv::Point2f> out;
  filter.smooth(&fa, fc, &fb, n.key, 0.0, 0.5, out);
  // Node 5: its previous position counts as its own, so its residual r takes
  // r += 0.25 (r - 2 r + 0): three quarters stay.
  const cv::Point2f truth5 = MotionSmoother::apply(shake(1), n.key[5]);
  EXPECT_NEAR(cv::norm(out[5] - truth5), 1.5, 0.1);
  // Every other node is matched by id and stays on the shake.
  for (size_t i = 0; i < out.size(); ++i) {
    if (i == 5) continue;
    EXPECT_LT(cv::norm(out[i] - MotionSmoother::apply(shake(1), n.key[i])), 0.1) << i;
  }
}

TEST(NodeTimeFilter, RefusesAModelFromTooFewNodes) {
  const std::vector<cv::Point2f> k = {{0, 0}, {10, 0}, {0, 10}, {10, 10}};
  cv::Matx33d h;
  EXPECT_FALSE(NodeTimeFilter::fitGlobal(k, k, h));
}

}  // namespace
}  // namespace retexture
