// SPDX-License-Identifier: GPL-3.0-or-later
// CylinderSurface: turn curve and tessellation of the cylinder's side.
#include "generator/cylinder_surface.hpp"

#include <cmath>

#include "generator/pose_math.hpp"

namespace retexture::synth {

CylinderSurface::CylinderSurface(double scale, bool turnBack, bool turnHalf)
    : scale_(scale), turnBack_(turnBack), turnHalf_(turnHalf) {}

cv::Size2d CylinderSurface::extent() const {
  return {2 * kPi * radius_ * scale_, length_ * scale_};
}

double CylinderSurface::turn(double time) {
  return 45 * std::sin(kPi * time / 180);
}

double CylinderSurface::turnBack(double time) {
  const double s = std::sin(kPi * time / 120);
  return 100 * s * s;
}

double CylinderSurface::turnHalf(double time) {
  return -89 + 89 * (1 - std::cos(kPi * time / 89));
}

void CylinderSurface::build(double time, std::vector<SurfaceGrid>& grids) const {
  const double w = 2 * kPi / 90.0;
  const double theta = deg(turnHalf_ ? turnHalf(time) : turnBack_ ? turnBack(time) : turn(time));
  const cv::Matx33d tilt = rotZ(5 * std::sin(0.5 * w * time));
  // The front surface is at depth 600 at time 0: texture px = image px on the centre line.
  const cv::Vec3d centre(20 * std::sin(w * time), 0, 600 + radius_);
  grids.resize(1);
  SurfaceGrid& g = grids[0];
  const cv::Size2d ext = extent();
  const int cols = static_cast<int>(std::ceil(ext.width)) + 1;
  const int rows = static_cast<int>(std::ceil(ext.height)) + 1;
  g.resize(rows, cols);
  g.material = 0;
  for (int i = 0; i < rows; ++i) {
    const double tt = std::min<double>(i, ext.height);
    const double y = length_ / 2 - tt / scale_;  // t grows upwards
    for (int j = 0; j < cols; ++j) {
      const double s = std::min<double>(j, ext.width);
      const double phi = s / (radius_ * scale_) - kPi + theta;  // 0 faces the camera
      const cv::Vec3d local(radius_ * std::sin(phi), y, -radius_ * std::cos(phi));
      const cv::Vec3d p = tilt * local + centre;
      g.pos[g.at(i, j)] = cv::Vec3f(p);
      g.st[g.at(i, j)] = cv::Vec2f(static_cast<float>(s), static_cast<float>(tt));
    }
  }
}

}  // namespace retexture::synth
