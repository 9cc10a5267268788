// SPDX-License-Identifier: GPL-3.0-or-later
// AlbedoPainter: value noise from upsampled random grids; weave from thread profiles.
#include "generator/albedo_painter.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace retexture::synth {

cv::Mat1f AlbedoPainter::noise(cv::Size size, double cell) {
  cell = std::max(cell, 1.0);
  const int gw = static_cast<int>(std::ceil(size.width / cell)) + 4;
  const int gh = static_cast<int>(std::ceil(size.height / cell)) + 4;
  cv::Mat1f grid(gh, gw);
  rng_.fill(grid, cv::RNG::UNIFORM, -1.0, 1.0);
  cv::Mat1f big;
  cv::resize(grid, big, cv::Size(static_cast<int>(gw * cell), static_cast<int>(gh * cell)), 0, 0,
             cv::INTER_CUBIC);
  const int ox = static_cast<int>(2 * cell), oy = static_cast<int>(2 * cell);
  return big(cv::Rect(std::min(ox, big.cols - size.width), std::min(oy, big.rows - size.height),
                      size.width, size.height))
      .clone();
}

cv::Mat1f AlbedoPainter::weave(cv::Size size, double period) {
  // Each thread has its own brightness; over/under alternates per crossing (plain weave).
  const int nx = static_cast<int>(size.width / period) + 2;
  const int ny = static_cast<int>(size.height / period) + 2;
  std::vector<float> warp(nx), weft(ny);
  for (auto& w : warp) w = static_cast<float>(rng_.uniform(0.6, 1.0));
  for (auto& w : weft) w = static_cast<float>(rng_.uniform(0.6, 1.0));
  cv::Mat1f out(size);
  for (int y = 0; y < size.height; ++y) {
    const double fy = y / period;
    const int iy = static_cast<int>(fy);
    for (int x = 0; x < size.width; ++x) {
      const double fx = x / period;
      const int ix = static_cast<int>(fx);
      const bool warpOnTop = ((ix + iy) & 1) == 0;
      // Thread profile: bright at its centre line, dark at the gaps between threads.
      const double across = warpOnTop ? fx - ix : fy - iy;
      const double profile = std::sin(3.14159265358979 * across);
      const double bright = warpOnTop ? warp[ix] : weft[iy];
      out(y, x) = static_cast<float>(2 * profile * bright - 1);
    }
  }
  return out;
}

cv::Mat3f AlbedoPainter::tint(const cv::Vec3f& bgr, const cv::Mat1f& modulation) {
  cv::Mat3f out(modulation.size());
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) out(y, x) = bgr * (1.0f + modulation(y, x));
  return out;
}

void AlbedoPainter::marks(cv::Mat1f& modulation, int count, double radius, double contrast) {
  cv::Mat1f layer = cv::Mat1f::zeros(modulation.size());
  for (int i = 0; i < count; ++i) {
    const cv::Point2d c(rng_.uniform(0.1, 0.9) * modulation.cols,
                        rng_.uniform(0.1, 0.9) * modulation.rows);
    const double r = radius * rng_.uniform(0.6, 1.4);
    if (i % 2 == 0) {
      cv::circle(layer, c, static_cast<int>(std::lround(r)), cv::Scalar(1), cv::FILLED,
                 cv::LINE_AA);
    } else {
      const double a = rng_.uniform(0.0, 3.14159265358979);
      const cv::Point2d d(std::cos(a) * 3 * r, std::sin(a) * 3 * r);
      cv::line(layer, c - d, c + d, cv::Scalar(1), std::max(1, static_cast<int>(r * 0.6)),
               cv::LINE_AA);
    }
  }
  cv::GaussianBlur(layer, layer, cv::Size(), std::max(0.8, radius * 0.3));
  modulation -= contrast * layer;
}

cv::Mat3f AlbedoPainter::background(cv::Size size, double scale) {
  const cv::Mat1f hue = 0.6f * noise(size, 70 * scale) + 0.4f * noise(size, 20 * scale);
  const cv::Mat1f lum = 0.5f * noise(size, 12 * scale) + 0.5f * noise(size, 4 * scale);
  const cv::Vec3f blue(0.62f, 0.42f, 0.10f), green(0.34f, 0.55f, 0.16f);
  cv::Mat3f out(size);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const float m = std::clamp(0.5f + 0.6f * hue(y, x), 0.0f, 1.0f);
      const float l = 0.75f + 0.3f * lum(y, x);
      out(y, x) = (blue * (1 - m) + green * m) * l;
    }
  }
  return out;
}

}  // namespace retexture::synth
