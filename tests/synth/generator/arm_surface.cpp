// SPDX-License-Identifier: GPL-3.0-or-later
// ArmSurface: limb pose curves, the tapered tube and its two end balls.
#include "generator/arm_surface.hpp"

#include <cmath>

#include "generator/occluder_shapes.hpp"
#include "generator/pose_math.hpp"

namespace retexture::synth {

ArmSurface::ArmSurface(double scale) : scale_(scale) {}

cv::Size2d ArmSurface::extent() const {
  return {2 * kPi * 0.5 * (r0_ + r1_) * scale_, length_ * scale_};
}

void ArmSurface::build(double time, std::vector<SurfaceGrid>& grids) const {
  // Hanging down at time 0, lifting to above horizontal at 90 while swinging toward the camera
  // (foreshortening) and rolling about its own axis.
  const double ease = 0.5 - 0.5 * std::cos(kPi * time / 90);
  const double a = deg(80 - 100 * ease);
  const double b = deg(35 * std::sin(kPi * time / 90));
  const double roll = deg(12 * std::sin(kPi * time / 90));
  const cv::Vec3d shoulder(-90, -110, 640);
  const cv::Vec3d d(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), -std::sin(b));
  const cv::Vec3d toCamera(0, 0, -1);
  const cv::Vec3d e1 = cv::normalize(toCamera - toCamera.dot(d) * d);
  const cv::Vec3d e2 = d.cross(e1);

  grids.resize(3);
  SurfaceGrid& g = grids[0];
  const cv::Size2d ext = extent();
  const double rMean = 0.5 * (r0_ + r1_);
  const int cols = static_cast<int>(std::ceil(ext.width)) + 1;
  const int rows = static_cast<int>(std::ceil(ext.height)) + 1;
  g.resize(rows, cols);
  g.material = 0;
  for (int i = 0; i < rows; ++i) {
    const double tt = std::min<double>(i, ext.height);
    const double along = tt / scale_;
    const double radius = r0_ + (r1_ - r0_) * along / length_;
    for (int j = 0; j < cols; ++j) {
      const double s = std::min<double>(j, ext.width);
      const double phi = s / (rMean * scale_) - kPi + roll;  // 0 faces the camera: seam at the back
      const cv::Vec3d p = shoulder + along * d + radius * (std::cos(phi) * e1 + std::sin(phi) * e2);
      g.pos[g.at(i, j)] = cv::Vec3f(p);
      g.st[g.at(i, j)] = cv::Vec2f(static_cast<float>(s), static_cast<float>(tt));
    }
  }
  // Slightly larger than the tube's ends so they hide its open mouths from every side.
  OccluderShapes::sphere(shoulder, r0_ * 1.08, scale_, 1, grids[1]);
  OccluderShapes::sphere(shoulder + length_ * d, r1_ * 1.08, scale_, 2, grids[2]);
}

}  // namespace retexture::synth
