// SPDX-License-Identifier: GPL-3.0-or-later
// SceneConfig: which ground-truth clip to render, at what size, length, seed and noise.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace retexture::synth {

// The first six are the bench's default list; the rest are the harder, camera-like scenes
// (hardScenes()): fast satin with a sheen, a hand crossing, a turn away and back, an exposure
// ramp, H.264 at webcam bitrate and a look-alike neighbour.
enum class SceneKind {
  Panel,
  ClothFabric,
  ClothPlain,
  Cylinder,
  Arm,
  Fast,
  Satin,
  Hand,
  TurnBack,
  Exposure,
  H264,
  Lookalike,
  Sphere,   // shape scenes (shapeScenes()): a sphere patch, for the mapping's distortion
  TurnHalf  // the cylinder turning 178 degrees (the clip retexturer's extra key frames)
};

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
// The bench's default list (its rows and the gate limits are fixed to these six).
std::vector<SceneKind> allScenes();
// The harder scenes of the dense-tracking and visibility issues, listed separately. Neither list
// holds turn-half, which only the clip retexturer's bench and gate use.
std::vector<SceneKind> hardScenes();
// Scenes only for the mapping's distortion rows (the sphere), in neither list above.
std::vector<SceneKind> shapeScenes();
// Frames of the scene's clip as designed (90; the turn away and back takes 120).
int sceneFrames(SceneKind kind);
// Scenes whose surface moves enough that a static paste must drift (all of them).
bool sceneMoves(SceneKind kind);

}  // namespace retexture::synth
