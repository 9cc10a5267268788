// SPDX-License-Identifier: GPL-3.0-or-later
// Engine: the state machine, in-place formats, and a textured square that the texture follows.
#include <gtest/gtest.h>

#include "moving_square.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "retexture/engine.hpp"

namespace retexture {
namespace {

class EngineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "retexture_engine_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_";
    cv::Mat3b tex(64, 64, cv::Vec3b(40, 200, 90));
    cv::imwrite(dir_ + "tex.png", tex);
    makeSquareScene(background_, square_);
    cv::Mat1b mask(240, 320, uchar(0));
    mask(cv::Rect(squareAt(0), square_.size())).setTo(255);
    cv::imwrite(dir_ + "mask.png", mask);
    config_.texturePath = dir_ + "tex.png";
    config_.regionSource = RegionSource::Mask;
    config_.regionMaskPath = dir_ + "mask.png";
    config_.shadingWeight = 1.0;
  }

  static cv::Point squareAt(int frame) { return {60 + 2 * frame, 70 + frame}; }

  cv::Mat3b frame(int index) const {
    cv::Mat3b f = background_.clone();
    square_.copyTo(f(cv::Rect(squareAt(index), square_.size())));
    return f;
  }

  static FrameView view(cv::Mat3b& bgr) { return bgrView(bgr); }

  // Pixels that now show the texture's colour.
  static cv::Mat1b textured(const cv::Mat3b& img) {
    cv::Mat1b m;
    cv::inRange(img, cv::Scalar(38, 198, 88), cv::Scalar(42, 202, 92), m);
    return m;
  }

  std::string dir_;
  cv::Mat3b background_, square_;
  EngineConfig config_;
};

TEST_F(EngineTest, InvalidConfigSaysWhy) {
  EngineConfig c = config_;
  c.texturePath = dir_ + "missing.png";
  Engine e(c);
  EXPECT_FALSE(e.valid());
  EXPECT_NE(e.error().message().find("missing.png"), std::string::npos);
  cv::Mat3b f = frame(0), before = f.clone();
  FrameView v = view(f);
  EXPECT_EQ(e.process(v).event, FrameEvent::Error);
  EXPECT_EQ(cv::norm(f, before, cv::NORM_INF), 0.0);

  c = config_;
  c.regionSource = RegionSource::None;
  Engine none(c);
  EXPECT_FALSE(none.valid());
  EXPECT_NE(none.error().message().find("region-rect"), std::string::npos);
}

TEST_F(EngineTest, FramesBeforeTheKeyFramePassThrough) {
  config_.keyFrame = 3;
  Engine e(config_);
  ASSERT_TRUE(e.valid()) << e.error().message();
  for (int i = 0; i < 3; ++i) {
    cv::Mat3b f = frame(0), before = f.clone();
    FrameView v = view(f);
    const FrameStats s = e.process(v);
    EXPECT_EQ(s.state, EngineState::WaitingForKeyFrame);
    EXPECT_FALSE(s.modified);
    EXPECT_EQ(cv::norm(f, before, cv::NORM_INF), 0.0);
  }
  cv::Mat3b f = frame(0);
  FrameView v = view(f);
  const FrameStats s = e.process(v);
  EXPECT_EQ(s.event, FrameEvent::Initialised);
  EXPECT_EQ(s.state, EngineState::Tracking);
  EXPECT_GT(s.nodes, 10);
}

TEST_F(EngineTest, TextureFollowsAMovingSquare) {
  Engine e(config_);
  ASSERT_TRUE(e.valid()) << e.error().message();
  for (int i = 0; i < 30; ++i) {
    cv::Mat3b f = frame(i), before = f.clone();
    FrameView v = view(f);
    const FrameStats s = e.process(v);
    ASSERT_EQ(s.state, EngineState::Tracking) << "frame " << i << ": " << s.message;
    const cv::Rect sq(squareAt(i), square_.size());
    const cv::Mat1b tex = textured(f);
    // Inside the square (2 px margin) it is all texture; 3 px outside it is untouched.
    const cv::Rect inner(sq.x + 2, sq.y + 2, sq.width - 4, sq.height - 4);
    EXPECT_GE(cv::countNonZero(tex(inner)), inner.area() * 99 / 100) << "frame " << i;
    cv::Mat1b outside(f.size(), uchar(255));
    outside(cv::Rect(sq.x - 3, sq.y - 3, sq.width + 6, sq.height + 6)).setTo(0);
    cv::Mat diff;
    cv::absdiff(f, before, diff);
    cv::Mat1b changed;
    cv::cvtColor(diff, changed, cv::COLOR_BGR2GRAY);
    EXPECT_EQ(cv::countNonZero(changed & outside), 0) << "frame " << i;
  }
}

