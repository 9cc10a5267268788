// SPDX-License-Identifier: GPL-3.0-or-later
// LookalikeSurface: the lowering shirt and the table top.
#include "generator/lookalike_surface.hpp"

#include "generator/occluder_shapes.hpp"

namespace retexture::synth {

LookalikeSurface::LookalikeSurface(double scale, cv::RNG& rng)
    : shirt_(scale, rng, ClothSurface::Style::Lowering) {}

void LookalikeSurface::build(double time, std::vector<SurfaceGrid>& grids) const {
  shirt_.build(time, grids);
  grids.resize(2);
  // Wider than the frame; 3-unit quads keep the affine depth interpolation exact enough.
  OccluderShapes::plane({-340, kTableY, kNear}, {0, 0, kFar - kNear}, {680, 0, 0}, 3.0, 1,
                        grids[1]);
}

}  // namespace retexture::synth
