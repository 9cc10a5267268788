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
  float sheen = 0;                   // peak specular highlight of the region (0 = matte)
  float shininess = 1;               // Blinn-Phong exponent of the sheen
  double exposureSwing = 0;          // auto-exposure: gain 1 + swing * sin(2 pi t / 90)
  double whiteBalanceSwing = 0;      // blue up and red down by this much, lagging the gain
  int codecKbps = 0;                 // H.264 bitrate at 640x480 (scaled with the area); 0 = none
};

class SceneCatalog {
 public:
  static SceneAssets make(const SceneConfig& config);
};

}  // namespace retexture::synth
