// SPDX-License-Identifier: GPL-3.0-or-later
// BoxPyramid: a float luma pyramid with gradients over one box of the frame, built once per frame.
#include "tracking/box_pyramid.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace retexture {

void BoxPyramid::build(const cv::Mat1b& luma, const cv::Rect& box, int levels, double highPassSigma,
                       int firstLevel) {
  const int align = 1 << std::max(0, levels - 1);
  const cv::Rect frame(cv::Point(), luma.size());
  cv::Rect b = box & frame;
  if (b.empty()) b = frame;
  const int x0 = b.x - b.x % align, y0 = b.y - b.y % align;
  b = cv::Rect(x0, y0, b.x + b.width - x0, b.y + b.height - y0) & frame;
  const size_t n = static_cast<size_t>(std::max(1, levels));
  levels_.resize(n);
  raw_.resize(n);
  for (size_t l = 0; l < n; ++l) {
    if (l == 0)
      luma(b).convertTo(raw_[0], CV_32F);
    else
      cv::pyrDown(raw_[l - 1], raw_[l]);
    Level& lv = levels_[l];
    const float s = 1.f / static_cast<float>(1 << l);
    lv.origin = cv::Point2f(x0 * s, y0 * s);
    if (static_cast<int>(l) < firstLevel) continue;
    if (highPassSigma > 0.0) {
      cv::GaussianBlur(raw_[l], low_, cv::Size(), highPassSigma, highPassSigma,
                       cv::BORDER_REPLICATE);
      cv::subtract(raw_[l], low_, lv.image);
    } else {
      raw_[l].copyTo(lv.image);
    }
    // Central differences (Sobel 3x3 / 8): smooth enough for Gauss-Newton, cheap to compute.
    cv::Sobel(lv.image, lv.gx, CV_32F, 1, 0, 3, 0.125, 0.0, cv::BORDER_REPLICATE);
    cv::Sobel(lv.image, lv.gy, CV_32F, 0, 1, 3, 0.125, 0.0, cv::BORDER_REPLICATE);
  }
}

bool BoxPyramid::sample(const Level& l, cv::Point2f p, float& value, float& dx, float& dy) {
  const float x = p.x - l.origin.x, y = p.y - l.origin.y;
  if (!(x >= 0.f && y >= 0.f && x < l.image.cols - 1 && y < l.image.rows - 1)) return false;
  const int ix = static_cast<int>(x), iy = static_cast<int>(y);
  const float fx = x - ix, fy = y - iy;
  const float w00 = (1 - fx) * (1 - fy), w01 = fx * (1 - fy), w10 = (1 - fx) * fy, w11 = fx * fy;
  auto at = [&](const cv::Mat1f& m) {
    const float* r0 = m.ptr<float>(iy) + ix;
    const float* r1 = m.ptr<float>(iy + 1) + ix;
    return w00 * r0[0] + w01 * r0[1] + w10 * r1[0] + w11 * r1[1];
  };
  value = at(l.image);
  dx = at(l.gx);
  dy = at(l.gy);
  return true;
}

}  // namespace retexture
