// SPDX-License-Identifier: GPL-3.0-or-later
// Engine with visibility: a sheet revealed from behind an occluder is textured with no seam.
#include <gtest/gtest.h>

#include "coordinate_texture.hpp"
#include "moving_square.hpp"

#include <algorithm>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "retexture/engine.hpp"

namespace retexture {
namespace {

constexpr int kWidth = 480, kHeight = 360;
constexpr int kSheetTop = 70, kSheetHeight = 220, kSheetWidth = 260;
constexpr int kKeyVisible = 150;  // sheet columns [0, 150) are visible at frame 0
constexpr int kFrames = 27;
constexpr int kMargin = 2;  // px from an outline that the checks skip (feather, cut wobble)

// The warm sheet lies at sheetLeft(t); an occluder of the
// background's blue-green colour covers everything right of edge(t) and slides right, so the
// visible part of the sheet grows by 3 px per frame.
struct Scene {
  int sheetSpeed = 0;  // px per frame the sheet moves right
  int edgeSpeed = 3;   // px per frame the occluder's edge moves right

  int sheetLeft(int t) const { return 100 + sheetSpeed * t; }
  int edge(int t) const { return sheetLeft(0) + kKeyVisible + edgeSpeed * t; }
  // The visible sheet covers frame columns [sheetLeft(t), visibleEnd(t)).
  int visibleEnd(int t) const { return std::min(edge(t), sheetLeft(t) + kSheetWidth); }
};

class VisibilityEngineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "retexture_visibility_engine_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_";
    writeCoordinateTexture(dir_ + "tex.png");
    background_ = paintPattern(finePattern({kWidth, kHeight}, 11), cv::Scalar(175, 150, 40), 22.0);
    occluder_ = paintPattern(finePattern({kWidth, kHeight}, 12), cv::Scalar(175, 150, 40), 22.0);
    sheet_ =
        paintPattern(finePattern({kSheetWidth, kSheetHeight}, 13), cv::Scalar(50, 110, 155), 20.0);
    for (const cv::Mat3b* m : {&background_, &occluder_, &sheet_}) {
      std::vector<cv::Mat1b> channels;
      cv::split(*m, channels);
      double maxRed = 0.0;
      cv::minMaxLoc(channels[2], nullptr, &maxRed);
      ASSERT_LT(maxRed, 240.0);  // only the texture reaches red 255
    }
    config_.texturePath = dir_ + "tex.png";
    config_.regionSource = RegionSource::Mask;
    config_.regionMaskPath = dir_ + "mask.png";
    config_.shadingWeight = 1.0;
    config_.textureWrap = TextureWrap::Repeat;
    config_.textureScale = 1.0;
    // u and v start at 10 at the region's corner: the at most 230 visible sheet columns and its
    // 220 rows then stay inside one texture period, away from the wrap where bilinear sampling
    // blends texel 255 with texel 0.
    config_.textureOffsetX = 10.0;
    config_.textureOffsetY = 10.0;
  }

  cv::Mat3b frame(const Scene& s, int t) const {
    cv::Mat3b f = background_.clone();
    const int x0 = s.sheetLeft(t), x1 = s.visibleEnd(t);
    sheet_(cv::Rect(0, 0, x1 - x0, kSheetHeight))
        .copyTo(f(cv::Rect(x0, kSheetTop, x1 - x0, kSheetHeight)));
    const int e = s.edge(t);
    if (e < kWidth) occluder_(cv::Rect(0, 0, kWidth - e, kHeight)).copyTo(f.colRange(e, kWidth));
    return f;
  }

  void writeMask(const Scene& s) const {
    cv::Mat1b mask(kHeight, kWidth, uchar(0));
    mask(cv::Rect(s.sheetLeft(0), kSheetTop, s.visibleEnd(0) - s.sheetLeft(0), kSheetHeight))
        .setTo(255);
    cv::imwrite(dir_ + "mask.png", mask);
  }

  static FrameView view(cv::Mat3b& bgr) { return bgrView(bgr); }

