// SPDX-License-Identifier: GPL-3.0-or-later
// SwatchKinds: procedural swatches drawn with OpenCV from a local, seeded generator.
#include "swatch_kinds.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace retexture {

cv::Mat3b SwatchKinds::bricks(int side) {
  cv::Mat3b out(side, side);
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      const int row = y / 8, sx = (x + (row % 2) * 8) % 16, sy = y % 8;
      const bool mortar = sx == 0 || sy == 0;
      // A little shading inside each brick, the same in every period.
      const int shade = mortar ? 0 : 3 * (sx % 5) - 2 * sy;
      out(y, x) = mortar ? cv::Vec3b(190, 200, 205)
                         : cv::Vec3b(cv::saturate_cast<uint8_t>(40 + shade),
                                     cv::saturate_cast<uint8_t>(70 + shade),
                                     cv::saturate_cast<uint8_t>(160 + 2 * shade));
    }
  }
  return out;
}

cv::Mat3b SwatchKinds::noise(int side, uint64_t seed, double grain) {
  cv::RNG rng(seed);
  cv::Mat3f n(side, side);
  rng.fill(n, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(1));
  cv::GaussianBlur(n, n, cv::Size(), grain);
  cv::Mat3b out;
  // The blur leaves a std of 1 / (2 sqrt(pi) grain): scaled to 34 levels.
  n.convertTo(out, CV_8U, 34.0 * 2.0 * std::sqrt(CV_PI) * grain, 128.0);
  return out;
}

cv::Mat3b SwatchKinds::pebbles(int side, uint64_t seed) {
  cv::RNG rng(seed);
  const int count = std::max(4, side * side / 180);
  std::vector<cv::Point2f> sites(count);
  std::vector<cv::Vec3f> colours(count);
  for (int i = 0; i < count; ++i) {
    sites[i] = cv::Point2f(rng.uniform(0.f, float(side)), rng.uniform(0.f, float(side)));
    const float grey = rng.uniform(90.f, 200.f);
    colours[i] = cv::Vec3f(grey * rng.uniform(0.8f, 1.0f), grey * rng.uniform(0.85f, 1.0f), grey);
  }
  cv::Mat3f out(side, side);
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      float d1 = 1e9f, d2 = 1e9f;
      int nearest = 0;
      for (int i = 0; i < count; ++i) {
        const float d = std::hypot(sites[i].x - x, sites[i].y - y);
        if (d < d1)
          d2 = d1, d1 = d, nearest = i;
        else if (d < d2)
          d2 = d;
      }
      // Distance to the cell border ~ (d2 - d1) / 2: rounded stones with dark gaps.
      const float edge = std::min(1.f, (d2 - d1) / 6.f);
      out(y, x) = colours[nearest] * (0.35f + 0.65f * std::sqrt(edge));
    }
  }
  cv::Mat3f grainy(side, side);
  rng.fill(grainy, cv::RNG::NORMAL, cv::Scalar::all(0), cv::Scalar::all(6));
  out += grainy;
  cv::Mat3b bytes;
  out.convertTo(bytes, CV_8U);
  return bytes;
}

cv::Mat3b SwatchKinds::grain(int side, uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat1f wander(side, side);
  rng.fill(wander, cv::RNG::NORMAL, 0, 1);
  cv::GaussianBlur(wander, wander, cv::Size(), 6.0);
  cv::normalize(wander, wander, -3.0, 3.0, cv::NORM_MINMAX);
  cv::Mat3b out(side, side);
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      const float s = 0.5f + 0.5f * std::sin(float(CV_PI) * (x + 2.f * wander(y, x)) / 3.f);
      out(y, x) = cv::Vec3b(cv::saturate_cast<uint8_t>(60 + 80 * s),
                            cv::saturate_cast<uint8_t>(90 + 90 * s),
                            cv::saturate_cast<uint8_t>(120 + 100 * s));
    }
  }
  return out;
}

cv::Mat3b SwatchKinds::byName(const std::string& name, int side, uint64_t seed) {
  if (name == "bricks") return bricks(side);
  if (name == "noise") return noise(side, seed);
  if (name == "fine-noise") return noise(side, seed, 1.0);
  if (name == "coarse-noise") return noise(side, seed, 3.0);
  if (name == "pebbles") return pebbles(side, seed);
  if (name == "grain") return grain(side, seed);
  return {};
}

}  // namespace retexture
