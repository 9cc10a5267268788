// SPDX-License-Identifier: GPL-3.0-or-later
// SeamBlender: a seam's step replaced by the patch's own, on wrapping and non-wrapping canvases.
#include <gtest/gtest.h>

#include <cmath>

#include "render/seam_blender.hpp"

namespace retexture {
namespace {

// A swatch whose rows are f(x) (all channels), and two patches of `side` px laid side by side
// at x = 0 and x = second, the second's pixels raised by `offset` (a mismatch the cut left).
struct TwoPatches {
  cv::Mat3b swatch, canvas;
  cv::Mat1i labels;
  std::vector<PatchPlacement> patches;
};

template <class F>
TwoPatches twoPatches(cv::Size canvas, int side, int second, int offset, F f) {
  TwoPatches t;
  t.swatch.create(side, 2 * canvas.width);
  for (int y = 0; y < t.swatch.rows; ++y)
    for (int x = 0; x < t.swatch.cols; ++x) t.swatch(y, x) = cv::Vec3b::all(f(x));
  t.patches = {{{0, 0}, {0, 0}}, {{second, 0}, {second, 0}}};
  t.canvas.create(canvas);
  t.labels.create(canvas);
  for (int y = 0; y < canvas.height; ++y)
    for (int x = 0; x < canvas.width; ++x) {
      // Either patch's pixel here is swatch column x (from = at).
      const bool first = x < second;
      t.canvas(y, x) = cv::Vec3b::all(cv::saturate_cast<uint8_t>(f(x) + (first ? 0 : offset)));
      t.labels(y, x) = first ? 0 : 1;
    }
  return t;
}

// The largest deviation of the canvas's horizontal steps from f's (wrapping or not) over the
// steps from x with near(x).
template <class F, class Near>
double worstStep(const cv::Mat3b& canvas, bool wrap, F f, Near near) {
  double worst = 0.0;
  for (int y = 0; y < canvas.rows; ++y)
    for (int x = 0; x + 1 < canvas.cols + (wrap ? 1 : 0); ++x) {
      if (!near(x)) continue;
      const int x1 = (x + 1) % canvas.cols;
      const double want = f(x + 1) - f(x);  // f continues past the edge: a wrapped f repeats
      for (int c = 0; c < 3; ++c)
        worst = std::max(worst, std::abs(double(canvas(y, x1)[c]) - canvas(y, x)[c] - want));
    }
  return worst;
}

// The largest change of the canvas where far(x).
template <class Far>
double worstChange(const cv::Mat3b& before, const cv::Mat3b& after, Far far) {
  double worst = 0.0;
  for (int y = 0; y < before.rows; ++y)
    for (int x = 0; x < before.cols; ++x)
      if (far(x))
        for (int c = 0; c < 3; ++c)
          worst = std::max(worst, std::abs(double(after(y, x)[c]) - before(y, x)[c]));
  return worst;
}

const auto everywhere = [](int) { return true; };

TEST(SeamBlender, ASeamStepBecomesThePatchsOwnWithoutWrap) {
  // A ramp, one level per px, seam after x = 79; an odd-sized canvas also exercises the DCT's
  // padding.
  const auto ramp = [](int x) { return 40 + x; };
  TwoPatches t = twoPatches({161, 33}, 100, 80, 20, ramp);
  const cv::Mat3b before = t.canvas.clone();
  EXPECT_GE(worstStep(t.canvas, false, ramp, everywhere), 19.0) << "the seam's step before";
  // Almost unscreened, the seam's step is the ramp's exactly (the solve is exact).
  cv::Mat3b wide = t.canvas.clone();
  ASSERT_TRUE(SeamBlender(1000.0).blend(t.swatch, 100, t.patches, t.labels, false, wide).ok());
  EXPECT_LE(worstStep(wide, false, ramp, [](int x) { return x == 79; }), 1.0);
  // Screened as by default, it keeps a tenth of the mismatch, ...
  SeamBlender blender(8.0);
  ASSERT_TRUE(blender.blend(t.swatch, 100, t.patches, t.labels, false, t.canvas).ok());
  EXPECT_LE(worstStep(t.canvas, false, ramp, [](int x) { return x == 79; }), 2.5);
  // ... and spreads the rest over a few reach (20 levels over about 8 px), not as a step, ...
  EXPECT_LE(worstStep(t.canvas, false, ramp, everywhere), 4.0);
  // ... and the texture beyond that is untouched.
  EXPECT_LE(worstChange(before, t.canvas, [](int x) { return std::abs(x - 79.5) > 48; }), 1.0);
}

TEST(SeamBlender, BothSeamsOfAWrappingCanvasBecomeThePatchesOwn) {
  // A sine with the canvas's period, so that the texture tiles; the second patch reaches across
  // the canvas's right edge onto its left, so the seam there is the second patch's too.
  const auto wave = [](int x) {
    return 128 + static_cast<int>(std::lround(40 * std::sin(x * CV_PI / 64)));
  };
  TwoPatches t = twoPatches({128, 24}, 80, 64, 25, wave);
  const cv::Mat3b before = t.canvas.clone();
  EXPECT_GE(worstStep(t.canvas, true, wave, everywhere), 20.0);
  cv::Mat3b wide = t.canvas.clone();
  ASSERT_TRUE(SeamBlender(1000.0).blend(t.swatch, 80, t.patches, t.labels, true, wide).ok());
  const auto seams = [](int x) { return x == 63 || x == 127; };
  EXPECT_LE(worstStep(wide, true, wave, seams), 1.0);
  SeamBlender blender(8.0);
  ASSERT_TRUE(blender.blend(t.swatch, 80, t.patches, t.labels, true, t.canvas).ok());
  EXPECT_LE(worstStep(t.canvas, true, wave, seams), 2.5);
  EXPECT_LE(worstStep(t.canvas, true, wave, everywhere), 4.0);
  EXPECT_LE(worstChange(before, t.canvas, [](int x) { return std::abs(x - 32) < 12; }), 1.0);
}

// A seam that wanders from row to row (so the correction varies down the canvas too), on a
// wrapping canvas of odd size (the real DFT's packed spectrum then has no Nyquist row or column).
TEST(SeamBlender, AWanderingSeamOnAnOddWrappingCanvas) {
  const cv::Size size(127, 25);
  const auto wave = [](int x) {
    return 60 + static_cast<int>(std::lround(20 * std::sin(x * 2 * CV_PI / 127)));
  };
  TwoPatches t = twoPatches(size, 100, 40, 150, wave);
  for (int y = 0; y < size.height; ++y) {
    const int seam = 60 + static_cast<int>(std::lround(20 * std::sin(y * 2 * CV_PI / 25)));
    for (int x = 0; x < size.width; ++x) {
      const bool first = x < seam;
      t.canvas(y, x) = cv::Vec3b::all(cv::saturate_cast<uint8_t>(wave(x) + (first ? 0 : 150)));
      t.labels(y, x) = first ? 0 : 1;
    }
  }
  ASSERT_TRUE(SeamBlender(1000.0).blend(t.swatch, 100, t.patches, t.labels, true, t.canvas).ok());
  // Every step, across and along the seam, is the texture's own again.
  EXPECT_LE(worstStep(t.canvas, true, wave, everywhere), 1.0);
  double vertical = 0.0;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      vertical = std::max(
          vertical, std::abs(double(t.canvas((y + 1) % size.height, x)[0]) - t.canvas(y, x)[0]));
  EXPECT_LE(vertical, 1.0);
}

TEST(SeamBlender, RefusesLabelsOfAnotherSize) {
  cv::Mat3b canvas(16, 16, cv::Vec3b(1, 2, 3));
  const cv::Mat1i labels(8, 8, 0);
  SeamBlender blender;
  EXPECT_FALSE(blender.blend(canvas, 8, {{{0, 0}, {0, 0}}}, labels, true, canvas).ok());
}

}  // namespace
}  // namespace retexture
