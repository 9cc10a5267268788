// SPDX-License-Identifier: GPL-3.0-or-later
// SceneCatalog: per-scene albedo recipes (warm objects, low or weave texture) and geometry.
#include "generator/scene_catalog.hpp"

#include <cmath>

#include "generator/albedo_painter.hpp"
#include "generator/arm_surface.hpp"
#include "generator/cloth_surface.hpp"
#include "generator/cylinder_surface.hpp"
#include "generator/hand_surface.hpp"
#include "generator/lookalike_surface.hpp"
#include "generator/panel_surface.hpp"
#include "generator/sphere_surface.hpp"

namespace retexture::synth {

namespace {

cv::RNG geometryRng(const SceneConfig& config, uint64_t salt) {
  return cv::RNG(config.seed * 0x9E3779B97F4A7C15ull + salt);
}

// The hard scenes' geometry, occluder colours and camera effects.
void makeHardModel(const SceneConfig& config, SceneAssets& a) {
  const double k = config.scale();
  switch (config.kind) {
    case SceneKind::Satin: {
      cv::RNG geometry = geometryRng(config, 303);
      a.model = std::make_unique<ClothSurface>(k, geometry, ClothSurface::Style::HandHeld);
      a.sheen = 0.4f;
      a.shininess = 12;
      break;
    }
    case SceneKind::Hand: {
      cv::RNG geometry = geometryRng(config, 202);
      a.model = std::make_unique<HandSurface>(k, geometry);
      a.occluders.push_back({0.50f, 0.60f, 0.84f});  // forearm skin
      a.occluders.push_back({0.46f, 0.55f, 0.85f});  // fist: a little redder
      break;
    }
    case SceneKind::TurnBack:
      a.model = std::make_unique<CylinderSurface>(k, true);
      break;
    case SceneKind::Exposure:
      a.model = std::make_unique<PanelSurface>(k, false);
      a.exposureSwing = 0.4;
      a.whiteBalanceSwing = 0.05;
      break;
    case SceneKind::H264: {
      cv::RNG geometry = geometryRng(config, 101);  // the fabric cloth's folds and motion
      a.model = std::make_unique<ClothSurface>(k, geometry);
      a.codecKbps = 1500;
      break;
    }
    case SceneKind::Lookalike: {
      cv::RNG geometry = geometryRng(config, 404);
      a.model = std::make_unique<LookalikeSurface>(k, geometry);
      // Brighter than the shirt's albedo: the table faces up, away from the light, and so ends
      // up as bright as the shirt (within a few %).
      a.occluders.push_back({1.18f, 1.21f, 1.24f});
      break;
    }
    default:
      break;
  }
}

// The hard scenes' albedo.
cv::Mat3f hardAlbedo(SceneKind kind, cv::Size size, double k, AlbedoPainter& paint) {
  cv::Mat1f mod;
  switch (kind) {
    case SceneKind::Satin:  // smooth lavender satin: faint weave and a soft mottle
      mod = 0.012f * paint.weave(size, 3 * k) + 0.03f * paint.noise(size, 70 * k) +
            0.01f * paint.noise(size, 15 * k);
      return AlbedoPainter::tint({0.78f, 0.58f, 0.66f}, mod);
    case SceneKind::Hand:  // orange knit, not far from skin in colour
      mod = 0.06f * paint.weave(size, 3 * k) + 0.05f * paint.noise(size, 25 * k);
      return AlbedoPainter::tint({0.22f, 0.42f, 0.86f}, mod);
    case SceneKind::TurnBack:  // a sleeve-like print: weave, mottle and a few marks
      mod = 0.03f * paint.weave(size, 4 * k) + 0.05f * paint.noise(size, 30 * k) +
            0.02f * paint.noise(size, 8 * k);
      paint.marks(mod, 30, 3 * k, 0.2);
      return AlbedoPainter::tint({0.30f, 0.60f, 0.76f}, mod);
    case SceneKind::Exposure:  // textured, darker than the others so that gain 1.4 rarely clips
      mod = 0.12f * paint.noise(size, 30 * k) + 0.08f * paint.noise(size, 10 * k) +
            0.03f * paint.noise(size, 3 * k);
      return AlbedoPainter::tint({0.36f, 0.46f, 0.58f}, mod);
    case SceneKind::H264:  // the fabric cloth's weave, which the encoder smooths away
      mod = 0.04f * paint.weave(size, 4 * k) + 0.03f * paint.noise(size, 50 * k);
      return AlbedoPainter::tint({0.32f, 0.40f, 0.82f}, mod);
    default:  // Lookalike: a plain white t-shirt
      mod = 0.012f * paint.weave(size, 4 * k) + 0.01f * paint.noise(size, 60 * k);
      paint.marks(mod, 6, 3 * k, 0.08);
      return AlbedoPainter::tint({0.84f, 0.86f, 0.87f}, mod);
  }
}

}  // namespace

SceneAssets SceneCatalog::make(const SceneConfig& config) {
  const double k = config.scale();
  cv::RNG rng(config.seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(config.kind) + 1);
  AlbedoPainter paint(rng);
  SceneAssets a;
  a.occluders.assign(1, cv::Vec3f());
  makeHardModel(config, a);
  switch (config.kind) {
    case SceneKind::Panel:
    case SceneKind::Fast:
      a.model = std::make_unique<PanelSurface>(k, config.kind == SceneKind::Fast, config.panelTilt);
      break;
    case SceneKind::ClothFabric:
    case SceneKind::ClothPlain: {
      // Both cloth variants share their folds and motion, so only the albedo differs.
      cv::RNG geometry = geometryRng(config, 101);
      a.model = std::make_unique<ClothSurface>(k, geometry);
      break;
    }
    case SceneKind::Cylinder:
      a.model = std::make_unique<CylinderSurface>(k);
      break;
    case SceneKind::Sphere:
      a.model = std::make_unique<SphereSurface>(k);
      break;
    case SceneKind::TurnHalf:
      a.model = std::make_unique<CylinderSurface>(k, false, true);
      break;
    case SceneKind::Arm:
      a.model = std::make_unique<ArmSurface>(k);
      a.occluders.push_back({0.30f, 0.25f, 0.24f});  // shoulder: dark grey
      a.occluders.push_back({0.78f, 0.80f, 0.82f});  // hand: light grey glove
      break;
    default:  // a hard scene, made above
      break;
  }
  const cv::Size2d ext = a.model->extent();
  const cv::Size size(static_cast<int>(std::ceil(ext.width)) + 2,
                      static_cast<int>(std::ceil(ext.height)) + 2);
  cv::Mat1f mod;
  switch (config.kind) {
    case SceneKind::Panel:  // low texture: soft blotches and a faint grain
      mod = 0.10f * paint.noise(size, 40 * k) + 0.05f * paint.noise(size, 12 * k) +
            0.015f * paint.noise(size, 3 * k);
      a.albedo = AlbedoPainter::tint({0.52f, 0.66f, 0.80f}, mod);
      break;
    case SceneKind::Fast:
      mod = 0.15f * paint.noise(size, 30 * k) + 0.10f * paint.noise(size, 10 * k) +
            0.04f * paint.noise(size, 3 * k);
      a.albedo = AlbedoPainter::tint({0.40f, 0.58f, 0.78f}, mod);
      break;
    case SceneKind::ClothFabric:  // weave of 8% contrast (peak to peak) over a faint mottle
      mod = 0.04f * paint.weave(size, 4 * k) + 0.03f * paint.noise(size, 50 * k);
      a.albedo = AlbedoPainter::tint({0.32f, 0.40f, 0.82f}, mod);
      break;
    case SceneKind::ClothPlain:  // nearly textureless: 2% weave and a few sparse marks
      mod = 0.01f * paint.weave(size, 4 * k) + 0.01f * paint.noise(size, 60 * k);
      paint.marks(mod, 6, 3 * k, 0.15);
      a.albedo = AlbedoPainter::tint({0.45f, 0.60f, 0.85f}, mod);
      break;
    case SceneKind::Cylinder:  // smooth, nearly textureless
    case SceneKind::Sphere:
    case SceneKind::TurnHalf:
      // Like the plain cloth: shading dominates; a faint weave and a few marks are all a tracker
      // can follow (without them no tracker could see the turn at all).
      mod = 0.03f * paint.noise(size, 80 * k) + 0.01f * paint.weave(size, 4 * k) +
            0.008f * paint.noise(size, 15 * k);
      paint.marks(mod, 24, 3 * k, 0.2);
      a.albedo = AlbedoPainter::tint({0.50f, 0.62f, 0.80f}, mod);
      break;
    case SceneKind::Arm:
      mod = 0.03f * paint.weave(size, 4 * k) + 0.05f * paint.noise(size, 30 * k);
      a.albedo = AlbedoPainter::tint({0.25f, 0.62f, 0.82f}, mod);
      break;
    default:
      a.albedo = hardAlbedo(config.kind, size, k, paint);
      break;
  }
  a.background = paint.background(cv::Size(config.width, config.height), k);
  return a;
}

}  // namespace retexture::synth
