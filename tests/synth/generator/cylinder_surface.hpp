// SPDX-License-Identifier: GPL-3.0-or-later
// CylinderSurface: a smooth cylinder turning about its axis, so surface rotates in and out of view.
#pragma once

#include "generator/surface_model.hpp"

namespace retexture::synth {

class CylinderSurface : public SurfaceModel {
 public:
  // turnBack: turns 100 degrees away and back over 120 frames (the key frame's front half leaves
  // view and returns); otherwise the gentle 45-degree turn.
  // turnHalf: from -89 to +89 degrees over 90 frames, so that the last frame shows the half the
  // first one did not (the back seam stays at the outline).
  explicit CylinderSurface(double scale, bool turnBack = false, bool turnHalf = false);
  void build(double time, std::vector<SurfaceGrid>& grids) const override;
  // s = arc length (texture px) from the back seam, t = height from the bottom.
  cv::Size2d extent() const override;
  // Turn angle about the axis at `time` (degrees); bounded by 45 so the back seam stays hidden.
  static double turn(double time);
  // 100 * sin^2(pi t / 120): 0 at frames 0 and 120, 100 degrees at frame 60.
  static double turnBack(double time);
  // -89 + 178 * (1 - cos(pi t / 89)) / 2: eases in and out, -89 at frame 0, +89 at frame 89.
  static double turnHalf(double time);

 private:
  double scale_;
  bool turnBack_, turnHalf_;
  double radius_ = 110, length_ = 280;
};

}  // namespace retexture::synth
