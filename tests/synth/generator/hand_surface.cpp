// SPDX-License-Identifier: GPL-3.0-or-later
// HandSurface: the arm's path (an eased cubic Bezier) and its tube and fist.
#include "generator/hand_surface.hpp"

#include <algorithm>
#include <cmath>

#include "generator/occluder_shapes.hpp"

namespace retexture::synth {

HandSurface::HandSurface(double scale, cv::RNG& rng) : scale_(scale), cloth_(scale, rng) {}

void HandSurface::armPose(double time, cv::Vec3d& wrist, cv::Vec3d& elbow) {
  const double f = std::clamp((time - kEnter) / (kLeave - kEnter), 0.0, 1.0);
  const double u = f * f * (3 - 2 * f);  // eases in and out, as a reaching hand does
  // Enters low on the right, passes over the middle, leaves low on the left.
  const cv::Vec2d p0(300, 280), p1(180, -100), p2(-150, -100), p3(-300, 300);
  const double a = 1 - u;
  const cv::Vec2d p = a * a * a * p0 + 3 * a * a * u * p1 + 3 * a * u * u * p2 + u * u * u * p3;
  wrist = cv::Vec3d(p[0], p[1], 430);
  elbow = wrist + cv::Vec3d(200 - 120 * u, 390, 30);
}

void HandSurface::build(double time, std::vector<SurfaceGrid>& grids) const {
  cloth_.build(time, grids);
  cv::Vec3d wrist, elbow;
  armPose(time, wrist, elbow);
  grids.resize(3);
  OccluderShapes::tube(elbow, wrist, 44, 32, scale_, 1, grids[1]);
  const cv::Vec3d out = cv::normalize(wrist - elbow);
  OccluderShapes::sphere(wrist + 32 * out, 47, scale_, 2, grids[2]);
}

}  // namespace retexture::synth
