// SPDX-License-Identifier: GPL-3.0-or-later
// SphereSurface: a latitude-longitude patch of a sphere facing the camera, turning a little.
#pragma once

#include "generator/surface_model.hpp"

namespace retexture::synth {

class SphereSurface : public SurfaceModel {
 public:
  explicit SphereSurface(double scale) : scale_(scale) {}
  void build(double time, std::vector<SurfaceGrid>& grids) const override;
  // s = arc length along the equator-parallel circles' longitude times the radius, t = arc
  // length along a meridian (texture px). No parameterisation of a sphere is isometric: the
  // distortion meter takes the true metric from the 3-D surface instead.
  cv::Size2d extent() const override;

 private:
  double scale_;
  double radius_ = 130;
  double lonDeg_ = 80, latDeg_ = 65;  // half-extents of the patch
};

}  // namespace retexture::synth
