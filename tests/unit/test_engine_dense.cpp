// SPDX-License-Identifier: GPL-3.0-or-later
// Engine with tracker=dense: a moving square keeps its texture, and comes back with it after loss.
#include <gtest/gtest.h>

#include "moving_square.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "retexture/engine.hpp"

namespace retexture {
namespace {

class DenseEngineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "retexture_dense_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_";
    // A checker, so that a texture put back at another place on the square would show.
    cv::Mat3b tex(64, 64);
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x)
        tex(y, x) = ((x / 8 + y / 8) % 2) ? cv::Vec3b(40, 200, 90) : cv::Vec3b(200, 40, 160);
    cv::imwrite(dir_ + "tex.png", tex);
    makeSquareScene(background_, square_);
    cv::Mat1b mask(240, 320, uchar(0));
    mask(cv::Rect(cv::Point(60, 70), square_.size())).setTo(255);
    cv::imwrite(dir_ + "mask.png", mask);
    config_.texturePath = dir_ + "tex.png";
    config_.regionSource = RegionSource::Mask;
    config_.regionMaskPath = dir_ + "mask.png";
    config_.shadingWeight = 1.0;
    config_.textureWrap = TextureWrap::Repeat;
    config_.tracker = TrackerKind::Dense;
  }

  cv::Mat3b frameWithSquareAt(cv::Point at) const {
    cv::Mat3b f = background_.clone();
    const cv::Rect r = cv::Rect(at, square_.size()) & cv::Rect(0, 0, 320, 240);
    if (!r.empty()) square_(cv::Rect(r.tl() - at, r.size())).copyTo(f(r));
    return f;
  }

  static FrameView view(cv::Mat3b& bgr) { return bgrView(bgr); }

  // The retextured square's inside, in the square's own coordinates.
  static cv::Mat3b insideOf(const cv::Mat3b& out, cv::Point at) {
    return out(cv::Rect(at + cv::Point(8, 8), cv::Size(64, 64))).clone();
  }

  std::string dir_;
  cv::Mat3b background_, square_;
  EngineConfig config_;
};

TEST_F(DenseEngineTest, TextureFollowsAFastSquare) {
  Engine e(config_);
  ASSERT_TRUE(e.valid()) << e.error().message();
  cv::Mat3b key;
  for (int i = 0; i < 30; ++i) {
    // 6 px per frame, turning back halfway: fast for LK windows, easy for the coarse search.
    const int x = i < 15 ? 60 + 6 * i : 60 + 6 * (30 - i);
    const cv::Point at(x, 70 + (i % 5));
    cv::Mat3b f = frameWithSquareAt(at);
    FrameView v = view(f);
    const FrameStats s = e.process(v);
    ASSERT_EQ(s.state, EngineState::Tracking) << "frame " << i << ": " << s.message;
    if (i == 0) key = insideOf(f, at);
    const double diff = cv::norm(insideOf(f, at), key, cv::NORM_L1) / (64.0 * 64 * 3);
    EXPECT_LT(diff, 12.0) << "frame " << i;  // the checker stays where it was on the square
  }
}

TEST_F(DenseEngineTest, ComesBackWithTheKeyFramesTexture) {
  config_.reacquireInterval = 3;
  Engine e(config_);
  ASSERT_TRUE(e.valid()) << e.error().message();
  bool lost = false, reacquired = false, rekeyed = false;
  cv::Mat3b key, back;
  for (int i = 0; i < 50; ++i) {
    // 0-14: slides out to the right; 15-29: gone; 30-49: back, still, at another place.
    const cv::Point at = i < 15   ? cv::Point(60 + 18 * i, 70)
                         : i < 30 ? cv::Point(400, 70)
                                  : cv::Point(150, 120);
    cv::Mat3b f = frameWithSquareAt(at);
    FrameView v = view(f);
    const FrameStats s = e.process(v);
    if (i == 0) key = insideOf(f, at);
    lost = lost || s.state == EngineState::Lost;
    reacquired = reacquired || s.event == FrameEvent::Reacquired;
    rekeyed = rekeyed || s.event == FrameEvent::Rekeyed;
    if (i == 49) {
      EXPECT_EQ(s.state, EngineState::Tracking) << s.message;
      back = insideOf(f, at);
    }
  }
  EXPECT_TRUE(lost);
  EXPECT_TRUE(reacquired);
  EXPECT_FALSE(rekeyed);  // the key frame, and so the texture's place on the square, is kept
  const double diff = cv::norm(back, key, cv::NORM_L1) / (64.0 * 64 * 3);
  EXPECT_LT(diff, 12.0);
}

}  // namespace
}  // namespace retexture
