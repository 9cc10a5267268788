// SPDX-License-Identifier: GPL-3.0-or-later
// ClipRetexturer: a square moving across a generated clip, key frame in the middle, both
// directions, the render order, progress, cancellation and the errors a user can act on.
#include <gtest/gtest.h>

#include "moving_square.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/clip_retexturer_impl.hpp"
#include "retexture/clip_retexturer.hpp"

namespace retexture {
namespace {

constexpr int kFrames = 20;
constexpr int kKey = 10;

class MemoryFrames : public ClipFrames {
 public:
  explicit MemoryFrames(std::vector<cv::Mat3b> frames) : frames_(std::move(frames)) {}
  uint64_t count() const override { return frames_.size(); }
  Status frame(uint64_t index, FrameView& view) override {
    if (index >= frames_.size()) return Status::error("no such frame");
    view = bgrView(frames_[index]);
    return Status::success();
  }

 private:
  std::vector<cv::Mat3b> frames_;
};

class MemoryOutput : public ClipOutput {
 public:
  Status write(uint64_t index, const FrameView& f, const FrameView* overlay) override {
    order.push_back(index);
    cv::Mat3b m(f.height, f.width, reinterpret_cast<cv::Vec3b*>(f.data[0]), f.stride[0]);
    frames.push_back(m.clone());
    overlays += overlay != nullptr;
    return Status::success();
  }
  std::vector<uint64_t> order;
  std::vector<cv::Mat3b> frames;
  int overlays = 0;
};

class ClipRetexturerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "retexture_clip_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_";
    cv::Mat3b tex(64, 64, cv::Vec3b(40, 200, 90));
    cv::imwrite(dir_ + "tex.png", tex);
    makeSquareScene(background_, square_);
    cv::Mat1b mask(240, 320, uchar(0));
    mask(cv::Rect(squareAt(kKey), square_.size())).setTo(255);
    cv::imwrite(dir_ + "mask.png", mask);
    config_.engine.texturePath = dir_ + "tex.png";
    config_.engine.regionSource = RegionSource::Mask;
    config_.engine.regionMaskPath = dir_ + "mask.png";
    config_.engine.shadingWeight = 1.0;
    config_.engine.keyFrame = kKey;
    for (int i = 0; i < kFrames; ++i) frames_.push_back(frame(i));
  }

  static cv::Point squareAt(int frame) { return {60 + 3 * frame, 70 + frame}; }

  cv::Mat3b frame(int index) const {
    cv::Mat3b f = background_.clone();
    square_.copyTo(f(cv::Rect(squareAt(index), square_.size())));
    return f;
  }

  // Share of the square's inner pixels showing the texture's colour.
  double texturedShare(const cv::Mat3b& img, int index) const {
    const cv::Rect inner(squareAt(index) + cv::Point(8, 8), square_.size() - cv::Size(16, 16));
    cv::Mat1b m;
    cv::inRange(img(inner), cv::Scalar(36, 196, 86), cv::Scalar(44, 204, 94), m);
    return cv::countNonZero(m) / double(inner.area());
  }

  std::string dir_;
  cv::Mat3b background_, square_;
  std::vector<cv::Mat3b> frames_;
  ClipConfig config_;
};

