// SPDX-License-Identifier: GPL-3.0-or-later
// PanelSurface: pose curves and tessellation of the planar panel.
#include "generator/panel_surface.hpp"

#include <cmath>

#include "generator/pose_math.hpp"

namespace retexture::synth {

PanelSurface::PanelSurface(double scale, bool fast, double tiltDeg)
    : scale_(scale),
      fast_(fast),
      tilt_(tiltDeg),
      width_(fast ? 200 : 260),
      height_(fast ? 150 : 200) {}

cv::Size2d PanelSurface::extent() const {
  return {width_ * scale_, height_ * scale_};
}

void PanelSurface::pose(double time, cv::Matx33d& r, cv::Vec3d& t) const {
  const double w = 2 * kPi / 90.0;
  if (fast_) {
    // Peak image speed about 20 px/frame at 640x480.
    r = rotZ(25 * std::sin(2 * kPi * time / 60)) * rotY(15 * std::sin(2 * kPi * time / 45)) *
        rotX(10 * std::sin(2 * kPi * time / 40));
    t = {150 * std::sin(2 * kPi * time / 50), 70 * std::sin(2 * kPi * time / 35),
         600 * (1 + 0.12 * std::sin(2 * kPi * time / 70))};
  } else {
    // Frontal at depth 600 at time 0, so texture px = image px at the key frame.
    r = rotZ(15 * std::sin(w * time)) * rotY(25 * std::sin(1.1 * w * time)) *
        rotX(22 * std::sin(0.8 * w * time));
    t = {35 * std::sin(0.9 * w * time), 20 * std::sin(1.3 * w * time),
         600 * (1 + 0.18 * std::sin(0.7 * w * time))};
  }
  if (tilt_ != 0.0) r = r * rotY(tilt_);
}

void PanelSurface::build(double time, std::vector<SurfaceGrid>& grids) const {
  cv::Matx33d r;
  cv::Vec3d t;
  pose(time, r, t);
  grids.resize(1);
  SurfaceGrid& g = grids[0];
  const cv::Size2d ext = extent();
  const int cols = static_cast<int>(std::ceil(ext.width)) + 1;
  const int rows = static_cast<int>(std::ceil(ext.height)) + 1;
  g.resize(rows, cols);
  g.material = 0;
  for (int i = 0; i < rows; ++i) {
    const double tt = std::min<double>(i, ext.height);
    for (int j = 0; j < cols; ++j) {
      const double s = std::min<double>(j, ext.width);
      const cv::Vec3d local(s / scale_ - width_ / 2, tt / scale_ - height_ / 2, 0);
      const cv::Vec3d p = r * local + t;
      g.pos[g.at(i, j)] = cv::Vec3f(p);
      g.st[g.at(i, j)] = cv::Vec2f(static_cast<float>(s), static_cast<float>(tt));
    }
  }
}

}  // namespace retexture::synth