TEST_F(EngineTest, LostWhenTheSurfaceVanishesThenReinit) {
  Engine e(config_);
  cv::Mat3b f = frame(0);
  FrameView v = view(f);
  ASSERT_EQ(e.process(v).event, FrameEvent::Initialised);
  cv::Mat3b blank(240, 320, cv::Vec3b(128, 128, 128));
  FrameView b = view(blank);
  const FrameStats lost = e.process(b);
  EXPECT_EQ(lost.state, EngineState::Lost);
  EXPECT_EQ(lost.event, FrameEvent::TrackingLost);
  cv::Mat3b blank2(240, 320, cv::Vec3b(128, 128, 128)), copy = blank2.clone();
  FrameView b2 = view(blank2);
  EXPECT_FALSE(e.process(b2).modified);
  EXPECT_EQ(cv::norm(blank2, copy, cv::NORM_INF), 0.0);
  e.reinit();
  cv::Mat3b again = frame(0);
  FrameView a = view(again);
  const FrameStats s = e.process(a);
  EXPECT_EQ(s.state, EngineState::Tracking);
  EXPECT_GT(cv::countNonZero(textured(again)), 5000);
}

TEST_F(EngineTest, EmptyMaskIsAWarningAndIdleUntilReinit) {
  cv::imwrite(dir_ + "empty.png", cv::Mat1b(240, 320, uchar(0)));
  config_.regionMaskPath = dir_ + "empty.png";
  Engine e(config_);
  ASSERT_TRUE(e.valid());
  cv::Mat3b f = frame(0);
  FrameView v = view(f);
  const FrameStats s = e.process(v);
  EXPECT_EQ(s.event, FrameEvent::EmptyRegion);
  EXPECT_EQ(s.state, EngineState::Idle);
  EXPECT_NE(s.message.find("empty"), std::string::npos);
}

TEST_F(EngineTest, FrameSizeChangeReinitialises) {
  config_.scaleMismatchedMask = true;
  Engine e(config_);
  cv::Mat3b f = frame(0);
  FrameView v = view(f);
  ASSERT_EQ(e.process(v).event, FrameEvent::Initialised);
  cv::Mat3b big;
  cv::resize(frame(0), big, cv::Size(640, 480));
  FrameView bv = view(big);
  const FrameStats s = e.process(bv);
  EXPECT_EQ(s.event, FrameEvent::Initialised);
  EXPECT_FALSE(s.warning.empty());  // the mask was scaled to the new size
  EXPECT_GT(cv::countNonZero(textured(big)), 4 * 5000);
}

TEST_F(EngineTest, LookChangesKeepTrackingStructuralOnesReinit) {
  Engine e(config_);
  cv::Mat3b f = frame(0);
  FrameView v = view(f);
  ASSERT_EQ(e.process(v).event, FrameEvent::Initialised);
  EngineConfig c = config_;
  c.shadingWeight = 0.3;
  ASSERT_TRUE(e.update(c).ok());
  cv::Mat3b f1 = frame(1);
  FrameView v1 = view(f1);
  EXPECT_EQ(e.process(v1).event, FrameEvent::None);
  c.meshSpacing = 24;
  ASSERT_TRUE(e.update(c).ok());
  cv::Mat3b f2 = frame(2);
  FrameView v2 = view(f2);
  EXPECT_EQ(e.process(v2).event, FrameEvent::Initialised);
  c.shadingWeight = 2.0;
  EXPECT_FALSE(e.update(c).ok());
}

TEST_F(EngineTest, I420IsCompositedInPlaceInsideTheBoxOnly) {
  Engine e(config_);
  const cv::Mat3b bgr = frame(0);
  cv::Mat yuv;
  cv::cvtColor(bgr, yuv, cv::COLOR_BGR2YUV_I420);
  const cv::Mat before = yuv.clone();
  FrameView v;
  v.format = PixelFormat::I420;
  v.width = 320;
  v.height = 240;
  v.data[0] = yuv.data;
  v.data[1] = yuv.data + 320 * 240;
  v.data[2] = v.data[1] + 160 * 120;
  v.stride[0] = 320;
  v.stride[1] = v.stride[2] = 160;
  const FrameStats s = e.process(v);
  ASSERT_EQ(s.event, FrameEvent::Initialised) << s.message;
  const cv::Rect sq(squareAt(0), square_.size());
  cv::Mat diff;
  cv::absdiff(yuv, before, diff);
  const cv::Mat1b y = diff(cv::Rect(0, 0, 320, 240));
  EXPECT_GT(cv::countNonZero(y(sq)), sq.area() / 2);
  cv::Mat1b outside = y.clone();
  outside(cv::Rect(sq.x - 1, sq.y - 1, sq.width + 2, sq.height + 2)).setTo(0);
  EXPECT_EQ(cv::countNonZero(outside), 0);
}

