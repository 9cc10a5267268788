// SPDX-License-Identifier: GPL-3.0-or-later
// No output frame contains a flipped triangle (issue 5, acceptance 1): every scene's clip through
// the real Engine, with stabilisation on, checked frame by frame; plain LK shows the check bites.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "engine_method.hpp"
#include "metrics/clip_runner.hpp"

using namespace retexture;
using retexture::synth::SceneKind;

namespace {

// The engine as the bench runs it, keeping each frame's stats.
class FlipRecorder : public metrics::RetextureMethod {
 public:
  explicit FlipRecorder(bool stabilize)
      : engine_(stabilize ? "engine" : "no-stabilize",
                [stabilize](EngineConfig& c) { c.stabilize = stabilize; }) {}
  std::string name() const override { return engine_.name(); }
  Status start(const metrics::MethodContext& context) override { return engine_.start(context); }
  Status process(const synth::ClipFrame& frame, cv::Mat3b& coarse, cv::Mat3b& fine,
                 FrameStats& stats) override {
    const Status st = engine_.process(frame, coarse, fine, stats);
    frames.push_back(stats);
    return st;
  }
  std::vector<FrameStats> frames;

 private:
  bench::EngineMethod engine_;
};

// Runs `kind` for 40 frames at 640x480 (the gate's clips) and returns the engine's stats.
std::vector<FrameStats> run(SceneKind kind, bool stabilize) {
  synth::SceneConfig c;
  c.kind = kind;
  c.frames = 40;
  metrics::ClipRunner runner(c, false);  // no drift measurement: only the engine's own stats
  auto recorder = std::make_unique<FlipRecorder>(stabilize);
  FlipRecorder* r = recorder.get();
  runner.add(std::move(recorder));
  EXPECT_TRUE(runner.run());
  EXPECT_TRUE(runner.results()[0].error.empty()) << runner.results()[0].error;
  return r->frames;
}

class NoFlips : public ::testing::TestWithParam<SceneKind> {};

}  // namespace

TEST_P(NoFlips, StabilisedMeshNeverFolds) {
  const std::vector<FrameStats> frames = run(GetParam(), true);
  ASSERT_EQ(frames.size(), 40u);
  for (size_t i = 0; i < frames.size(); ++i) {
    // A frame that is not tracked draws no mesh: it would pass trivially, so it must not happen.
    EXPECT_EQ(frames[i].state, EngineState::Tracking) << "frame " << i;
    EXPECT_GT(frames[i].nodes, 0) << "frame " << i;
    EXPECT_EQ(frames[i].flippedTriangles, 0) << "frame " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, NoFlips,
                         ::testing::Values(SceneKind::Panel, SceneKind::ClothFabric,
                                           SceneKind::ClothPlain, SceneKind::Cylinder,
                                           SceneKind::Arm, SceneKind::Fast),
                         [](const auto& info) {
                           std::string n = synth::sceneName(info.param);
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

// The count the test above reads is live: plain LK (stabilize=false) folds the nearly textureless
// cloth's mesh on most frames (38 of 40 when this was written).
TEST(NoFlipsCheck, PlainTrackingFoldsTextureless) {
  const std::vector<FrameStats> frames = run(SceneKind::ClothPlain, false);
  ASSERT_EQ(frames.size(), 40u);
  int folded = 0;
  for (const FrameStats& s : frames)
    folded += s.state == EngineState::Tracking && s.flippedTriangles > 0;
  EXPECT_GE(folded, 10);
}
