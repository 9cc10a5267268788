// SPDX-License-Identifier: GPL-3.0-or-later
// OccluderShapes: tessellated spheres, tapered tubes and planes for occluders and props.
#pragma once

#include "generator/surface_grid.hpp"

namespace retexture::synth {

class OccluderShapes {
 public:
  // A sphere of `radius` world units, about one vertex per image px at depth 600 (`scale`).
  static void sphere(const cv::Vec3d& centre, double radius, double scale, int material,
                     SurfaceGrid& grid);
  // A closed-side tube from `a` (radius ra) to `b` (radius rb); ends open (cap them with spheres).
  static void tube(const cv::Vec3d& a, const cv::Vec3d& b, double ra, double rb, double scale,
                   int material, SurfaceGrid& grid);
  // The parallelogram origin + i/(rows-1) * u + j/(cols-1) * v, with `step` world units a quad.
  static void plane(const cv::Vec3d& origin, const cv::Vec3d& u, const cv::Vec3d& v, double step,
                    int material, SurfaceGrid& grid);
};

}  // namespace retexture::synth
