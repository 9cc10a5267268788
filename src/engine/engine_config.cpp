// SPDX-License-Identifier: GPL-3.0-or-later
// EngineConfig validation: explains the first out-of-range value.
#include <cmath>
#include <sstream>

#include "retexture/engine_config.hpp"

namespace retexture {
namespace {

template <typename T>
bool outside(T value, T lo, T hi) {
  return !(value >= lo && value <= hi);  // also catches NaN
}

template <typename T>
Status range(const char* name, T value, T lo, T hi) {
  std::ostringstream os;
  os << name << " is " << value << "; it must be between " << lo << " and " << hi;
  return Status::error(os.str());
}

}  // namespace

const char* toString(RegionSource source) {
  switch (source) {
    case RegionSource::None:
      return "none";
    case RegionSource::Mask:
      return "region-mask";
    case RegionSource::Rect:
      return "region-rect";
    case RegionSource::Color:
      return "region-color";
  }
  return "unknown";
}

const char* toString(TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::Repeat:
      return "repeat";
    case TextureWrap::Mirror:
      return "mirror";
    case TextureWrap::Clamp:
      return "clamp";
  }
  return "unknown";
}

const char* toString(TrackerKind tracker) {
  switch (tracker) {
    case TrackerKind::Lk:
      return "lk";
    case TrackerKind::Dense:
      return "dense";
  }
  return "unknown";
}

const char* toString(ShadingModel shading) {
  return shading == ShadingModel::Guo     ? "guo"
         : shading == ShadingModel::Ratio ? "ratio"
                                          : "unknown";
}

const char* toString(TextureFilter filter) {
  return filter == TextureFilter::Bilinear    ? "bilinear"
         : filter == TextureFilter::Trilinear ? "trilinear"
                                              : "unknown";
}

const char* toString(MappingKind mapping) {
  return mapping == MappingKind::Poisson  ? "poisson"
         : mapping == MappingKind::Spring ? "spring"
                                          : "unknown";
}

namespace {
// The spring mapping's fields (kept apart so that check() stays readable).
Status checkSpring(const EngineConfig& c) {
  if (c.mapping != MappingKind::Poisson && c.mapping != MappingKind::Spring)
    return Status::error("mapping must be poisson or spring");
  if (outside(c.springFineSpacing, 2.0, 64.0))
    return range("spring-fine-spacing", c.springFineSpacing, 2.0, 64.0);
  if (outside(c.springCoarseSpacing, c.springFineSpacing, 256.0))
    return range("spring-coarse-spacing", c.springCoarseSpacing, c.springFineSpacing, 256.0);
  if (outside(c.springIterations, 0, 100))
    return range("spring-iterations", c.springIterations, 0, 100);
  for (double v : {c.lightX, c.lightY, c.lightZ})
    if (outside(v, -1.0, 1.0)) return range("light-x, light-y and light-z", v, -1.0, 1.0);
  const bool lightSet = c.lightX != 0.0 || c.lightY != 0.0 || c.lightZ != 0.0;
  if (lightSet && !(c.lightZ > 0.0))
    return Status::error(
        "light-z must be > 0 (the light faces the surface we see) when the "
        "light is set; all three 0 = estimate it");
  if (outside(c.maxSlant, 0.0, 89.0)) return range("max-slant", c.maxSlant, 0.0, 89.0);
  if (outside(c.featureWeight, 0.0, 1e6)) return range("feature-weight", c.featureWeight, 0.0, 1e6);
  if (outside(c.springFrameIterations, 0, 20))
    return range("spring-frame-iterations", c.springFrameIterations, 0, 20);
  if (outside(c.temporalSmoothing, 0.0, 1.0))
    return range("temporal-smoothing", c.temporalSmoothing, 0.0, 1.0);
  return Status::success();
}
}  // namespace

