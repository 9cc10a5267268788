// SPDX-License-Identifier: GPL-3.0-or-later
// EngineConfig validation: explains the first out-of-range value.
#include <cmath>
#include <sstream>

#include "retexture/engine_config.hpp"
#include "retexture/engine_options.hpp"

namespace retexture {
namespace {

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

const char* toString(KeyFrameMode mode) {
  switch (mode) {
    case KeyFrameMode::Auto:
      return "auto";
    case KeyFrameMode::Sync:
      return "sync";
    case KeyFrameMode::Async:
      return "async";
  }
  return "unknown";
}

namespace {
// The spring mapping's rules between fields (the ranges are the option table's).
Status checkSpring(const EngineConfig& c) {
  if (c.springCoarseSpacing < c.springFineSpacing)
    return range("spring-coarse-spacing", c.springCoarseSpacing, c.springFineSpacing, 256.0);
  const bool lightSet = c.lightX != 0.0 || c.lightY != 0.0 || c.lightZ != 0.0;
  if (lightSet && !(c.lightZ > 0.0))
    return Status::error(
        "light-z must be > 0 (the light faces the surface we see) when the "
        "light is set; all three 0 = estimate it");
  return Status::success();
}
}  // namespace

Status EngineConfig::check() const {
  if (!texturePath.empty() && !textureSwatchPath.empty())
    return Status::error("texture and texture-swatch are exclusive: set only one of them");
  if (texturePath.empty() && textureSwatchPath.empty())
    return Status::error(
        "no texture: set the path of a PNG or JPEG image (texture) or of a swatch to synthesize "
        "one from (texture-swatch)");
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
  // Every range is the option table's, so that the element, the tools and check() agree.
  for (const EngineOption& option : engineOptions()) {
    const Status st = option.checkRange(option.get(*this));
    if (!st) return st;
  }
  if (cannyHigh < cannyLow) return range("canny-high", cannyHigh, cannyLow, 1000.0);
  if (lkWindow % 2 == 0)
    return Status::error("lk-window is " + std::to_string(lkWindow) +
                         "; it must be an odd number between 5 and 101");
  return checkSpring(*this);
}

}  // namespace retexture
