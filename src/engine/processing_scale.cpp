// SPDX-License-Identifier: GPL-3.0-or-later
// ProcessingScale: the key frame's region size against the processing size.
#include "engine/processing_scale.hpp"

#include <algorithm>
#include <cmath>

namespace retexture {

ProcessingScale ProcessingScale::of(const cv::Mat1b& region, const EngineConfig& config) {
  ProcessingScale s;
  s.spacing = config.meshSpacing;
  if (config.processingSize <= 0 || region.empty()) return s;
  const double size = std::sqrt(static_cast<double>(cv::countNonZero(region)));
  s.factor = std::max(1.0, size / config.processingSize);
  // The nearest level in log scale: a factor of 1.41 or more halves the tracked images.
  s.level = std::max(0, static_cast<int>(std::floor(std::log2(s.factor) + 0.5)));
  s.spacing = std::min(128, static_cast<int>(std::lround(config.meshSpacing * s.factor)));
  return s;
}

}  // namespace retexture
