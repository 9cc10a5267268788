// SPDX-License-Identifier: GPL-3.0-or-later
// Swatch synthesis: seam visibility per swatch kind, determinism, refusals, the engine's use.
#include <gtest/gtest.h>

#include "moving_square.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "render/overlap_matcher.hpp"
#include "render/seam_cut.hpp"
#include "render/seam_energy.hpp"
#include "render/swatch_synthesizer.hpp"
#include "retexture/engine.hpp"
#include "swatch_kinds.hpp"

namespace retexture {
namespace {

constexpr int kOutput = 1024;  // acceptance 4: a 1024 x 1024 texture
// Acceptance 4: gradient energy across seams at most 1.2 x the swatch's own.
constexpr double kMaxSeamRatio = 1.2;

struct Synthesized {
  cv::Mat3b texture;
  cv::Mat1i patches;
};

Synthesized synthesize(const cv::Mat3b& swatch, uint64_t seed, bool tileable = true,
                       int size = kOutput) {
  SwatchOptions o;
  o.seed = seed;
  o.tileable = tileable;
  SwatchSynthesizer synth(o);
  Synthesized s;
  const Status st = synth.synthesize(swatch, cv::Size(size, size), s.texture, &s.patches);
  EXPECT_TRUE(st.ok()) << st.message();
  return s;
}

class SeamRatio : public ::testing::TestWithParam<std::tuple<const char*, int>> {};

TEST_P(SeamRatio, SeamsAreNoStrongerThanTheSwatchsOwnEdges) {
  const auto [kind, side] = GetParam();
  const cv::Mat3b swatch = SwatchKinds::byName(kind, side, 11);
  ASSERT_FALSE(swatch.empty());
  const Synthesized s = synthesize(swatch, 3);
  ASSERT_EQ(s.texture.size(), cv::Size(kOutput, kOutput));
  double lo = 0.0, hi = 0.0;
  cv::minMaxLoc(s.patches, &lo, &hi);
  EXPECT_GE(lo, 0.0) << "every texel comes from a patch";
  EXPECT_GT(hi, 100.0) << "many patches";
  // Wrap-around pairs included: the texture must tile without a visible seam too.
  const SeamEnergyReport e = SeamEnergy::measure(s.texture, s.patches, swatch, true);
  EXPECT_GT(e.seamPairs, kOutput * 20);
  EXPECT_LE(e.ratio, kMaxSeamRatio)
      << kind << " " << side << ": seam " << e.seam << ", swatch " << e.swatch;
  // The texture is the swatch's: similar mean colour (the seams are not hidden by blurring).
  const cv::Scalar a = cv::mean(s.texture), b = cv::mean(swatch);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 12.0) << kind << " channel " << c;
}

INSTANTIATE_TEST_SUITE_P(Kinds, SeamRatio,
                         ::testing::Combine(::testing::Values("bricks", "fine-noise", "noise",
                                                              "coarse-noise", "pebbles", "grain"),
                                            ::testing::Values(64, 128)));

// The cut alone leaves smooth noise's seams at several times its own gradient energy (every seam
// keeps some step); the gradient-domain blend brings them to the texture's level without
// flattening the band around them.
TEST(SwatchSynthesizer, BlendingHidesSmoothNoiseSeamsTheCutLeaves) {
  const cv::Mat3b swatch = SwatchKinds::noise(64, 11, 3.0);
  SwatchOptions off;
  off.blend = false;
  Synthesized raw;
  ASSERT_TRUE(
      SwatchSynthesizer(off).synthesize(swatch, {512, 512}, raw.texture, &raw.patches).ok());
  const Synthesized on = synthesize(swatch, 1, true, 512);
  const SeamEnergyReport a = SeamEnergy::measure(raw.texture, raw.patches, swatch, true);
  const SeamEnergyReport b = SeamEnergy::measure(on.texture, on.patches, swatch, true);
  EXPECT_GT(a.ratio, 3.0);
  EXPECT_LE(b.ratio, kMaxSeamRatio);
  EXPECT_GT(b.ratio, 0.5) << "a seam smoother than the texture is a visible line too";
  EXPECT_GT(b.bandRatio, 0.7) << "the seams' surroundings keep the texture's contrast";
}

// Two placers quilt two bands of rows at once, each with its own generator: the texture is the
// same whichever thread runs which band, and with one thread.
TEST(SwatchSynthesizer, TheSameTextureOnOneThreadAsOnTwo) {
  const cv::Mat3b swatch = SwatchKinds::pebbles(64, 5);
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const Synthesized one = synthesize(swatch, 7, true, 512);
  const Synthesized oneFlat = synthesize(swatch, 7, false, 300);
  cv::setNumThreads(std::max(2, threads));
  const Synthesized two = synthesize(swatch, 7, true, 512);
  const Synthesized twoFlat = synthesize(swatch, 7, false, 300);
  cv::setNumThreads(threads);
  EXPECT_EQ(cv::norm(one.texture, two.texture, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(one.patches, two.patches, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(oneFlat.texture, twoFlat.texture, cv::NORM_INF), 0.0);
}

TEST(SeamEnergy, ASeamBetweenUnrelatedPatchesIsMeasuredAsVisible) {
  // The metric must be able to fail: two halves of different noise meet at a hard seam.
  const cv::Mat3b a = SwatchKinds::noise(64, 1), b = SwatchKinds::noise(64, 2);
  cv::Mat3b joined(64, 64);
  cv::Mat1i patches(64, 64, 0);
  a(cv::Rect(0, 0, 32, 64)).copyTo(joined(cv::Rect(0, 0, 32, 64)));
  cv::Mat3b shifted = b + cv::Scalar(60, 60, 60);
  shifted(cv::Rect(32, 0, 32, 64)).copyTo(joined(cv::Rect(32, 0, 32, 64)));
  patches(cv::Rect(32, 0, 32, 64)).setTo(1);
  const SeamEnergyReport e = SeamEnergy::measure(joined, patches, a, false);
  EXPECT_EQ(e.seamPairs, 64);
  EXPECT_GT(e.ratio, 2.0);
}

TEST(SwatchSynthesizer, DeterministicForASeedAndDifferentAcrossSeeds) {
  const cv::Mat3b swatch = SwatchKinds::pebbles(96, 5);
  const Synthesized a = synthesize(swatch, 42, true, 512);
  const Synthesized b = synthesize(swatch, 42, true, 512);
  const Synthesized c = synthesize(swatch, 43, true, 512);
  EXPECT_EQ(cv::norm(a.texture, b.texture, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.patches, b.patches, cv::NORM_INF), 0.0);
  cv::Mat diff;
  cv::absdiff(a.texture, c.texture, diff);
  cv::Mat1b differs;
  cv::cvtColor(diff, differs, cv::COLOR_BGR2GRAY);
  // Another seed takes other patches nearly everywhere.
  EXPECT_GT(cv::countNonZero(differs > 8), differs.total() / 2);
}

TEST(SwatchSynthesizer, NotTileableStillCoversTheSizeAsked) {
  const cv::Mat3b swatch = SwatchKinds::pebbles(64, 9);
  const Synthesized s = synthesize(swatch, 1, false, 300);
  ASSERT_EQ(s.texture.size(), cv::Size(300, 300));
  double lo = 0.0;
  cv::minMaxLoc(s.patches, &lo);
  EXPECT_GE(lo, 0.0);
  EXPECT_LE(SeamEnergy::measure(s.texture, s.patches, swatch, false).ratio, kMaxSeamRatio);
}

TEST(SwatchSynthesizer, OptionsCheckExplainsBadValues) {
  EXPECT_TRUE(SwatchOptions{}.check().ok());
  SwatchOptions o;
  o.patchSize = 4;
  EXPECT_NE(o.check().message().find("patch size"), std::string::npos);
  o = SwatchOptions{};
  o.overlap = 0.05;
  EXPECT_FALSE(o.check().ok());
  o.overlap = 0.6;
  EXPECT_FALSE(o.check().ok());
  o.overlap = std::nan("");
  EXPECT_FALSE(o.check().ok());
  o = SwatchOptions{};
  o.tolerance = -0.1;
  EXPECT_NE(o.check().message().find("tolerance"), std::string::npos);
  o = SwatchOptions{};
  o.reconcile = 20.0;
  EXPECT_NE(o.check().message().find("reconcile"), std::string::npos);
  o = SwatchOptions{};
  o.patchSize = 300;
  EXPECT_FALSE(o.check().ok());
  cv::Mat3b out;
  EXPECT_FALSE(SwatchSynthesizer(o).synthesize(SwatchKinds::noise(64, 1), {256, 256}, out).ok());
}

TEST(SwatchSynthesizer, RefusesEmptyTooSmallAndTooLargeSwatches) {
  SwatchSynthesizer synth;
  cv::Mat3b out;
  const Status empty = synth.synthesize(cv::Mat3b(), {256, 256}, out);
  EXPECT_EQ(empty.code(), StatusCode::Invalid);
  EXPECT_NE(empty.message().find("empty"), std::string::npos);
  const Status small = synth.synthesize(cv::Mat3b(12, 40, cv::Vec3b(1, 2, 3)), {256, 256}, out);
  EXPECT_NE(small.message().find("40x12"), std::string::npos) << small.message();
  EXPECT_NE(small.message().find("at least 16"), std::string::npos) << small.message();
  const Status large = synth.synthesize(cv::Mat3b(64, 300, cv::Vec3b(1, 2, 3)), {256, 256}, out);
  EXPECT_NE(large.message().find("300x64"), std::string::npos) << large.message();
  EXPECT_NE(large.message().find("at most 256"), std::string::npos) << large.message();
  EXPECT_TRUE(out.empty());
  // Too small an output for a tileable texture (two patches), or too large.
  EXPECT_FALSE(synth.synthesize(SwatchKinds::noise(64, 1), {40, 256}, out).ok());
  EXPECT_FALSE(synth.synthesize(SwatchKinds::noise(64, 1), {256, 5000}, out).ok());
  cv::Mat3b loaded;
  const Status missing = SwatchSynthesizer::load(::testing::TempDir() + "no_such.png", loaded);
  EXPECT_EQ(missing.code(), StatusCode::NotFound);
  EXPECT_NE(missing.message().find("no_such.png"), std::string::npos);
}

TEST(OverlapMatcher, AgreesWithMatchTemplateOnTheMask) {
  cv::RNG rng(5);
  for (int side : {16, 24}) {
    cv::Mat3b swatch(70, 64), templ(side, side);
    rng.fill(swatch, cv::RNG::UNIFORM, 0, 256);
    rng.fill(templ, cv::RNG::UNIFORM, 0, 256);
    cv::Mat1b mask(side, side, uchar(0));
    mask(cv::Rect(0, 0, side / 4, side)).setTo(255);
    mask(cv::Rect(0, 0, side, side / 3)).setTo(255);
    mask(cv::Rect(side - 3, 0, 3, side)).setTo(255);
    OverlapMatcher matcher;
    matcher.setSwatch(swatch, side);
    cv::Mat1f ours, theirs;
    matcher.match(templ, mask, ours);
    cv::Mat3f s, t;
    swatch.convertTo(s, CV_32F);
    templ.convertTo(t, CV_32F);
    cv::matchTemplate(s, t, theirs, cv::TM_SQDIFF, mask);
    ASSERT_EQ(ours.size(), theirs.size());
    double scale = 0.0;
    cv::minMaxLoc(theirs, nullptr, &scale);
    EXPECT_LE(cv::norm(ours, theirs, cv::NORM_INF), 1e-4 * scale) << side;
    cv::Point a, b;
    cv::minMaxLoc(ours, nullptr, nullptr, &a);
    cv::minMaxLoc(theirs, nullptr, nullptr, &b);
    EXPECT_EQ(a, b);
  }
}

TEST(SeamCut, TheSeamRunsWhereOldAndNewAgree) {
  // A 16 x 16 patch whose left 10 columns overlap old texture. Old and new agree only in
  // columns 5 and 6: the cheapest cut runs between them, leaving columns 0-5 old.
  const int p = 16;
  cv::Mat3b old(p + 2, p + 2, cv::Vec3b(0, 0, 0));
  // Beyond the patch: old texture on the left, nothing above and below (the canvas's edge).
  cv::Mat1b state(p + 2, p + 2, SeamCut::kOutside);
  state(cv::Rect(1, 1, p, p)).setTo(SeamCut::kEmpty);
  state(cv::Rect(0, 1, 11, p)).setTo(SeamCut::kFilled);
  cv::Mat3b patch(p, p, cv::Vec3b(200, 200, 200));
  old(cv::Rect(0, 0, 11, p + 2)).setTo(cv::Vec3b(10, 10, 10));
  old(cv::Rect(6, 1, 2, p)).setTo(cv::Vec3b(200, 200, 200));  // window columns 6-7 = patch 5-6
  cv::Mat1b take;
  SeamCut cut;
  ASSERT_TRUE(cut.cut(old, state, patch, take).ok());
  for (int y = 0; y < p; ++y) {
    for (int x = 0; x < p; ++x) {
      const bool expected = x >= 6;
      ASSERT_EQ(take(y, x) == 255, expected) << "at " << x << "," << y;
    }
  }
  EXPECT_FALSE(cut.cut(old, state(cv::Rect(0, 0, 4, 4)), patch, take).ok());
}

class SwatchEngineTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "retexture_swatch_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_";
    swatch_ = SwatchKinds::pebbles(64, 3);
    cv::imwrite(dir_ + "swatch.png", swatch_);
    cv::imwrite(dir_ + "green.png", cv::Mat3b(64, 64, cv::Vec3b(40, 200, 90)));
    cv::imwrite(dir_ + "tiny.png", cv::Mat3b(8, 8, cv::Vec3b(40, 200, 90)));
    cv::RNG rng(7);
    background_.create(240, 320);
    rng.fill(background_, cv::RNG::UNIFORM, 0, 255);
    cv::GaussianBlur(background_, background_, cv::Size(0, 0), 1.5);
    square_ = SwatchKinds::noise(120, 4);
    cv::Mat1b mask(240, 320, uchar(0));
    mask(cv::Rect(squareAt(0), square_.size())).setTo(255);
    cv::imwrite(dir_ + "mask.png", mask);
    config_.textureSwatchPath = dir_ + "swatch.png";
    config_.regionSource = RegionSource::Mask;
    config_.regionMaskPath = dir_ + "mask.png";
    config_.shadingWeight = 1.0;  // the texture's own colours
    config_.visibility = false;
  }

  static cv::Point squareAt(int frame) { return {60 + 2 * frame, 50 + frame}; }
  cv::Mat3b frame(int index) const {
    cv::Mat3b f = background_.clone();
    square_.copyTo(f(cv::Rect(squareAt(index), square_.size())));
    return f;
  }
  static FrameView view(cv::Mat3b& bgr) { return bgrView(bgr); }
  // The region's inside (4 px margin) after processing frame `index` with e.
  cv::Mat3b inside(Engine& e, int index, FrameStats* stats = nullptr) const {
    cv::Mat3b f = frame(index);
    FrameView v = view(f);
    const FrameStats s = e.process(v);
    if (stats) *stats = s;
    const cv::Point at = squareAt(index);
    return f(cv::Rect(at.x + 4, at.y + 4, square_.cols - 8, square_.rows - 8)).clone();
  }

  std::string dir_;
  cv::Mat3b swatch_, background_, square_;
  EngineConfig config_;
};

TEST_F(SwatchEngineTest, ConfigSwatchAndTextureAreExclusive) {
  EngineConfig c = config_;
  EXPECT_TRUE(c.check().ok()) << c.check().message();
  c.texturePath = dir_ + "green.png";
  EXPECT_NE(c.check().message().find("exclusive"), std::string::npos);
  c.texturePath.clear();
  c.textureSwatchPath.clear();
  EXPECT_NE(c.check().message().find("texture-swatch"), std::string::npos);
  c = config_;
  c.swatchMaxSize = 64;
  EXPECT_NE(c.check().message().find("swatch-max-size"), std::string::npos);
  c = config_;
  c.textureSwatchPath = dir_ + "tiny.png";
  Engine tiny(c);
  EXPECT_FALSE(tiny.valid());
  EXPECT_NE(tiny.error().message().find("at least 16"), std::string::npos);
}

TEST_F(SwatchEngineTest, KeyFrameShowsTheSynthesizedTextureDeterministically) {
  Engine a(config_), b(config_);
  ASSERT_TRUE(a.valid()) << a.error().message();
  FrameStats s;
  const cv::Mat3b ia = inside(a, 0, &s), ib = inside(b, 0);
  ASSERT_EQ(s.event, FrameEvent::Initialised) << s.message;
  EXPECT_GT(s.us.synthesis, 0);
  EXPECT_EQ(cv::norm(ia, ib, cv::NORM_INF), 0.0) << "same seed, same output";
  // The region shows the swatch's colours, not the frame's.
  const cv::Scalar m = cv::mean(ia), w = cv::mean(swatch_);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(m[c], w[c], 20.0);
  EngineConfig other = config_;
  other.swatchSeed = 2;
  Engine c(other);
  const cv::Mat3b ic = inside(c, 0);
  EXPECT_GT(cv::norm(ia, ic, cv::NORM_L1) / ia.total(), 10.0) << "another seed, other patches";
}

TEST_F(SwatchEngineTest, TextureChangesWhileTrackingKeepTracking) {
  Engine e(config_);
  FrameStats s;
  const cv::Mat3b first = inside(e, 0, &s);
  ASSERT_EQ(s.event, FrameEvent::Initialised) << s.message;
  // To an image texture: tracking goes on, the region turns green.
  EngineConfig c = config_;
  c.textureSwatchPath.clear();
  c.texturePath = dir_ + "green.png";
  ASSERT_TRUE(e.update(c).ok());
  const cv::Mat3b green = inside(e, 1, &s);
  EXPECT_EQ(s.event, FrameEvent::None) << s.message;
  EXPECT_EQ(s.state, EngineState::Tracking);
  EXPECT_NEAR(cv::mean(green)[1], 200.0, 3.0);
  // Back to the swatch, another seed: synthesized at once for the live map.
  c = config_;
  c.swatchSeed = 9;
  ASSERT_TRUE(e.update(c).ok());
  const cv::Mat3b again = inside(e, 2, &s);
  EXPECT_EQ(s.event, FrameEvent::None) << s.message;
  EXPECT_NEAR(cv::mean(again)[1], cv::mean(swatch_)[1], 12.0);
  // A missing swatch is refused and the running texture stays.
  c.textureSwatchPath = dir_ + "missing.png";
  EXPECT_EQ(e.update(c).code(), StatusCode::NotFound);
  EXPECT_EQ(inside(e, 3, &s).size(), again.size());
  EXPECT_EQ(s.state, EngineState::Tracking);
}

}  // namespace
}  // namespace retexture
