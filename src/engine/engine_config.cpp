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
  // Every range is the option table's, so that the element, the tools and check() agree.
  for (const EngineOption& option : engineOptions()) {
    const Status st = option.checkRange(option.get(*this));
    if (!st) return st;
  }
  if (cannyHigh < cannyLow) return range("canny-high", cannyHigh, cannyLow, 1000.0);
  if (lkWindow % 2 == 0)
    return Status::error("lk-window is " + std::to_string(lkWindow) +
                         "; it must be an odd number between 5 and 101");
  return Status::success();
}

}  // namespace retexture
