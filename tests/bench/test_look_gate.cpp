// SPDX-License-Identifier: GPL-3.0-or-later
// Look gate (issue 20): shading, outline coverage and shimmer of the real Engine against the
// generator's shade and fractional coverage, at the acceptance limits.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "look_meter.hpp"

using namespace retexture;
using namespace retexture::bench;
using retexture::synth::SceneKind;

namespace {

constexpr int kFrames = 12;

// Each scene's clip, rendered once for all the tests of this binary.
const std::vector<synth::ClipFrame>& clip(SceneKind kind, bool still = false) {
  static std::map<std::pair<int, bool>, std::vector<synth::ClipFrame>> cache;
  auto& frames = cache[{static_cast<int>(kind), still}];
  if (frames.empty()) {
    synth::SceneConfig c;
    c.kind = kind;
    c.frames = kFrames;
    if (still) c.speed = 0.0, c.panelTilt = 60.0;
    EXPECT_TRUE(LookMeter::render(c, frames));
  }
  return frames;
}

class LookScene : public ::testing::TestWithParam<SceneKind> {};

}  // namespace

// Acceptance 1: median relative error of output / texture luma against the true shade <= 5 % for
// shading=ratio at weight 0; eq. 10-12 is measured beside it (it transfers no shade as a ratio).
TEST_P(LookScene, RatioShadingFollowsTheTrueShade) {
  const auto& frames = clip(GetParam());
  const ShadingResult ratio = LookMeter::shading(frames, ShadingModel::Ratio);
  const ShadingResult guo = LookMeter::shading(frames, ShadingModel::Guo);
  std::printf("%s: shading error ratio %.4f (gain %.3f, %ld px), guo %.4f (gain %.3f)\n",
              synth::sceneName(GetParam()), ratio.medianError, ratio.gain, ratio.pixels,
              guo.medianError, guo.gain);
  ASSERT_GT(ratio.pixels, 1000);
  EXPECT_LE(ratio.medianError, 0.05);
  EXPECT_LT(ratio.medianError, guo.medianError);
}

// Acceptance 2: outline coverage MAE <= 0.15 on the key frame and tracked frames, visibility on
// and off. Measured (12 frames): key 0.007-0.056; tracked with visibility 0.056-0.069, without it
// (the outline matte) 0.009-0.015, and 0.107 on the turning cylinder, whose limbs LK lets slide
// 1-2 px a frame (0.36 without the matte).
TEST_P(LookScene, OutlineCoverageIsFractional) {
  const auto& frames = clip(GetParam());
  for (const bool visibility : {true, false}) {
    const OutlineResult r = LookMeter::outline(frames, visibility);
    std::printf("%s visibility=%d: outline MAE key %.3f tracked %.3f (binary: %.3f, %.3f)\n",
                synth::sceneName(GetParam()), visibility, r.keyMae, r.trackedMae, r.keyBinaryMae,
                r.trackedBinaryMae);
    ASSERT_GE(r.keyMae, 0.0);
    ASSERT_GE(r.trackedMae, 0.0);
    EXPECT_LE(r.keyMae, 0.15);
    EXPECT_LE(r.trackedMae, 0.15);
  }
}

// Without visibility, the outline matte draws the outline where the colours either side of it
// change, not where the mesh put it: on the plain cloth and the turning cylinder, whose outline LK
// lets slide, the tracked outline error falls (12 frames: cloth-plain 0.149 -> 0.011, cylinder
// 0.360 -> 0.107).
TEST(LookOutlineMatte, DrawsTheEdgeTheMeshMissed) {
  for (const SceneKind kind : {SceneKind::ClothPlain, SceneKind::Cylinder}) {
    const auto& frames = clip(kind);
    const OutlineResult off =
        LookMeter::outline(frames, false, [](EngineConfig& c) { c.outlineMatte = false; });
    const OutlineResult on = LookMeter::outline(frames, false);
    std::printf("%s visibility=0: tracked outline MAE %.3f, with the outline matte %.3f\n",
                synth::sceneName(kind), off.trackedMae, on.trackedMae);
    ASSERT_GE(on.trackedMae, 0.0);
    EXPECT_LT(on.trackedMae, 0.4 * off.trackedMae);
  }
}

// Over 30 frames LK drags the turning cylinder's limb nodes beyond the matte's reach (0.202);
// outline-pull keeps them on the colour edge the matte found (0.103).
TEST(LookOutlinePull, KeepsTheTurningCylindersOutlineOver30Frames) {
  synth::SceneConfig c;
  c.kind = SceneKind::Cylinder;
  c.frames = 30;
  std::vector<synth::ClipFrame> frames;
  ASSERT_TRUE(LookMeter::render(c, frames));
  const OutlineResult matte = LookMeter::outline(frames, false);
  const OutlineResult pull =
      LookMeter::outline(frames, false, [](EngineConfig& e) { e.outlinePull = true; });
  std::printf(
      "cylinder, 30 frames, visibility=0: tracked outline MAE %.3f, with outline-pull %.3f\n",
      matte.trackedMae, pull.trackedMae);
  ASSERT_GE(pull.trackedMae, 0.0);
  EXPECT_LE(pull.trackedMae, 0.15);
  EXPECT_LT(pull.trackedMae, 0.7 * matte.trackedMae);
}

// outline-snap keeps the outline nodes themselves on the key frame's edge (the matte off, to see
// the snap's own effect; 12 frames: cloth-plain 0.149 -> 0.104, cylinder 0.360 -> 0.178).
TEST(LookOutlineSnap, KeepsTheOutlineWithoutVisibility) {
  for (const SceneKind kind : {SceneKind::ClothPlain, SceneKind::Cylinder}) {
    const auto& frames = clip(kind);
    const OutlineResult off =
        LookMeter::outline(frames, false, [](EngineConfig& c) { c.outlineMatte = false; });
    const OutlineResult on = LookMeter::outline(frames, false, [](EngineConfig& c) {
      c.outlineMatte = false;
      c.outlineSnap = true;
    });
    std::printf("%s visibility=0: tracked outline MAE %.3f, with outline-snap %.3f\n",
                synth::sceneName(kind), off.trackedMae, on.trackedMae);
    ASSERT_GE(on.trackedMae, 0.0);
    EXPECT_LT(on.trackedMae, 0.8 * off.trackedMae);
    EXPECT_LE(on.trackedMae, kind == SceneKind::Cylinder ? 0.2 : 0.12);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, LookScene,
                         ::testing::Values(SceneKind::Panel, SceneKind::ClothFabric,
                                           SceneKind::ClothPlain, SceneKind::Cylinder),
                         [](const auto& info) {
                           std::string n = synth::sceneName(info.param);
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

// Acceptance 3: a still 60-degree panel, fine checker at texture-scale 2: the output's temporal
// std inside the region at most 1.5x the input's; bilinear sampling is measured beside it.
TEST(LookShimmer, TrilinearDoesNotShimmer) {
  const auto& frames = clip(SceneKind::Panel, true);
  const ShimmerResult tri = LookMeter::shimmer(frames, TextureFilter::Trilinear, 2.0);
  const ShimmerResult bil = LookMeter::shimmer(frames, TextureFilter::Bilinear, 2.0);
  std::printf("shimmer: input %.3f, trilinear %.3f, bilinear %.3f levels\n", tri.inputStd,
              tri.outputStd, bil.outputStd);
  ASSERT_GT(tri.inputStd, 0.0);
  EXPECT_LE(tri.outputStd, 1.5 * tri.inputStd);
  EXPECT_GT(bil.outputStd, tri.outputStd);
}
