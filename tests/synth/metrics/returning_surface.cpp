// SPDX-License-Identifier: GPL-3.0-or-later
// ReturningSurface: a 1-texture-px lattice over the key frame's surface, marked when hidden.
#include "metrics/returning_surface.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "metrics/surface_lookup.hpp"

namespace retexture::metrics {

cv::Mat1b ReturningSurface::visible(const cv::Mat2f& gt, const cv::Mat1b& mask) const {
  SurfaceLookup now;
  now.build(gt, mask, gt);
  cv::Mat1b out = cv::Mat1b::zeros(keySeen_.size());
  cv::Vec2f unused;
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x)
      if (now.lookup(cv::Vec2f(float(origin_.x + x), float(origin_.y + y)), unused))
        out(y, x) = 255;
  return out;
}

void ReturningSurface::add(const cv::Mat2f& gt, const cv::Mat1b& mask) {
  if (keySeen_.empty()) {
    float minS = 1e30f, minT = 1e30f, maxS = -1e30f, maxT = -1e30f;
    for (int y = 0; y < gt.rows; ++y)
      for (int x = 0; x < gt.cols; ++x) {
        if (!mask(y, x)) continue;
        minS = std::min(minS, gt(y, x)[0]);
        maxS = std::max(maxS, gt(y, x)[0]);
        minT = std::min(minT, gt(y, x)[1]);
        maxT = std::max(maxT, gt(y, x)[1]);
      }
    if (minS > maxS) return;
    origin_ = cv::Point(static_cast<int>(std::floor(minS)), static_cast<int>(std::floor(minT)));
    keySeen_ = cv::Mat1b::zeros(static_cast<int>(std::ceil(maxT)) - origin_.y + 1,
                                static_cast<int>(std::ceil(maxS)) - origin_.x + 1);
    keySeen_ = visible(gt, mask);
    hidden_ = cv::Mat1b::zeros(keySeen_.size());
    return;
  }
  cv::Mat1b near;
  cv::dilate(visible(gt, mask), near, cv::Mat1b::ones(5, 5));
  hidden_.setTo(255, keySeen_ & ~near);
}

bool ReturningSurface::returned(const cv::Vec2f& st) const {
  if (hidden_.empty() || !std::isfinite(st[0]) || !std::isfinite(st[1])) return false;
  const int x = static_cast<int>(std::lround(st[0])) - origin_.x;
  const int y = static_cast<int>(std::lround(st[1])) - origin_.y;
  return x >= 0 && y >= 0 && x < hidden_.cols && y < hidden_.rows && hidden_(y, x) != 0;
}

}  // namespace retexture::metrics
