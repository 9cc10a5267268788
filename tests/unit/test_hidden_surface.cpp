// SPDX-License-Identifier: GPL-3.0-or-later
// Hidden, not deleted: surface behind an occluder keeps its mesh and comes back with its texture.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "coordinate_texture.hpp"
#include "mesh/mesh.hpp"
#include "moving_square.hpp"
#include "retexture/engine.hpp"
#include "visibility/triangle_visibility.hpp"

namespace retexture {
namespace {

constexpr int kWidth = 480, kHeight = 360;
const cv::Rect kSheet(110, 70, 260, 220);
constexpr int kBarWidth = 70;
constexpr int kSpeed = 8;                            // px per frame the bar moves
constexpr int kIn = 26, kHold = 30, kOut = 26;       // frames: entering, still, leaving
constexpr int kFrames = 3 + kIn + kHold + kOut + 6;  // a few still frames at either end
constexpr int kMargin = 4;                           // px from an outline the checks skip
constexpr int kDeepest = -kBarWidth + kSpeed * kIn + kBarWidth;  // the bar's right edge, deepest

// The sheet slides right 1 px per frame: the hidden nodes must be carried along.
cv::Rect sheetAt(int t) {
  return kSheet + cv::Point(t, 0);
}

// The bar's left edge at frame t: off the frame, then in over the sheet, still, and back out.
int barLeft(int t) {
  const int u = t - 3;
  const int steps = u < 0              ? 0
                    : u <= kIn         ? u
                    : u <= kIn + kHold ? kIn
                                       : std::max(0, 2 * kIn + kHold - u);
  return -kBarWidth + kSpeed * steps;
}

cv::Mat3b noise(cv::Size size, uint64_t seed, cv::Scalar base, double amplitude) {
  return paintPattern(finePattern(size, seed), base, amplitude);
}

class HiddenSurfaceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "retexture_hidden_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_";
    writeCoordinateTexture(dir_ + "tex.png");
    background_ = noise({kWidth, kHeight}, 21, cv::Scalar(175, 150, 40), 22.0);
    sheet_ = noise(kSheet.size(), 22, cv::Scalar(50, 110, 155), 20.0);
    bar_ = noise({kBarWidth, kHeight}, 23, cv::Scalar(110, 180, 90), 18.0);
    cv::Mat1b mask(kHeight, kWidth, uchar(0));
    mask(kSheet).setTo(255);
    cv::imwrite(dir_ + "mask.png", mask);
    config_.texturePath = dir_ + "tex.png";
    config_.regionSource = RegionSource::Mask;
    config_.regionMaskPath = dir_ + "mask.png";
    config_.shadingWeight = 1.0;
    config_.textureWrap = TextureWrap::Repeat;
    config_.textureScale = 1.0;
    config_.textureOffsetX = 10.0;  // u, v stay inside one texture period over the sheet
    config_.textureOffsetY = 10.0;
  }

  cv::Mat3b frame(int t) const {
    cv::Mat3b f = background_.clone();
    sheet_.copyTo(f(sheetAt(t)));
    const cv::Rect bar =
        cv::Rect(barLeft(t), 0, kBarWidth, kHeight) & cv::Rect(0, 0, kWidth, kHeight);
    if (!bar.empty()) bar_(bar - cv::Point(barLeft(t), 0)).copyTo(f(bar));
    return f;
  }

  std::string dir_;
  cv::Mat3b background_, sheet_, bar_;
  EngineConfig config_;
};