TEST_F(EngineTest, ReacquiresARegionThatLeftAndCameBack) {
  // A reddish textured square (colour key) slides out to the right, is gone for a while, and
  // comes back from the left. The engine goes Lost and re-acquires it by colour.
  config_.regionSource = RegionSource::Color;
  config_.regionColor = ColorRgb{200, 60, 50};
  config_.regionTolerance = 40;
  config_.reacquireInterval = 3;
  Engine e(config_);
  ASSERT_TRUE(e.valid()) << e.error().message();
  cv::RNG rng(5);
  cv::Mat3b red(60, 60);
  rng.fill(red, cv::RNG::UNIFORM, 0, 40);
  red += cv::Scalar(50, 60, 200);  // BGR
  auto frameAt = [&](int x) {
    cv::Mat3b f = background_.clone();
    const cv::Rect r = cv::Rect(x, 90, 60, 60) & cv::Rect(0, 0, 320, 240);
    if (!r.empty()) red(cv::Rect(r.x - x, 0, r.width, r.height)).copyTo(f(r));
    return f;
  };
  bool lost = false, back = false;
  int texturedPixels = 0;
  for (int i = 0; i < 70; ++i) {
    // 0-19: moves right and leaves; 20-39: gone; 40-69: back, moving right from x = 20.
    const int x = i < 20 ? 200 + 8 * i : i < 40 ? 400 : 20 + 2 * (i - 40);
    cv::Mat3b f = frameAt(x);
    FrameView v = view(f);
    const FrameStats s = e.process(v);
    if (s.state == EngineState::Lost) lost = true;
    if (lost && (s.event == FrameEvent::Reacquired || s.event == FrameEvent::Rekeyed)) back = true;
    if (i == 69) texturedPixels = cv::countNonZero(textured(f)(cv::Rect(x + 5, 95, 50, 50)));
  }
  EXPECT_TRUE(lost);
  EXPECT_TRUE(back);
  EXPECT_GT(texturedPixels, 50 * 50 * 9 / 10);
}

// A shirt split by its tie: the square with a dark stripe down its middle, moving together; the
// key mask (with a speck of brush spatter) leaves the tie out. Both parts are textured and
// tracked, the tie never is, and the speck is reported and dropped.
TEST_F(EngineTest, BothPartsOfASplitSurfaceAreTexturedAndTracked) {
  const cv::Rect tie(34, 0, 12, 80);  // in square coordinates
  auto truthAt = [&](int i) {
    cv::Mat1b t(240, 320, uchar(0));
    const cv::Rect sq(squareAt(i), square_.size());
    t(sq).setTo(255);
    t(tie + sq.tl()).setTo(0);
    return t;
  };
  cv::Mat1b mask = truthAt(0);
  mask(cv::Rect(10, 10, 2, 2)).setTo(255);
  cv::imwrite(dir_ + "split.png", mask);
  config_.regionMaskPath = dir_ + "split.png";
  for (int variant = 0; variant < 3; ++variant) {
    const char* name[] = {"lk", "lk + visibility", "dense"};
    SCOPED_TRACE(name[variant]);
    EngineConfig c = config_;
    c.visibility = variant == 1;
    if (variant == 2) c.tracker = TrackerKind::Dense;
    Engine e(c);
    ASSERT_TRUE(e.valid()) << e.error().message();
    double worstIou = 1.0;
    for (int i = 0; i < 30; ++i) {
      cv::Mat3b f = frame(i);
      const cv::Rect sq(squareAt(i), square_.size());
      f(tie + sq.tl()).setTo(cv::Vec3b(30, 20, 150));
      FrameView v = view(f);
      const FrameStats s = e.process(v);
      ASSERT_EQ(s.state, EngineState::Tracking) << "frame " << i << ": " << s.message;
      if (i == 0) {
        EXPECT_NE(s.warning.find("dropped 1 speck"), std::string::npos) << s.warning;
        EXPECT_NE(s.warning.find("kept 2 parts"), std::string::npos) << s.warning;
      }
      const cv::Mat1b tex = textured(f), truth = truthAt(i);
      // Both parts' insides (2 px margin) are texture; the tie's (2 px margin) is not.
      for (const cv::Rect part :
           {cv::Rect(0, 0, tie.x, 80), cv::Rect(tie.br().x, 0, 80 - tie.br().x, 80)}) {
        const cv::Rect inner(sq.x + part.x + 2, sq.y + 2, part.width - 4, part.height - 4);
        EXPECT_GE(cv::countNonZero(tex(inner)), inner.area() * 99 / 100) << "frame " << i;
      }
      const cv::Rect tieInner(sq.x + tie.x + 2, sq.y + 2, tie.width - 4, tie.height - 4);
      EXPECT_EQ(cv::countNonZero(tex(tieInner)), 0) << "frame " << i;
      const double iou = double(cv::countNonZero(tex & truth)) / cv::countNonZero(tex | truth);
      worstIou = std::min(worstIou, iou);
    }
    std::printf("%s: worst IoU %.4f\n", name[variant], worstIou);
    // Only exact texture colour counts, and the key outline's 1 px feather blends each part's
    // edge: of 2 x 34 x 80 px with 2 x 228 px of outline that leaves about 0.92; one part alone
    // would be 0.5.
    EXPECT_GT(worstIou, 0.9);
  }
}