  // Runs the clip; keeps the composited key frame and last frame.
  void run(const Scene& s, bool visibility) {
    writeMask(s);
    config_.visibility = visibility;
    Engine e(config_);
    ASSERT_TRUE(e.valid()) << e.error().message();
    for (int t = 0; t < kFrames; ++t) {
      cv::Mat3b f = frame(s, t);
      FrameView v = view(f);
      const FrameStats st = e.process(v);
      ASSERT_EQ(st.state, EngineState::Tracking) << "frame " << t << ": " << st.message;
      added_ += st.nodesAdded;
      // Tracked frames report the band and the cut; with visibility off both stay 0.
      if (t > 0) {
        bandFrames_ += st.bandPixels > 0;
        cutFrames_ += st.cutUs > 0;
        EXPECT_EQ(st.flippedTriangles, 0) << "frame " << t;
      }
      if (t == 0) {
        key_ = f;
        keyWarning_ = st.warning;
      }
      if (t == kFrames - 1) last_ = f;
    }
  }

  std::string dir_;
  cv::Mat3b background_, occluder_, sheet_;
  EngineConfig config_;
  cv::Mat3b key_, last_;
  int added_ = 0;
  int bandFrames_ = 0, cutFrames_ = 0;
  std::string keyWarning_;
};

// Fraction of revealed sheet pixels (not visible at frame 0, > kMargin px from every outline)
// that are fully retextured at the last frame.
double revealedTextured(const Scene& s, const cv::Mat3b& last) {
  const int t = kFrames - 1;
  const int x0 = s.sheetLeft(t) + kKeyVisible, x1 = s.visibleEnd(t) - kMargin - 1;
  int total = 0, textured = 0;
  for (int y = kSheetTop + kMargin + 1; y < kSheetTop + kSheetHeight - kMargin - 1; ++y)
    for (int x = x0; x < x1; ++x) {
      ++total;
      textured += fullyTextured(last(y, x));
    }
  return total ? static_cast<double>(textured) / total : 0.0;
}

// Issue 6, acceptance 2, at the last frame: from 6 px inside the key frame's outline to 3 px
// inside the current one, neighbouring pixels differ by the expected step (u + 1 to the right,
// v + 1 downwards) within kJump texture px. And the revealed part continues the key frame's
// coordinates: u = u(key column) + the sheet distance, v = v(key column), within
// `slack` + `drift` * (px from the old outline).
void checkContinuity(const Scene& s, const cv::Mat3b& key, const cv::Mat3b& last, double slack,
                     double drift) {
  constexpr int kJump = 2;
  const int t = kFrames - 1;
  const int seam = s.sheetLeft(t) + kKeyVisible;   // first revealed column at the last frame
  const int xEnd = s.visibleEnd(t) - kMargin - 1;  // exclusive
  const int yBegin = kSheetTop + kMargin + 1, yEnd = kSheetTop + kSheetHeight - kMargin - 1;
  const int keyRef = s.sheetLeft(0) + kKeyVisible - kMargin - 2;  // a fully covered key column
  int pairs = 0, wanted = 0, jumps = 0, compared = 0, off = 0;
  double worstOff = 0.0;
  std::ostringstream jumpAt;
  // Mean u error per 10 columns from the seam, for the failure message.
  std::vector<double> profile((xEnd - seam) / 10 + 1, 0.0);
  std::vector<int> profileCount(profile.size(), 0);
  auto pair = [&](int x, int y, int x2, int y2) {
    ++wanted;
    if (!fullyTextured(last(y, x)) || !fullyTextured(last(y2, x2))) return;
    ++pairs;
    const int du = wrapped(last(y2, x2)[0] - last(y, x)[0]) - (x2 - x);
    const int dv = wrapped(last(y2, x2)[1] - last(y, x)[1]) - (y2 - y);
    if (std::abs(du) <= kJump && std::abs(dv) <= kJump) return;
    if (jumps++ < 8)
      jumpAt << " (" << x << "," << y << ")-(" << x2 << "," << y2 << "): u " << du << " v " << dv
             << " beyond the step;";
  };
  for (int y = yBegin; y < yEnd; ++y) {
    for (int x = seam - 6; x + 1 < xEnd; ++x) {
      pair(x, y, x + 1, y);
      if (x >= seam && y + 1 < yEnd) pair(x, y, x, y + 1);
    }
    if (!fullyTextured(key(y, keyRef))) continue;
    const int uRef = key(y, keyRef)[0], vRef = key(y, keyRef)[1];
    for (int x = seam; x < xEnd; ++x) {
      if (!fullyTextured(last(y, x))) continue;
      ++compared;
      const int sheetDistance = (x - s.sheetLeft(t)) - (keyRef - s.sheetLeft(0));
      const int du = wrapped(last(y, x)[0] - uRef - sheetDistance);
      const int dv = wrapped(last(y, x)[1] - vRef);
      const double d = std::max(std::abs(du), std::abs(dv));
      profile[(x - seam) / 10] += du;
      ++profileCount[(x - seam) / 10];
      worstOff = std::max(worstOff, d);
      off += d > slack + drift * (x - seam);
    }
  }
  std::ostringstream trend;
  for (size_t i = 0; i < profile.size(); ++i)
    if (profileCount[i]) trend << " +" << 10 * i << "px: " << profile[i] / profileCount[i] << ";";
  EXPECT_GE(pairs, wanted * 95 / 100) << "too few fully textured neighbours near the seam";
  EXPECT_EQ(jumps, 0) << "texture coordinates jump by more than " << kJump
                      << " texture px between neighbours:" << jumpAt.str();
  EXPECT_GT(compared, (xEnd - seam) * (yEnd - yBegin) * 9 / 10);
  EXPECT_EQ(off, 0) << "revealed pixels whose uv is off the key frame's continued coordinates "
                       "(worst "
                    << worstOff << " texture px); mean u error by distance from the old outline:"
                    << trend.str();
}