TEST_F(ClipRetexturerTest, BothDirectionsFromAKeyFrameInTheMiddle) {
  ClipRetexturerImpl clip(config_);
  ASSERT_TRUE(clip.error().ok()) << clip.error().message();
  MemoryFrames frames(frames_);
  MemoryOutput out;
  ASSERT_TRUE(clip.run(frames, out, {}).ok());
  ASSERT_EQ(out.order.size(), size_t(kFrames));
  for (int i = 0; i < kFrames; ++i) EXPECT_EQ(out.order[i], uint64_t(i));
  EXPECT_EQ(out.overlays, 0);
  // Every frame, before the key frame too, shows the texture on the square and only there.
  for (int i = 0; i < kFrames; ++i) {
    EXPECT_GT(texturedShare(out.frames[i], i), 0.95) << "frame " << i;
    cv::Mat1b outside(240, 320, uchar(255));
    outside(cv::Rect(squareAt(i) - cv::Point(3, 3), square_.size() + cv::Size(6, 6))).setTo(0);
    EXPECT_EQ(cv::norm(out.frames[i], frames_[i], cv::NORM_INF, outside), 0.0) << "frame " << i;
  }
  // The mesh follows the square in both directions, exactly at the key frame.
  const std::vector<MeshFrame>& states = clip.states();
  ASSERT_EQ(states.size(), size_t(kFrames));
  const std::vector<cv::Point2f>& key = states[kKey].topology->keyPositions;
  for (size_t n = 0; n < key.size(); ++n) EXPECT_EQ(states[kKey].positions[n], key[n]);
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_TRUE(states[i].tracked) << "frame " << i;
    const cv::Point2f shift(squareAt(i) - squareAt(kKey));
    std::vector<float> error;
    for (size_t n = 0; n < states[i].positions.size(); ++n) {
      const int id = states[i].topology->ids[n];
      const auto at =
          std::find(states[kKey].topology->ids.begin(), states[kKey].topology->ids.end(), id);
      if (at == states[kKey].topology->ids.end()) continue;
      const cv::Point2f k = key[at - states[kKey].topology->ids.begin()];
      error.push_back(static_cast<float>(cv::norm(states[i].positions[n] - (k + shift))));
    }
    ASSERT_FALSE(error.empty());
    std::nth_element(error.begin(), error.begin() + error.size() / 2, error.end());
    EXPECT_LT(error[error.size() / 2], 0.5) << "frame " << i;
  }
  // Both halves start from the same key-frame mesh: the generations differ, the topology not.
  EXPECT_NE(states[kKey - 1].generation, states[kKey + 1].generation);
  EXPECT_EQ(states[kKey - 1].topology->triangles.size(),
            states[kKey + 1].topology->triangles.size());
  EXPECT_EQ(clip.stats()[kKey].event, FrameEvent::Initialised);
}

TEST_F(ClipRetexturerTest, ProgressCountsEveryPassAndCanCancel) {
  config_.overlay = true;
  ClipRetexturer clip(config_);
  ASSERT_TRUE(clip.valid());
  MemoryFrames frames(frames_);
  std::vector<ClipProgress> seen;
  MemoryOutput out;
  ASSERT_TRUE(clip.run(frames, out,
                       [&](const ClipProgress& p) {
                         seen.push_back(p);
                         return true;
                       })
                  .ok());
  EXPECT_EQ(out.overlays, kFrames);
  ASSERT_EQ(seen.size(), size_t(kFrames - kKey + kKey + kFrames));
  EXPECT_EQ(seen.front().pass, ClipPass::Forward);
  EXPECT_EQ(seen.front().total, uint64_t(kFrames - kKey));
  EXPECT_EQ(seen[kFrames - kKey].pass, ClipPass::Backward);
  EXPECT_EQ(seen[kFrames - kKey].total, uint64_t(kKey));
  EXPECT_EQ(seen.back().pass, ClipPass::Render);
  EXPECT_EQ(seen.back().done, uint64_t(kFrames));
  EXPECT_EQ(clip.stats().size(), size_t(kFrames));

  MemoryOutput none;
  const Status st =
      clip.run(frames, none, [](const ClipProgress& p) { return p.pass != ClipPass::Backward; });
  EXPECT_FALSE(st.ok());
  EXPECT_EQ(st.message().rfind("cancelled", 0), 0u) << st.message();
  EXPECT_TRUE(none.order.empty());
}

TEST_F(ClipRetexturerTest, ErrorsSayWhatToFix) {
  MemoryFrames frames(frames_);
  MemoryOutput out;
  ClipConfig c = config_;
  c.engine.keyFrame = kFrames;
  Status st = ClipRetexturer(c).run(frames, out);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("beyond the clip"), std::string::npos) << st.message();

  cv::imwrite(dir_ + "small.png", cv::Mat1b(120, 160, uchar(255)));
  c = config_;
  c.engine.regionMaskPath = dir_ + "small.png";
  st = ClipRetexturer(c).run(frames, out);
  EXPECT_FALSE(st.ok());
  EXPECT_NE(st.message().find("key frame 10"), std::string::npos) << st.message();
  EXPECT_TRUE(out.order.empty());

  c = config_;
  c.extraKeys.push_back({kKey, dir_ + "mask.png"});
  ClipRetexturer same(c);
  EXPECT_FALSE(same.valid());
  EXPECT_NE(same.error().message().find("is the key frame"), std::string::npos);
  c = config_;
  c.trajectorySmoothing = -1;
  EXPECT_FALSE(ClipRetexturer(c).valid());
  c = config_;
  c.engine.texturePath = dir_ + "missing.png";
  ClipRetexturer missing(c);
  EXPECT_FALSE(missing.valid());
  EXPECT_FALSE(missing.run(frames, out).ok());
}

}  // namespace
}  // namespace retexture