TEST(TriangleVisibility, HidesBelowAndShowsAboveItsThresholds) {
  const std::vector<cv::Point2f> p = {{0, 0}, {20, 0}, {0, 20}};
  const std::vector<cv::Vec3i> tris = {{0, 1, 2}};  // counter-clockwise with y down
  ASSERT_GT(Mesh::signedArea(p, tris[0]), 0.0);
  const std::vector<double> key = {Mesh::signedArea(p, tris[0])};
  cv::Mat1b region(30, 30, uchar(0));
  TriangleVisibility v;
  v.reset(tris);
  // Half covered: fresh triangles are judged at the middle of the two thresholds.
  region.colRange(0, 7).setTo(255);
  const double f = TriangleVisibility::coverage(region, {0, 0}, p[0], p[1], p[2]);
  EXPECT_GT(f, 0.5);
  EXPECT_LT(f, 0.65);
  v.update(region, {0, 0}, p, tris, key);
  EXPECT_FALSE(v.hidden(0));
  region.setTo(0);
  region.colRange(0, 3).setTo(255);  // below hideBelow
  v.update(region, {0, 0}, p, tris, key);
  EXPECT_TRUE(v.hidden(0));
  EXPECT_TRUE(v.drawn().empty());
  region.colRange(0, 7).setTo(255);  // above the middle but below showAbove: stays hidden
  v.update(region, {0, 0}, p, tris, key);
  EXPECT_TRUE(v.hidden(0));
  region.setTo(255);
  v.update(region, {0, 0}, p, tris, key);
  EXPECT_FALSE(v.hidden(0));
  // Folded (or edge-on): hidden whatever the cut says.
  const std::vector<cv::Point2f> folded = {{0, 0}, {20, 0}, {10, 0.5f}};
  v.update(region, {0, 0}, folded, tris, key);
  EXPECT_TRUE(v.hidden(0));
}

TEST_F(HiddenSurfaceTest, HiddenNodesKeepTheirCoordinatesThroughAThirtyFrameOcclusion) {
  Engine e(config_);
  ASSERT_TRUE(e.valid()) << e.error().message();
  cv::Mat3b key, last;
  int maxHidden = 0, removed = 0, minNodes = 1 << 30, maxNodes = 0;
  int occluderPixels = 0, occluderTextured = 0;
  for (int t = 0; t < kFrames; ++t) {
    cv::Mat3b f = frame(t);
    FrameView v = bgrView(f);
    const FrameStats s = e.process(v);
    ASSERT_EQ(s.state, EngineState::Tracking) << "frame " << t << ": " << s.message;
    if (t == 0) key = f.clone();
    last = f;
    maxHidden = std::max(maxHidden, s.hiddenNodes);
    removed += s.nodesRemoved;
    minNodes = std::min(minNodes, s.nodes);
    maxNodes = std::max(maxNodes, s.nodes);
    // The bar's pixels over the sheet, away from its edges, are never textured.
    const cv::Rect bar(barLeft(t) + kMargin, kSheet.y + kMargin, kBarWidth - 2 * kMargin,
                       kSheet.height - 2 * kMargin);
    const cv::Rect over = bar & cv::Rect(sheetAt(t).x, 0, kSheet.width, kHeight);
    for (int y = over.y; y < over.br().y; ++y)
      for (int x = over.x; x < over.br().x; ++x) {
        ++occluderPixels;
        occluderTextured += fullyTextured(f(y, x));
      }
  }
  EXPECT_GT(maxHidden, 10);  // the bar hid a good part of the mesh
  EXPECT_EQ(removed, 0);     // and none of it was deleted
  EXPECT_EQ(minNodes, maxNodes);
  ASSERT_GT(occluderPixels, 1000);
  EXPECT_LT(double(occluderTextured) / occluderPixels, 0.01);
  // After the bar left, the surface it covered shows the key frame's coordinates again.
  std::vector<double> err;
  int wanted = 0;
  for (int y = kSheet.y + kMargin; y < kSheet.br().y - kMargin; ++y)
    for (int x = kSheet.x + kMargin; x < kDeepest - kMargin; ++x) {
      ++wanted;
      const cv::Vec3b now = last(y, x + kFrames - 1), then = key(y, x);
      if (!fullyTextured(now) || !fullyTextured(then)) continue;
      const int du = wrapped(now[0] - then[0]);
      const int dv = wrapped(now[1] - then[1]);
      err.push_back(std::hypot(du, dv));
    }
  ASSERT_GT(wanted, 1000);
  EXPECT_GT(double(err.size()) / wanted, 0.97) << "the returned surface is textured";
  std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
  EXPECT_LE(err[err.size() / 2], 1.5) << "median coordinate error, texture px";
  std::printf(
      "hidden nodes max %d, occluder textured %.2f%%, returned textured %.1f%%, median "
      "coordinate error %.2f px\n",
      maxHidden, 100.0 * occluderTextured / occluderPixels, 100.0 * err.size() / wanted,
      err[err.size() / 2]);
}

}  // namespace
}  // namespace retexture
