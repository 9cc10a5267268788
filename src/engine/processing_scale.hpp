// SPDX-License-Identifier: GPL-3.0-or-later
// ProcessingScale: how much coarser than the frame a key frame's region is meshed and tracked.
#pragma once

#include <opencv2/core.hpp>

#include "retexture/engine_config.hpp"

namespace retexture {

// A 1080p region holds 5x the pixels of the same region at 480p but no more surface to follow.
// Above config.processingSize, the mesh spacing grows with the region's linear size and the
// trackers start at the pyramid level nearest that factor, so that node count and tracking cost
// stay about constant; only the per-pixel stages (warp, composite, the cut's finest level) grow.
struct ProcessingScale {
  double factor = 1.0;  // region size / processing size, >= 1
  int level = 0;        // first pyramid level the trackers use: round(log2(factor))
  int spacing = 16;     // mesh spacing, px

  static ProcessingScale of(const cv::Mat1b& region, const EngineConfig& config);
};

}  // namespace retexture
