// SPDX-License-Identifier: GPL-3.0-or-later
// ClothSurface: fold field, sway and tessellation.
#include "generator/cloth_surface.hpp"

#include <cmath>

#include "generator/pose_math.hpp"

namespace retexture::synth {

ClothSurface::ClothSurface(double scale, cv::RNG& rng) : scale_(scale) {
  // Mostly vertical ridges, like a hanging garment.
  for (int i = 0; i < 5; ++i) {
    Fold f;
    const double beta = rng.uniform(-0.35, 0.35);
    f.nx = std::cos(beta);
    f.ny = std::sin(beta);
    f.offset = -130 + 65 * i + rng.uniform(-15.0, 15.0);
    f.creep = rng.uniform(-0.35, 0.35);
    f.width = rng.uniform(14.0, 28.0);
    f.amplitude = rng.uniform(8.0, 14.0);
    f.period = rng.uniform(50.0, 110.0);
    f.phase = rng.uniform(0.0, 2 * kPi);
    folds_.push_back(f);
  }
}

cv::Size2d ClothSurface::extent() const {
  return {width_ * scale_, height_ * scale_};
}

double ClothSurface::height(double x, double y, double time) const {
  // A gentle bulge plus the folds, each growing and fading on its own cycle.
  const double u = 2 * x / width_;
  double h = 10 * (1 - u * u);
  for (const Fold& f : folds_) {
    const double a = f.amplitude * (0.5 - 0.5 * std::cos(2 * kPi * time / f.period + f.phase));
    const double d = (f.nx * x + f.ny * y - f.offset - f.creep * time) / f.width;
    h += a * std::exp(-d * d);
  }
  return h;
}

void ClothSurface::build(double time, std::vector<SurfaceGrid>& grids) const {
  const double w = 2 * kPi / 90.0;
  const cv::Matx33d r = rotY(12 * std::sin(w * time)) * rotZ(4 * std::sin(0.7 * w * time + 1)) *
                        rotX(-25 + 5 * std::sin(0.9 * w * time));
  const cv::Vec3d t(28 * std::sin(w * time), 10 * std::sin(1.4 * w * time),
                    600 + 20 * std::sin(0.6 * w * time));
  grids.resize(1);
  SurfaceGrid& g = grids[0];
  const cv::Size2d ext = extent();
  const int cols = static_cast<int>(std::ceil(ext.width)) + 1;
  const int rows = static_cast<int>(std::ceil(ext.height)) + 1;
  g.resize(rows, cols);
  g.material = 0;
  for (int i = 0; i < rows; ++i) {
    const double tt = std::min<double>(i, ext.height);
    const double y = tt / scale_ - height_ / 2;
    for (int j = 0; j < cols; ++j) {
      const double s = std::min<double>(j, ext.width);
      const double x = s / scale_ - width_ / 2;
      // Local +z points away from the camera, so the height goes along -z.
      const cv::Vec3d p = r * cv::Vec3d(x, y, -height(x, y, time)) + t;
      g.pos[g.at(i, j)] = cv::Vec3f(p);
      g.st[g.at(i, j)] = cv::Vec2f(static_cast<float>(s), static_cast<float>(tt));
    }
  }
}

}  // namespace retexture::synth
