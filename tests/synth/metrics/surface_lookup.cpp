// SPDX-License-Identifier: GPL-3.0-or-later
// SurfaceLookup: inverse ground-truth map by triangle scattering.
#include "metrics/surface_lookup.hpp"

#include <algorithm>
#include <cmath>

namespace retexture::metrics {

namespace {
// Larger steps between neighbouring pixels mean an occlusion edge or a grazing view.
constexpr float kMaxStep = 6.0f;

bool close(const cv::Vec2f& a, const cv::Vec2f& b) {
  return std::fabs(a[0] - b[0]) < kMaxStep && std::fabs(a[1] - b[1]) < kMaxStep;
}
}  // namespace

void SurfaceLookup::build(const cv::Mat2f& gt, const cv::Mat1b& use, const cv::Mat2f& coord) {
  float minS = 1e30f, minT = 1e30f, maxS = -1e30f, maxT = -1e30f;
  for (int y = 0; y < gt.rows; ++y) {
    for (int x = 0; x < gt.cols; ++x) {
      if (!use(y, x)) continue;
      const cv::Vec2f g = gt(y, x);
      minS = std::min(minS, g[0]);
      maxS = std::max(maxS, g[0]);
      minT = std::min(minT, g[1]);
      maxT = std::max(maxT, g[1]);
    }
  }
  if (minS > maxS) {
    values_.release();
    filled_.release();
    return;
  }
  origin_ = cv::Point2f(std::floor(minS) - 1, std::floor(minT) - 1);
  const int w = static_cast<int>(std::ceil(maxS - origin_.x)) + 2;
  const int h = static_cast<int>(std::ceil(maxT - origin_.y)) + 2;
  values_.create(h, w);
  filled_ = cv::Mat1b::zeros(h, w);
  for (int y = 0; y + 1 < gt.rows; ++y) {
    for (int x = 0; x + 1 < gt.cols; ++x) {
      if (!use(y, x) || !use(y, x + 1) || !use(y + 1, x) || !use(y + 1, x + 1)) continue;
      const cv::Vec2f g[4] = {gt(y, x), gt(y, x + 1), gt(y + 1, x), gt(y + 1, x + 1)};
      if (!close(g[0], g[1]) || !close(g[0], g[2]) || !close(g[3], g[1]) || !close(g[3], g[2]))
        continue;
      const cv::Vec2f c[4] = {coord(y, x), coord(y, x + 1), coord(y + 1, x), coord(y + 1, x + 1)};
      const cv::Vec2f p0[3] = {g[0], g[1], g[2]}, c0[3] = {c[0], c[1], c[2]};
      const cv::Vec2f p1[3] = {g[2], g[1], g[3]}, c1[3] = {c[2], c[1], c[3]};
      triangle(p0, c0);
      triangle(p1, c1);
    }
  }
}

void SurfaceLookup::triangle(const cv::Vec2f* p, const cv::Vec2f* c) {
  const cv::Vec2f a = p[0] - cv::Vec2f(origin_.x, origin_.y);
  const cv::Vec2f b = p[1] - cv::Vec2f(origin_.x, origin_.y);
  const cv::Vec2f d = p[2] - cv::Vec2f(origin_.x, origin_.y);
  const float area = (b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]);
  if (std::fabs(area) < 1e-9f) return;
  const float inv = 1.0f / area;
  const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({a[0], b[0], d[0]}))));
  const int x1 =
      std::min(values_.cols - 1, static_cast<int>(std::floor(std::max({a[0], b[0], d[0]}))));
  const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({a[1], b[1], d[1]}))));
  const int y1 =
      std::min(values_.rows - 1, static_cast<int>(std::floor(std::max({a[1], b[1], d[1]}))));
  constexpr float eps = -1e-4f;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const float wa = ((b[0] - x) * (d[1] - y) - (b[1] - y) * (d[0] - x)) * inv;
      const float wb = ((d[0] - x) * (a[1] - y) - (d[1] - y) * (a[0] - x)) * inv;
      const float wd = 1.0f - wa - wb;
      if (wa < eps || wb < eps || wd < eps) continue;
      values_(y, x) = wa * c[0] + wb * c[1] + wd * c[2];
      filled_(y, x) = 255;
    }
  }
}

bool SurfaceLookup::lookup(const cv::Vec2f& st, cv::Vec2f& coord) const {
  if (filled_.empty() || !std::isfinite(st[0]) || !std::isfinite(st[1])) return false;
  const float gx = st[0] - origin_.x, gy = st[1] - origin_.y;
  const int x0 = static_cast<int>(std::floor(gx)), y0 = static_cast<int>(std::floor(gy));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= values_.cols || y0 + 1 >= values_.rows) return false;
  if (!filled_(y0, x0) || !filled_(y0, x0 + 1) || !filled_(y0 + 1, x0) || !filled_(y0 + 1, x0 + 1))
    return false;
  const float fx = gx - x0, fy = gy - y0;
  coord = (values_(y0, x0) * (1 - fx) + values_(y0, x0 + 1) * fx) * (1 - fy) +
          (values_(y0 + 1, x0) * (1 - fx) + values_(y0 + 1, x0 + 1) * fx) * fy;
  return true;
}

}  // namespace retexture::metrics
