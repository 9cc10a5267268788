// SPDX-License-Identifier: GPL-3.0-or-later
// CodeDecoder: coarse-to-fine unwrapping and consistency checks.
#include "metrics/code_decoder.hpp"

#include <cmath>

#include "metrics/coordinate_texture.hpp"

namespace retexture::metrics {

namespace {
constexpr int kOpaque = 250;          // fine.B - coarse.B: alpha >= 0.98
constexpr float kLinearityPx = 1.0f;  // second-difference tolerance, texture px

bool unwrap(int coarseCode, int fineCode, double step, float& out) {
  if (coarseCode <= 0 || coarseCode >= 255) return false;  // clamped or off the texture
  const double c = coarseCode * step;
  const double f = double(fineCode - CoordinateTexture::kFineBias) / CoordinateTexture::kFineLevels;
  const double p = CoordinateTexture::kFinePeriod;
  const double u = f + p * std::round((c - f) / p);
  if (std::fabs(u - c) > 1.5 * step + 1.0) return false;
  out = static_cast<float>(u);
  return true;
}

bool linear(const cv::Vec2f& a, const cv::Vec2f& p, const cv::Vec2f& b) {
  const cv::Vec2f d = p - 0.5f * (a + b);
  return std::fabs(d[0]) <= kLinearityPx && std::fabs(d[1]) <= kLinearityPx;
}
}  // namespace

CodeDecoder::CodeDecoder(int textureSize) : coarseStep_((textureSize - 1) / 255.0) {}

DecodedFrame CodeDecoder::decode(const cv::Mat3b& coarse, const cv::Mat3b& fine) const {
  DecodedFrame d;
  const int w = coarse.cols, h = coarse.rows;
  d.coord.create(h, w);
  d.alpha.create(h, w);
  cv::Mat1b candidate = cv::Mat1b::zeros(h, w);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const cv::Vec3b c = coarse(y, x), f = fine(y, x);
      const int opacity = int(f[0]) - int(c[0]);
      d.alpha(y, x) = std::max(0, opacity) / 255.0f;
      cv::Vec2f uv(0, 0);
      if (opacity >= kOpaque && unwrap(c[2], f[2], coarseStep_, uv[0]) &&
          unwrap(c[1], f[1], coarseStep_, uv[1]))
        candidate(y, x) = 255;
      d.coord(y, x) = uv;
    }
  }
  d.valid = cv::Mat1b::zeros(h, w);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!candidate(y, x)) continue;
      const cv::Vec2f& p = d.coord(y, x);
      bool pair = false, ok = true;
      if (x > 0 && x + 1 < w && candidate(y, x - 1) && candidate(y, x + 1)) {
        pair = true;
        ok = linear(d.coord(y, x - 1), p, d.coord(y, x + 1));
      }
      if (ok && y > 0 && y + 1 < h && candidate(y - 1, x) && candidate(y + 1, x)) {
        pair = true;
        ok = linear(d.coord(y - 1, x), p, d.coord(y + 1, x));
      }
      if (pair && ok) d.valid(y, x) = 255;
    }
  }
  return d;
}

}  // namespace retexture::metrics
