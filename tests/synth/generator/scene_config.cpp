// SPDX-License-Identifier: GPL-3.0-or-later
// SceneConfig: scene names, defaults and the layout scale.
#include "generator/scene_config.hpp"

#include <algorithm>

namespace retexture::synth {

namespace {
struct SceneInfo {
  SceneKind kind;
  const char* name;
  double noise;
  int blur;
  bool hard;
  int frames;
  bool shape = false;  // distortion rows only (shapeScenes())
  bool listed = true;  // in allScenes() or hardScenes() (shape scenes are in neither)
};
// Noise defaults: the nearly textureless cloth has sigma 2 as specified; the rest a mild sensor.
constexpr SceneInfo kScenes[] = {
    {SceneKind::Panel, "panel", 1.0, 1, false, 90},
    {SceneKind::ClothFabric, "cloth-fabric", 1.0, 1, false, 90},
    {SceneKind::ClothPlain, "cloth-plain", 2.0, 1, false, 90},
    {SceneKind::Cylinder, "cylinder", 1.5, 1, false, 90},
    {SceneKind::Arm, "arm", 1.0, 1, false, 90},
    {SceneKind::Fast, "fast", 1.0, 7, false, 90},
    // Hard scenes: webcam noise (sigma 2-2.5) and some blur on everything that moves.
    {SceneKind::Satin, "satin", 2.0, 7, true, 90},
    {SceneKind::Hand, "hand", 2.0, 3, true, 90},
    {SceneKind::TurnBack, "turn-back", 2.0, 3, true, 120},
    {SceneKind::Exposure, "exposure", 2.0, 3, true, 90},
    {SceneKind::H264, "h264", 1.0, 1, true, 90},
    {SceneKind::Lookalike, "lookalike", 2.0, 3, true, 90},
    {SceneKind::Sphere, "sphere", 1.5, 1, false, 90, true, false},
    {SceneKind::TurnHalf, "turn-half", 1.5, 1, false, 90, false, false},
};
const SceneInfo& info(SceneKind kind) {
  for (const auto& s : kScenes)
    if (s.kind == kind) return s;
  return kScenes[0];
}
}  // namespace

double SceneConfig::scale() const {
  return std::min(width / 640.0, height / 480.0);
}
double SceneConfig::effectiveNoise() const {
  return noiseSigma >= 0 ? noiseSigma : info(kind).noise;
}
int SceneConfig::effectiveBlurSamples() const {
  return blurSamples > 0 ? blurSamples : info(kind).blur;
}

const char* sceneName(SceneKind kind) {
  return info(kind).name;
}

bool parseScene(const std::string& name, SceneKind& kind) {
  for (const auto& s : kScenes) {
    if (name == s.name) {
      kind = s.kind;
      return true;
    }
  }
  return false;
}

std::vector<SceneKind> allScenes() {
  std::vector<SceneKind> out;
  for (const auto& s : kScenes)
    if (s.listed && !s.hard) out.push_back(s.kind);
  return out;
}

std::vector<SceneKind> shapeScenes() {
  std::vector<SceneKind> out;
  for (const auto& s : kScenes)
    if (s.shape) out.push_back(s.kind);
  return out;
}

std::vector<SceneKind> hardScenes() {
  std::vector<SceneKind> out;
  for (const auto& s : kScenes)
    if (s.listed && s.hard) out.push_back(s.kind);
  return out;
}

int sceneFrames(SceneKind kind) {
  return info(kind).frames;
}

bool sceneMoves(SceneKind) {
  return true;
}

}  // namespace retexture::synth