Status EngineConfig::check() const {
  if (texturePath.empty()) return Status::error("no texture: set the path of a PNG or JPEG image");
  switch (regionSource) {
    case RegionSource::None:
      return Status::error("no region: set one of region-mask, region-rect or region-color");
    case RegionSource::Mask:
      if (regionMaskPath.empty()) return Status::error("region-mask: the mask path is empty");
      break;
    case RegionSource::Rect:
      if (regionRect.empty() || regionRect.x < 0 || regionRect.y < 0)
        return Status::error("region-rect must be x,y,w,h with x, y >= 0 and w, h > 0");
      break;
    case RegionSource::Color:
      break;
  }
  if (outside(regionTolerance, 0, 255)) return range("region-tolerance", regionTolerance, 0, 255);
  if (outside(meshSpacing, 4, 128)) return range("mesh-spacing", meshSpacing, 4, 128);
  if (outside(cannyLow, 0.0, 1000.0)) return range("canny-low", cannyLow, 0.0, 1000.0);
  if (outside(cannyHigh, cannyLow, 1000.0)) return range("canny-high", cannyHigh, cannyLow, 1000.0);
  if (outside(k1, 0.0, 10.0)) return range("k1", k1, 0.0, 10.0);
  if (outside(k2, 0.0, 10.0)) return range("k2", k2, 0.0, 10.0);
  if (outside(solverTolerance, 1e-14, 1e-2))
    return range("solver-tolerance", solverTolerance, 1e-14, 1e-2);
  if (outside(solverMaxIterations, 1, 100000))
    return range("solver-max-iterations", solverMaxIterations, 1, 100000);
  if (outside(textureScale, 0.01, 100.0)) return range("texture-scale", textureScale, 0.01, 100.0);
  if (outside(textureAngle, -360.0, 360.0))
    return range("texture-angle", textureAngle, -360.0, 360.0);
  if (outside(textureOffsetX, -1e6, 1e6))
    return range("texture-offset-x", textureOffsetX, -1e6, 1e6);
  if (outside(textureOffsetY, -1e6, 1e6))
    return range("texture-offset-y", textureOffsetY, -1e6, 1e6);
  if (outside(shadingWeight, 0.0, 1.0)) return range("shading-weight", shadingWeight, 0.0, 1.0);
  if (shading != ShadingModel::Guo && shading != ShadingModel::Ratio)
    return Status::error("shading must be guo or ratio");
  if (textureFilter != TextureFilter::Bilinear && textureFilter != TextureFilter::Trilinear)
    return Status::error("texture-filter must be bilinear or trilinear");
  if (outside(lkWindow, 5, 101) || lkWindow % 2 == 0)
    return Status::error("lk-window is " + std::to_string(lkWindow) +
                         "; it must be an odd number between 5 and 101");
  if (outside(lkLevels, 0, 8)) return range("lk-levels", lkLevels, 0, 8);
  if (outside(fbThreshold, 0.01, 100.0)) return range("fb-threshold", fbThreshold, 0.01, 100.0);
  if (outside(minTrackedFraction, 0.0, 1.0))
    return range("min-tracked-fraction", minTrackedFraction, 0.0, 1.0);
  if (outside(reacquireInterval, 1, 10000))
    return range("reacquire-interval", reacquireInterval, 1, 10000);
  if (outside(rekeyAfter, 0, 1000000)) return range("rekey-after", rekeyAfter, 0, 1000000);
  if (outside(matchThreshold, 0.0, 255.0))
    return range("match-threshold", matchThreshold, 0.0, 255.0);
  if (outside(motionThreshold, 0.0, 1000.0))
    return range("motion-threshold", motionThreshold, 0.0, 1000.0);
  if (outside(stiffness, 0.0, 1000.0)) return range("stiffness", stiffness, 0.0, 1000.0);
  if (outside(anchorInterval, 1, 1000)) return range("anchor-interval", anchorInterval, 1, 1000);
  if (outside(anchorLevel, 0, 3)) return range("anchor-level", anchorLevel, 0, 3);
  if (outside(trackHighPass, 0.0, 50.0)) return range("track-high-pass", trackHighPass, 0.0, 50.0);
  if (outside(maxNodeMotion, 1.0, 10000.0))
    return range("max-node-motion", maxNodeMotion, 1.0, 10000.0);
  return checkSpring(*this);
}

}  // namespace retexture
