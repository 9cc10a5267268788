// SPDX-License-Identifier: GPL-3.0-or-later
// LookalikeSurface: a white shirt above a white table; the shirt dips behind the table's far edge
// mid-clip, so the two touch (white on white) only then.
#pragma once

#include "generator/cloth_surface.hpp"

namespace retexture::synth {

class LookalikeSurface : public SurfaceModel {
 public:
  LookalikeSurface(double scale, cv::RNG& rng);
  // Grid 0 is the shirt (region); 1 the table top (an occluder of the table's colour).
  void build(double time, std::vector<SurfaceGrid>& grids) const override;
  cv::Size2d extent() const override { return shirt_.extent(); }
  // Table top: the plane y = kTableY, depth kNear..kFar (world units), in front of the shirt.
  static constexpr double kTableY = 150, kNear = 380, kFar = 620;

 private:
  ClothSurface shirt_;
};

}  // namespace retexture::synth
