// SPDX-License-Identifier: GPL-3.0-or-later
// SceneConfig: which ground-truth clip to render, at what size, length, seed and noise.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace retexture::synth {

enum class SceneKind { Panel, ClothFabric, ClothPlain, Cylinder, Arm, Fast };

struct SceneConfig {
  SceneKind kind = SceneKind::Panel;
  int width = 640;
  int height = 480;
  int frames = 90;
  uint64_t seed = 1;
  double noiseSigma = -1.0;  // sensor noise in 8-bit levels; < 0 = the scene's default
  int supersample = 3;       // odd: the centre sub-sample carries the ground truth exactly
  double speed = 1.0;        // scene time advances `speed` frames per frame
  int blurSamples = 0;       // sub-frame renders averaged per frame; 0 = the scene's default
  double panelTilt = 0.0;    // panel scenes: extra turn about the vertical axis, degrees

  // Image px per base px: scenes are laid out for 640x480 and scaled to fit the frame.
  double scale() const;
  double effectiveNoise() const;
  int effectiveBlurSamples() const;
};

const char* sceneName(SceneKind kind);
bool parseScene(const std::string& name, SceneKind& kind);
std::vector<SceneKind> allScenes();
// Scenes whose surface moves enough that a static paste must drift (all of them).
bool sceneMoves(SceneKind kind);

}  // namespace retexture::synth
