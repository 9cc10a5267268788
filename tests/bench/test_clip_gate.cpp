// SPDX-License-Identifier: GPL-3.0-or-later
// Clip gate (issue 18): the ClipRetexturer on rendered clips, with limits from the measured values
// plus a margin. The seam at a key frame in the middle, and the look-ahead smoothing against the
// live engine on the low-texture cloth.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "clip_scene_run.hpp"
#include "engine_method.hpp"
#include "metrics/clip_runner.hpp"
#include "metrics/perfect_tracker.hpp"

using namespace retexture;
using namespace retexture::bench;
using retexture::synth::SceneKind;

namespace {

ClipSceneResult runClip(SceneKind kind, uint64_t key, bool reversed = false) {
  ClipSceneOptions o;
  o.scene.kind = kind;
  o.scene.frames = 90;
  o.keyFrame = key;
  o.reversed = reversed;
  return ClipSceneRun(o).run();
}

}  // namespace

// Acceptance 1. Measured (panel, 640x480, key 45 of 90): drift median forward 0.18, backward
// 0.17 px; jitter mean 0.120, frame 44 0.107, frame 46 0.104.
TEST(ClipGate, KeyFrameInTheMiddleHasNoSeam) {
  const ClipSceneResult r = runClip(SceneKind::Panel, 45);
  ASSERT_TRUE(r.error.empty()) << r.error;
  std::printf(
      "clip gate seam panel: drift median fwd %.3f bwd %.3f, jitter mean %.3f, 44 %.3f, "
      "46 %.3f, iou min %.3f\n",
      r.forward.driftMedianMean, r.backward.driftMedianMean, r.jitterMean, r.jitterBefore,
      r.jitterAfter, r.iouMin);
  EXPECT_EQ(r.untrackedFrames, 0);
  EXPECT_LE(std::abs(r.backward.driftMedianMean - r.forward.driftMedianMean), 0.2);
  EXPECT_LE(r.forward.driftMedianMean, 0.35);  // and both halves hold the texture
  EXPECT_LE(r.jitterBefore, r.jitterMean);
  EXPECT_LE(r.jitterAfter, r.jitterMean);
  EXPECT_GE(r.iouMin, 0.95);
}

// Acceptance 1's premise on a scene whose halves move differently: the cylinder turns 32 degrees
// before frame 45 and 13 after it, so its backward half drifts more than its forward half
// (measured 0.86 against 0.41 px). Played backwards with the key frame on the same scene frame,
// each pass covers the other's motion: the backward pass must drift as the forward pass does over
// the same motion. Measured (640x480, key on scene frame 45, default smoothing): clip fwd 0.41,
// bwd 0.86; reversed fwd 0.80, bwd 0.41 px.
TEST(ClipGate, BackwardPassDriftsAsTheForwardPassOverTheSameMotion) {
  const ClipSceneResult clip = runClip(SceneKind::Cylinder, 45);
  const ClipSceneResult reversed = runClip(SceneKind::Cylinder, 44, true);
  ASSERT_TRUE(clip.error.empty()) << clip.error;
  ASSERT_TRUE(reversed.error.empty()) << reversed.error;
  std::printf(
      "clip gate seam control cylinder: clip drift median fwd %.3f bwd %.3f; reversed fwd %.3f "
      "bwd %.3f\n",
      clip.forward.driftMedianMean, clip.backward.driftMedianMean, reversed.forward.driftMedianMean,
      reversed.backward.driftMedianMean);
  EXPECT_EQ(clip.untrackedFrames + reversed.untrackedFrames, 0);
  EXPECT_LE(std::abs(clip.backward.driftMedianMean - reversed.forward.driftMedianMean), 0.1);
  EXPECT_LE(std::abs(clip.forward.driftMedianMean - reversed.backward.driftMedianMean), 0.1);
}

// Acceptance 2. Jitter is compared above the code's floor (the perfect tracker's, 0.105 px: the
// fine code's quantisation), which no method can go below. Measured (cloth-plain, 640x480, 90
// frames, key 0): live engine 0.176 (0.141 above the floor), drift median 0.48; the clip
// retexturer 0.120 (0.059 above the floor), drift 0.47.
TEST(ClipGate, SmoothingHalvesJitterOnThePlainCloth) {
  synth::SceneConfig s;
  s.kind = SceneKind::ClothPlain;
  s.frames = 90;
  metrics::ClipRunner live(s);
  live.add(std::make_unique<EngineMethod>("engine"));
  live.add(std::make_unique<metrics::PerfectTracker>());
  ASSERT_TRUE(live.run());
  ASSERT_TRUE(live.results()[0].error.empty()) << live.results()[0].error;
  const metrics::ClipMetrics& engine = live.results()[0].metrics;
  const double floor = live.results()[1].metrics.jitterMean;
  const ClipSceneResult r = runClip(SceneKind::ClothPlain, 0);
  ASSERT_TRUE(r.error.empty()) << r.error;
  const double liveExcess = excessJitter(engine.jitterMean, floor);
  const double clipExcess = excessJitter(r.jitterMean, floor);
  std::printf(
      "clip gate smoothing cloth-plain: floor %.3f, live jitter %.3f (%.3f above), drift "
      "%.3f; clip jitter %.3f (%.3f above), drift %.3f\n",
      floor, engine.jitterMean, liveExcess, engine.driftMedianMean, r.jitterMean, clipExcess,
      r.forward.driftMedianMean);
  EXPECT_LE(2.0 * clipExcess, liveExcess);
  EXPECT_LE(r.jitterMean, engine.jitterMean);
  EXPECT_LE(std::abs(r.forward.driftMedianMean - engine.driftMedianMean), 0.1);
}
