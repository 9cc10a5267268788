// SPDX-License-Identifier: GPL-3.0-or-later
// SphereSurface: tessellation of the patch; a slow turn about the vertical axis and a drift.
#include "generator/sphere_surface.hpp"

#include <cmath>

#include "generator/pose_math.hpp"

namespace retexture::synth {

cv::Size2d SphereSurface::extent() const {
  return {2 * deg(lonDeg_) * radius_ * scale_, 2 * deg(latDeg_) * radius_ * scale_};
}

void SphereSurface::build(double time, std::vector<SurfaceGrid>& grids) const {
  const double w = 2 * kPi / 90.0;
  const double turn = deg(12 * std::sin(w * time));
  // The front point is at depth 600 at time 0: texture px = image px there.
  const cv::Vec3d centre(15 * std::sin(0.8 * w * time), 8 * std::sin(1.2 * w * time),
                         600 + radius_);
  grids.resize(1);
  SurfaceGrid& g = grids[0];
  const cv::Size2d ext = extent();
  const int cols = static_cast<int>(std::ceil(ext.width)) + 1;
  const int rows = static_cast<int>(std::ceil(ext.height)) + 1;
  g.resize(rows, cols);
  g.material = 0;
  const double r = radius_ * scale_;
  for (int i = 0; i < rows; ++i) {
    const double tt = std::min<double>(i, ext.height);
    const double lat = tt / r - deg(latDeg_);  // y grows downwards
    for (int j = 0; j < cols; ++j) {
      const double s = std::min<double>(j, ext.width);
      const double lon = s / r - deg(lonDeg_) + turn;
      const cv::Vec3d local(radius_ * std::cos(lat) * std::sin(lon), radius_ * std::sin(lat),
                            -radius_ * std::cos(lat) * std::cos(lon));
      g.pos[g.at(i, j)] = cv::Vec3f(local + centre);
      g.st[g.at(i, j)] = cv::Vec2f(static_cast<float>(s), static_cast<float>(tt));
    }
  }
}

}  // namespace retexture::synth
