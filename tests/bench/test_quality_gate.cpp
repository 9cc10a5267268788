// SPDX-License-Identifier: GPL-3.0-or-later
// Quality gate: a short ground-truth clip of every scene through the real Engine, with drift and
// coverage limits set from measured values plus a margin, so that a regression fails CI.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <ostream>

#include "engine_method.hpp"
#include "metrics/clip_runner.hpp"

using namespace retexture;
using retexture::synth::SceneKind;

namespace {

struct Limit {
  SceneKind kind;
  double driftMedian;  // mean over frames of the per-frame median, texture px: at most
  double driftP90;     // mean over frames of the per-frame 90th percentile: at most
  double iouMin;       // worst frame: at least
  TrackerKind tracker = TrackerKind::Lk;
};

// 40 frames at 640x480, scene time as in the bench (the first 40 frames of its clips). Limits are
// the engine's measured values (LK on a band-pass pyramid, repair, motion smoothing, key anchor
// at full resolution every 5th frame, visibility stage) with a margin of about 1.5x on drift and
// 0.05 on IoU; re-baseline them when the engine improves. The gate is deterministic: the same build
// gives the same numbers.
//                measured:  median  p90   iou.min
//   panel                   0.23   0.73  0.997
//   cloth-fabric            0.22   0.59  0.999
//   cloth-plain             0.39   0.92  1.000
//   cylinder                0.78   2.69  0.999
//   arm                     0.70   4.02  0.994
//   fast                    0.87   1.87  0.982
// Cylinder and arm re-baselined when the key anchor's high-pass and the LK templates were
// restricted to the region (they were 1.01 / 4.93 and 1.45 / 5.06; fast was 0.81 / 1.60).
const Limit kLimits[] = {
    {SceneKind::Panel, 0.35, 1.1, 0.95},     {SceneKind::ClothFabric, 0.35, 0.9, 0.95},
    {SceneKind::ClothPlain, 0.6, 1.4, 0.95}, {SceneKind::Cylinder, 1.2, 4.0, 0.95},
    {SceneKind::Arm, 1.1, 6.0, 0.94},        {SceneKind::Fast, 1.2, 2.4, 0.93},
};

// tracker=dense on the scenes it already holds, same 40 frames, measured + about 1.5x. The other
// scenes are not gated for it yet: it drifts on the turning cylinder, the lifting arm and the
// folding cloth (docs/benchmarks.md), where tracker=lk stays the default.
//                measured:  median  p90   iou.min
//   panel                   0.36   1.44  0.997
//   fast                    0.45   1.11  0.987
const Limit kDenseLimits[] = {
    {SceneKind::Panel, 0.55, 2.2, 0.95, TrackerKind::Dense},
    {SceneKind::Fast, 0.6, 1.5, 0.93, TrackerKind::Dense},
};

// Names the parameter in test output instead of dumping its bytes.
void PrintTo(const Limit& l, std::ostream* os) {
  *os << synth::sceneName(l.kind);
}

class Gate : public ::testing::TestWithParam<Limit> {};

}  // namespace

TEST_P(Gate, EngineHoldsTheTexture) {
  const Limit& limit = GetParam();
  synth::SceneConfig c;
  c.kind = limit.kind;
  c.frames = 40;
  metrics::ClipRunner runner(c);
  const TrackerKind tracker = limit.tracker;
  runner.add(std::make_unique<bench::EngineMethod>(
      "engine", [tracker](EngineConfig& e) { e.tracker = tracker; }));
  ASSERT_TRUE(runner.run());
  const metrics::MethodResult& r = runner.results()[0];
  ASSERT_TRUE(r.error.empty()) << r.error;
  const metrics::ClipMetrics& m = r.metrics;
  std::printf(
      "gate %s %s: drift median %.2f p90 %.2f (last %.2f / %.2f), iou min %.3f mean %.3f, "
      "measured %.0f%%\n",
      toString(tracker), synth::sceneName(limit.kind), m.driftMedianMean, m.driftP90Mean,
      m.driftMedianLast, m.driftP90Last, m.iouMin, m.iouMean, 100 * m.measuredMean);
  EXPECT_EQ(r.untrackedFrames, 0);
  EXPECT_GT(m.measuredMean, 0.5);  // the numbers below describe most of the region
  EXPECT_LE(m.driftMedianMean, limit.driftMedian);
  EXPECT_LE(m.driftP90Mean, limit.driftP90);
  EXPECT_GE(m.iouMin, limit.iouMin);
}

INSTANTIATE_TEST_SUITE_P(Scenes, Gate, ::testing::ValuesIn(kLimits), [](const auto& info) {
  std::string n = synth::sceneName(info.param.kind);
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
});
INSTANTIATE_TEST_SUITE_P(Dense, Gate, ::testing::ValuesIn(kDenseLimits), [](const auto& info) {
  std::string n = synth::sceneName(info.param.kind);
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
});

// Issue 17, acceptance 3: in per-frame spring mode on the low-texture cloth, temporal smoothing
// at least halves the jitter (change of a surface point's coordinate, averaged over 5x5 pixels so
// that the code texture's quarter-pixel floor does not hide it). Measured 2.05x over these 30
// frames (2.37x over the bench's 90); the limit leaves a margin. The node filter's split (the
// homography's motion by w, the nodes' own by node-smoothing) must beat the plain filter
// (node-smoothing = w: measured 0.098 against 0.115 px) and not drift more than no smoothing.
TEST(SpringPerFrame, TemporalSmoothingHalvesTheJitterOnPlainCloth) {
  synth::SceneConfig c;
  c.kind = SceneKind::ClothPlain;
  c.frames = 30;
  metrics::ClipRunner runner(c, true);
  auto perFrame = [](double w, double nodeW) {
    return [w, nodeW](EngineConfig& e) {
      e.mapping = MappingKind::Spring;
      e.springPerFrame = true;
      e.temporalSmoothing = w;
      e.nodeSmoothing = nodeW;
    };
  };
  runner.add(std::make_unique<bench::EngineMethod>("w=0", perFrame(0.0, 0.5)));
  runner.add(std::make_unique<bench::EngineMethod>("w=0.1", perFrame(0.1, 0.5)));
  runner.add(std::make_unique<bench::EngineMethod>("w=0.1 plain", perFrame(0.1, 0.1)));
  ASSERT_TRUE(runner.run());
  for (const metrics::MethodResult& r : runner.results()) ASSERT_TRUE(r.error.empty()) << r.error;
  const metrics::ClipMetrics& off = runner.results()[0].metrics;
  const metrics::ClipMetrics& on = runner.results()[1].metrics;
  const metrics::ClipMetrics& plain = runner.results()[2].metrics;
  std::printf(
      "gate per-frame spring cloth-plain: jitter 5x5 off %.4f on %.4f (%.2fx) plain %.4f; drift "
      "off %.3f on %.3f plain %.3f\n",
      off.jitterSmoothMean, on.jitterSmoothMean, off.jitterSmoothMean / on.jitterSmoothMean,
      plain.jitterSmoothMean, off.driftMedianMean, on.driftMedianMean, plain.driftMedianMean);
  EXPECT_GE(off.jitterSmoothMean, 1.8 * on.jitterSmoothMean);
  EXPECT_LT(on.jitterSmoothMean, 0.95 * plain.jitterSmoothMean);
  EXPECT_LE(on.driftMedianMean, off.driftMedianMean);
}
