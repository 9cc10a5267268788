// SPDX-License-Identifier: GPL-3.0-or-later
// Hard-scene gate: the camera-like scenes (fast satin, a hand crossing, a turn away and back, an
// exposure ramp, H.264, a look-alike neighbour) through the real Engine. The limits are what the
// engine of the dense-tracking issue's start measures plus a margin, so CI stays green while they
// record where it stands; tighten them as the dense tracker and the new visibility stage land.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <ostream>

#include "engine_method.hpp"
#include "metrics/clip_runner.hpp"

using namespace retexture;
using retexture::synth::SceneKind;

namespace {

constexpr double kUnchecked = -1;

struct HardLimit {
  SceneKind kind;
  int frames;             // enough for the scene's event (the hand must leave, the turn return)
  double driftMedian;     // mean over frames of the per-frame median, texture px: at most
  double driftP90;        // mean over frames of the per-frame 90th percentile: at most
  double iouMin;          // worst frame: at least
  double occluderMean;    // occluder pixels textured, mean over the occluded frames: at most
  double returnedMedian;  // mean over frames of the returning surface's median drift: at most
  int untracked;          // frames whose state was not Tracking: at most
};

// Measured at 640x480 without supersampling (the truth is exact either way; it keeps the gate
// quick), default engine config, at 754935c + these scenes. Limits: about 1.5x on drift, 0.05 on
// IoU and occluder share; kUnchecked where the engine measures nothing a limit could hold (satin
// loses the surface, so its worst IoU is 0).
//                frames  median  p90     iou.min  occl.mean  ret.med  untracked
//   satin          30     7.63   15.01   0.000    -          -        6
//   hand           80    68.80  104.92   0.625    95.9 %     126.8    0   (after the look merge)
//   turn-back     120    21.02   95.07   0.999    -           92.8    0
//   exposure       70     0.26    0.56   0.992    -          -        0
//   h264           30     0.48    1.10   0.998    -          -        0
//   lookalike      70     0.54    3.15   0.639    38.1 %       7.9    0
// The hand drags the mesh off the garment, the turned-away surface comes back with extrapolated
// coordinates and the look-alike table gets textured: what the dense-tracking and visibility
// issues are to fix (their targets: drift median <= 1.5 px, p90 <= 5, occluder < 1 %).
// Hidden, not deleted (issue 15, key-frame mesh kept, appended mesh still goes; 2d40c34):
// turn-back 8.57 / 22.44, iou 0.996, ret.med 25.4; hand 82.0 / 106.4, iou 0.541, occl 74 %;
// lookalike 0.56 / 3.87, iou 0.565, occl 72 %, ret.med 9.9. Turn-back and hand limits are set
// from these; lookalike's from the worst of the merges (occl 87.6 %): its table rises in front of
// the shirt, an occluder of the shirt's colour that the global colour model cannot tell from it
// and that the key frame's local windows never saw.
// Turn-half (the cylinder turns 178 degrees one way; added 2026-12-25 at c471829): drift 23.13 /
// 37.98, iou 1.000, ret.med 29.8 (58 frames). Its drift about doubled with hidden-not-deleted
// (6472c2d; the clip tool's bench: 14.3 -> 23.5 px, docs/retexture-clip.md) while no gate ran it.
const HardLimit kLimits[] = {
    {SceneKind::Satin, 30, 11.5, 22.5, kUnchecked, kUnchecked, kUnchecked, 9},
    {SceneKind::Hand, 80, 131, 175, 0.49, 0.9, 250, 0},
    {SceneKind::TurnBack, 120, 13, 34, 0.95, kUnchecked, 38, 0},
    {SceneKind::Exposure, 70, 0.4, 0.85, 0.94, kUnchecked, kUnchecked, 0},
    {SceneKind::H264, 30, 0.72, 1.65, 0.95, kUnchecked, kUnchecked, 0},
    {SceneKind::Lookalike, 70, 0.86, 5.9, 0.50, 0.95, 13, 0},
    {SceneKind::TurnHalf, 90, 35, 57, 0.95, kUnchecked, 45, 0},
};

void PrintTo(const HardLimit& l, std::ostream* os) {
  *os << synth::sceneName(l.kind);
}

class HardGate : public ::testing::TestWithParam<HardLimit> {};

}  // namespace

TEST_P(HardGate, EngineStaysWithinItsMeasuredLimits) {
  const HardLimit& limit = GetParam();
  synth::SceneConfig c;
  c.kind = limit.kind;
  c.frames = limit.frames;
  c.supersample = 1;
  metrics::ClipRunner runner(c);
  runner.add(std::make_unique<bench::EngineMethod>("engine"));
  ASSERT_TRUE(runner.run());
  const metrics::MethodResult& r = runner.results()[0];
  ASSERT_TRUE(r.error.empty()) << r.error;
  const metrics::ClipMetrics& m = r.metrics;
  std::printf(
      "hard gate %s: drift median %.2f p90 %.2f, iou min %.3f mean %.3f, measured %.0f%%, "
      "occluder textured max %.2f%% mean %.2f%% (%d frames), returned median %.2f p90 %.2f "
      "worst %.2f (%d frames), untracked %d\n",
      synth::sceneName(limit.kind), m.driftMedianMean, m.driftP90Mean, m.iouMin, m.iouMean,
      100 * m.measuredMean, 100 * m.occluderTexturedMax, 100 * m.occluderTexturedMean,
      m.occludedFrames, m.returnedMedianMean, m.returnedP90Mean, m.returnedMedianMax,
      m.returnedFrames, r.untrackedFrames);
  EXPECT_LE(r.untrackedFrames, limit.untracked);
  EXPECT_GT(m.measuredMean, 0.2);  // the numbers describe a good part of the region
  EXPECT_LE(m.driftMedianMean, limit.driftMedian);
  EXPECT_LE(m.driftP90Mean, limit.driftP90);
  if (limit.iouMin != kUnchecked) {
    EXPECT_GE(m.iouMin, limit.iouMin);
  }
  if (limit.occluderMean != kUnchecked) {
    ASSERT_GT(m.occludedFrames, 0);  // the scene's occluder was there to be measured
    EXPECT_LE(m.occluderTexturedMean, limit.occluderMean);
  }
  if (limit.returnedMedian != kUnchecked) {
    ASSERT_GT(m.returnedFrames, 0);
    EXPECT_LE(m.returnedMedianMean, limit.returnedMedian);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, HardGate, ::testing::ValuesIn(kLimits), [](const auto& info) {
  std::string n = synth::sceneName(info.param.kind);
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
});
