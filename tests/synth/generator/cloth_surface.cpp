// SPDX-License-Identifier: GPL-3.0-or-later
// ClothSurface: fold field, sway and tessellation.
#include "generator/cloth_surface.hpp"

#include <cmath>

#include "generator/pose_math.hpp"

namespace retexture::synth {

void ClothSurface::addFolds(cv::RNG& rng, const FoldRanges& f) {
  for (int i = 0; i < f.count; ++i) {
    Fold fold;
    const double beta = rng.uniform(-f.tilt, f.tilt);
    fold.nx = std::cos(beta);
    fold.ny = std::sin(beta);
    fold.offset = f.first + f.spacing * i + rng.uniform(-f.jitter, f.jitter);
    fold.creep = rng.uniform(-f.creep, f.creep);
    fold.width = rng.uniform(f.width[0], f.width[1]);
    fold.amplitude = rng.uniform(f.amplitude[0], f.amplitude[1]);
    fold.period = rng.uniform(f.period[0], f.period[1]);
    fold.phase = rng.uniform(0.0, 2 * kPi);
    folds_.push_back(fold);
  }
}

ClothSurface::ClothSurface(double scale, cv::RNG& rng, Style style) : scale_(scale), style_(style) {
  if (style == Style::HandHeld) {
    // A cushion-sized piece squeezed in the hand: more, deeper and quicker folds at any angle.
    width_ = 300;
    height_ = 230;
    addFolds(rng, {7, 1.2, -120, 40, 12, 1.2, {12, 26}, {14, 26}, {24, 48}});
  } else {
    // Mostly vertical ridges, like a hanging garment.
    addFolds(rng, {5, 0.35, -130, 65, 15, 0.35, {14, 28}, {8, 14}, {50, 110}});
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

void ClothSurface::handHeldPose(double time, cv::Matx33d& r, cv::Vec3d& t) const {
  // Two incommensurate shakes per axis: peak image speed about 35 px/frame at 640x480, median
  // about 20 (measured from the ground truth in test_synth_hard_scenes).
  const double p = 2 * kPi;
  r = rotY(22 * std::sin(p * time / 41)) * rotZ(14 * std::sin(p * time / 33 + 0.7)) *
      rotX(-18 + 14 * std::sin(p * time / 29 + 1.3));
  t = {115 * std::sin(p * time / 31) + 14 * std::sin(p * time / 9.3),
       55 * std::sin(p * time / 23 + 0.5) + 8 * std::sin(p * time / 7.7),
       560 + 45 * std::sin(p * time / 37)};
}

void ClothSurface::pose(double time, cv::Matx33d& r, cv::Vec3d& t) const {
  const double w = 2 * kPi / 90.0;
  switch (style_) {
    case Style::Hanging:
      r = rotY(12 * std::sin(w * time)) * rotZ(4 * std::sin(0.7 * w * time + 1)) *
          rotX(-25 + 5 * std::sin(0.9 * w * time));
      t = {28 * std::sin(w * time), 10 * std::sin(1.4 * w * time),
           600 + 20 * std::sin(0.6 * w * time)};
      break;
    case Style::HandHeld:
      handHeldPose(time, r, t);
      break;
    case Style::Lowering: {
      // Sags 55 units (about 50 px) between frames 30 and 60, behind the table's far edge.
      const double dip = 0.5 - 0.5 * std::cos(w * time);
      r = rotY(10 * std::sin(w * time)) * rotZ(3 * std::sin(0.7 * w * time + 1)) *
          rotX(-8 + 4 * std::sin(0.9 * w * time));
      t = {22 * std::sin(w * time), -28 + 55 * dip, 650 + 10 * std::sin(0.6 * w * time)};
      break;
    }
  }
}

void ClothSurface::build(double time, std::vector<SurfaceGrid>& grids) const {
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
