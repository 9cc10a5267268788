// SPDX-License-Identifier: GPL-3.0-or-later
// SceneCatalog: builds each scene's geometry, albedo and occluder colours from its config.
#pragma once

#include <memory>
#include <vector>

#include "generator/scene_config.hpp"
#include "generator/surface_model.hpp"

namespace retexture::synth {

struct SceneAssets {
  std::unique_ptr<SurfaceModel> model;
  cv::Mat3f albedo;                  // 1 texel per texture px, BGR in 0-1, sampled bilinearly
  std::vector<cv::Vec3f> occluders;  // colour of material k at index k (index 0 unused)
  cv::Mat3f background;              // at image resolution
};

class SceneCatalog {
 public:
  static SceneAssets make(const SceneConfig& config);
};

}  // namespace retexture::synth
