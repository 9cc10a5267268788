// SPDX-License-Identifier: GPL-3.0-or-later
// Quality gate of tracker=dense: the scenes it already holds, so that a regression fails CI.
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
};

// 40 frames at 640x480 as in test_quality_gate.cpp; limits are the measured values with a margin
// of about 1.5x. The other scenes are not gated yet: the dense tracker drifts on the turning
// cylinder, the lifting arm and the folding cloth (docs/benchmarks.md), where tracker=lk stays
// the default.
//                measured:  median  p90   iou.min
//   panel                   0.36   1.44  0.997
//   fast                    0.45   1.11  0.987
const Limit kLimits[] = {
    {SceneKind::Panel, 0.55, 2.2, 0.95},
    {SceneKind::Fast, 0.6, 1.5, 0.93},
};

void PrintTo(const Limit& l, std::ostream* os) {
  *os << synth::sceneName(l.kind);
}

class DenseGate : public ::testing::TestWithParam<Limit> {};

}  // namespace

TEST_P(DenseGate, DenseTrackerHoldsTheTexture) {
  const Limit& limit = GetParam();
  synth::SceneConfig c;
  c.kind = limit.kind;
  c.frames = 40;
  metrics::ClipRunner runner(c);
  runner.add(std::make_unique<bench::EngineMethod>(
      "dense", [](EngineConfig& e) { e.tracker = TrackerKind::Dense; }));
  ASSERT_TRUE(runner.run());
  const metrics::MethodResult& r = runner.results()[0];
  ASSERT_TRUE(r.error.empty()) << r.error;
  const metrics::ClipMetrics& m = r.metrics;
  std::printf("dense gate %s: drift median %.2f p90 %.2f, iou min %.3f\n",
              synth::sceneName(limit.kind), m.driftMedianMean, m.driftP90Mean, m.iouMin);
  EXPECT_EQ(r.untrackedFrames, 0);
  EXPECT_LE(m.driftMedianMean, limit.driftMedian);
  EXPECT_LE(m.driftP90Mean, limit.driftP90);
  EXPECT_GE(m.iouMin, limit.iouMin);
}

INSTANTIATE_TEST_SUITE_P(Scenes, DenseGate, ::testing::ValuesIn(kLimits), [](const auto& info) {
  std::string n = synth::sceneName(info.param.kind);
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
});
