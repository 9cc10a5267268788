// SPDX-License-Identifier: GPL-3.0-or-later
// HandSurface: a hanging knit garment with a bare forearm and fist sweeping across it and out.
#pragma once

#include "generator/cloth_surface.hpp"

namespace retexture::synth {

class HandSurface : public SurfaceModel {
 public:
  HandSurface(double scale, cv::RNG& rng);
  // Grid 0 is the garment (region); 1 the forearm and 2 the fist (skin-coloured occluders).
  void build(double time, std::vector<SurfaceGrid>& grids) const override;
  cv::Size2d extent() const override { return cloth_.extent(); }
  // Wrist and elbow at `time` (world units, depth about 430): out of the frame before kEnter and
  // after kLeave, crossing the garment's middle in between.
  static void armPose(double time, cv::Vec3d& wrist, cv::Vec3d& elbow);
  static constexpr double kEnter = 10, kLeave = 66;

 private:
  double scale_;
  ClothSurface cloth_;
};

}  // namespace retexture::synth