// The same split square with a texture whose colour is its coordinate (R = u, G = v, 1 level per
// texel): through tracking, the coordinates step across the tie as the parts' own texel rate
// continues them, as on one surface.
TEST_F(EngineTest, TextureContinuesAcrossTheTieWhileTracked) {
  cv::Mat3b ramp(256, 256);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) ramp(y, x) = cv::Vec3b(100, uchar(y), uchar(x));
  cv::imwrite(dir_ + "ramp.png", ramp);
  const cv::Rect tie(34, 0, 12, 80);
  cv::Mat1b mask(240, 320, uchar(0));
  const cv::Rect sq0(squareAt(0), square_.size());
  mask(sq0).setTo(255);
  mask(tie + sq0.tl()).setTo(0);
  cv::imwrite(dir_ + "split.png", mask);
  config_.regionMaskPath = dir_ + "split.png";
  config_.texturePath = dir_ + "ramp.png";
  for (TrackerKind tracker : {TrackerKind::Lk, TrackerKind::Dense}) {
    SCOPED_TRACE(tracker == TrackerKind::Lk ? "lk" : "dense");
    EngineConfig c = config_;
    c.tracker = tracker;
    Engine e(c);
    ASSERT_TRUE(e.valid()) << e.error().message();
    double worst = 0.0;
    for (int i = 0; i < 30; ++i) {
      cv::Mat3b f = frame(i);
      const cv::Rect sq(squareAt(i), square_.size());
      f(tie + sq.tl()).setTo(cv::Vec3b(30, 20, 150));
      FrameView v = view(f);
      ASSERT_EQ(e.process(v).state, EngineState::Tracking) << "frame " << i;
      // Columns 2 px inside each part's edge facing the tie (clear of the feather), and the
      // parts' rate over the 8 px beyond them.
      const int xl = sq.x + tie.x - 3, xr = sq.x + tie.br().x + 2;
      cv::Vec2d sum(0, 0), rates(0, 0);
      int rows = 0;
      for (int y = sq.y + 4; y < sq.br().y - 4; ++y, ++rows) {
        auto uv = [&](int x) { return cv::Vec2d(f(y, x)[2], f(y, x)[1]); };
        const cv::Vec2d rate = (uv(xl) - uv(xl - 8) + uv(xr + 8) - uv(xr)) / 16.0;
        sum += uv(xr) - uv(xl) - rate * (xr - xl);
        rates += rate;
      }
      worst = std::max(worst, cv::norm(sum / rows));
      // The ramp shows: u advances a texel per px, v not at all along a row.
      EXPECT_NEAR(rates[0] / rows, 1.0, 0.05) << "frame " << i;
      EXPECT_NEAR(rates[1] / rows, 0.0, 0.05) << "frame " << i;
    }
    std::printf("%s: worst mean phase step across the tie %.3f texels\n",
                tracker == TrackerKind::Lk ? "lk" : "dense", worst);
    // 1 level per texel: rounding is +-0.5 level per pixel, averaged over 72 rows; a part that
    // started its own coordinates would be tens of texels off.
    EXPECT_LT(worst, 1.0);
  }
}

}  // namespace
}  // namespace retexture
