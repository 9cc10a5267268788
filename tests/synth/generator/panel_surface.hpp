// SPDX-License-Identifier: GPL-3.0-or-later
// PanelSurface: a flat textured panel in 3-D, so its image moves by a smooth homography.
#pragma once

#include "generator/surface_model.hpp"

namespace retexture::synth {

class PanelSurface : public SurfaceModel {
 public:
  // fast = the motion-blur scene's quick Lissajous path; otherwise a slow tilt/zoom/turn.
  // tiltDeg turns the panel about its vertical axis on top of that (foreshortening).
  PanelSurface(double scale, bool fast, double tiltDeg = 0.0);
  void build(double time, std::vector<SurfaceGrid>& grids) const override;
  cv::Size2d extent() const override;

  // Panel-to-camera pose at `time`: X = R * (x, y, 0) + T, (x, y) in world units about the centre.
  void pose(double time, cv::Matx33d& r, cv::Vec3d& t) const;

 private:
  double scale_;
  bool fast_;
  double tilt_;
  double width_, height_;  // world units
};

}  // namespace retexture::synth