TEST_F(VisibilityEngineTest, RevealedSurfaceIsTexturedContinuously) {
  const Scene s;  // static sheet, 78 px revealed
  run(s, true);
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_GT(added_, 0);
  EXPECT_EQ(bandFrames_, kFrames - 1);
  EXPECT_EQ(cutFrames_, kFrames - 1);
  EXPECT_GE(revealedTextured(s, last_), 0.95);
  // Nothing moves but the occluder: the nodes stay where they were and the extrapolated
  // coordinates are exact, up to the 8-bit decoding.
  checkContinuity(s, key_, last_, 2.0, 0.0);
}

TEST_F(VisibilityEngineTest, WithoutVisibilityTheRevealedSurfaceStaysUntextured) {
  const Scene s;
  run(s, false);
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_EQ(added_, 0);
  EXPECT_EQ(bandFrames_, 0);
  EXPECT_EQ(cutFrames_, 0);
  EXPECT_LT(revealedTextured(s, last_), 0.2);  // the check above can fail
}

TEST_F(VisibilityEngineTest, MovingSheetRevealedIsTexturedContinuously) {
  Scene s;  // the sheet moves right 1 px per frame, the occluder 4: 78 px revealed as it moves
  s.sheetSpeed = 1;
  s.edgeSpeed = 4;
  run(s, true);
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_GT(added_, 0);
  EXPECT_GE(revealedTextured(s, last_), 0.95);
  // New nodes take their key positions from tracked neighbours, so they carry the tracker's
  // sub-pixel error: 1 px more at the seam, and a drift of 5 % of the distance extrapolated. A
  // seam is still caught by the neighbour check, and a map that stops (replicated) beyond some
  // column falls behind by 1 px per px.
  checkContinuity(s, key_, last_, 3.0, 0.05);
}

// A sheet of the background's own colours: the colour models cannot tell them apart, so the
// stage says so at the key frame and stays off instead of cutting an outline at random.
TEST_F(VisibilityEngineTest, CamouflagedRegionTurnsVisibilityOffWithAWarning) {
  sheet_ =
      paintPattern(finePattern({kSheetWidth, kSheetHeight}, 13), cv::Scalar(175, 150, 40), 22.0);
  const Scene s;
  run(s, true);
  ASSERT_FALSE(HasFatalFailure());
  EXPECT_NE(keyWarning_.find("visibility off"), std::string::npos) << keyWarning_;
  EXPECT_EQ(bandFrames_, 0);
  EXPECT_EQ(added_, 0);
}

}  // namespace
}  // namespace retexture
