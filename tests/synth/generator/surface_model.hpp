// SPDX-License-Identifier: GPL-3.0-or-later
// SurfaceModel: a scene's geometry and motion, tessellated at a given scene time.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "generator/surface_grid.hpp"

namespace retexture::synth {

class SurfaceModel {
 public:
  virtual ~SurfaceModel() = default;
  // Camera-space patches at scene time `time` (in frames). Patch 0 is the region.
  virtual void build(double time, std::vector<SurfaceGrid>& grids) const = 0;
  // The region's (s, t) domain in texture px: [0, width] x [0, height].
  virtual cv::Size2d extent() const = 0;
};

}  // namespace retexture::synth
