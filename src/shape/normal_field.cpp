// SPDX-License-Identifier: GPL-3.0-or-later
// NormalField: region-normalised low-pass, contour light fit, cone-and-gradient inversion, bound.
#include "shape/normal_field.hpp"

#include <algorithm>
#include <cmath>
#include <new>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace retexture {

namespace {

// Gaussian low-pass of `value` over the pixels where weight > 0, normalised by the weight, so
// that nothing outside the region leaks in at its outline.
void normalisedBlur(const cv::Mat& value, const cv::Mat1f& weight, double sigma, cv::Mat& out) {
  cv::Mat num, den;
  if (value.channels() == 1) {
    num = value.mul(weight);
  } else {
    std::vector<cv::Mat> ch;
    cv::split(value, ch);
    for (cv::Mat& c : ch) c = c.mul(weight);
    cv::merge(ch, num);
  }
  cv::GaussianBlur(num, num, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
  cv::GaussianBlur(weight, den, cv::Size(), sigma, sigma, cv::BORDER_REPLICATE);
  cv::max(den, 1e-6, den);
  if (value.channels() == 1) {
    cv::divide(num, den, out);
  } else {
    std::vector<cv::Mat> ch;
    cv::split(num, ch);
    for (cv::Mat& c : ch) cv::divide(c, den, c);
    cv::merge(ch, out);
  }
}

double percentile(const cv::Mat1f& values, const cv::Mat1b& mask, double q) {
  std::vector<float> v;
  v.reserve(static_cast<size_t>(cv::countNonZero(mask)));
  for (int y = 0; y < values.rows; ++y)
    for (int x = 0; x < values.cols; ++x)
      if (mask(y, x)) v.push_back(values(y, x));
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

// The normal with N . light = s that leans away from the light towards the darker side (-grad).
cv::Vec3f invert(float s, cv::Vec2f grad, const cv::Vec3d& l, float floor) {
  const float g = std::hypot(grad[0], grad[1]);
  // Weak gradients leave the lean direction uncertain: lean less there.
  const float k = 1.f / (g + floor);
  cv::Vec3d d(-grad[0] * k, -grad[1] * k, 0.0);
  d -= d.dot(l) * l;
  const double c = std::sqrt(std::max(0.0, 1.0 - double(s) * s));
  cv::Vec3d n = double(s) * l + c * d;
  const double len = cv::norm(n);
  if (!(len > 1e-9)) return {0.f, 0.f, 1.f};
  n /= len;
  return cv::Vec3f(n);
}

// The gradient floor for this light. A light fitted on an occluding contour is known well:
// the normals lean more (sphere: distortion 0.198 -> 0.183). Otherwise the contour fit's R^2
// says how far the outline's luma follows its normals at all; where it does not (a cloth's
// print and folds under an unknown light: R^2 0.25), the shading inside is not read as shape
// either, and the floor rises as R^2 falls, towards the Poisson map's flat layout (cloth:
// 0.159 -> 0.1525, Poisson's; the turning cylinder, R^2 0.93: 0.081 -> 0.078; docs/benchmarks.md).
double leanFloor(const LightModel& light, const ShapeOptions& o) {
  if (light.fromContour) return o.gradientFloor * o.contourFloorScale;
  if (!light.estimated) return o.gradientFloor;
  return o.gradientFloor / std::pow(std::clamp(light.contourFit, 0.05, 1.0), o.fitFloorPower);
}

}  // namespace

Status ShapeOptions::check() const {
  if (!(lumaSigma >= 0.5 && lumaSigma <= 50.0)) return Status::error("shape luma sigma 0.5-50");
  if (!(normalSigma >= 0.0 && normalSigma <= 50.0)) return Status::error("shape normal sigma 0-50");
  if (!(maxSlantDeg >= 0.0 && maxSlantDeg <= 89.0)) return Status::error("max slant 0-89 deg");
  const double n = cv::norm(light);
  if (!(n == 0.0 || (n > 1e-6 && light[2] >= 0.0)))
    return Status::error("light must face the viewer (z >= 0) or be all zero (estimate)");
  if (!(maxContourResidual > 0.0 && maxContourResidual <= 1.0))
    return Status::error("contour residual 0-1");
  if (!(gradientFloor > 0.0 && gradientFloor <= 100.0)) return Status::error("gradient floor");
  if (!(contourFloorScale > 0.0 && contourFloorScale <= 1.0))
    return Status::error("contour floor scale 0-1");
  if (!(fitFloorPower >= 0.0 && fitFloorPower <= 8.0)) return Status::error("fit floor power 0-8");
  return Status::success();
}

LightModel NormalField::estimateLight(const cv::Mat1f& smoothLuma, const cv::Mat1f& contourLuma,
                                      const cv::Mat1b& mask, const ShapeOptions& options) {
  LightModel m;
  m.peak = percentile(smoothLuma, mask, 0.99);
  // Without a contour fit the ambient is taken as 0: on the rendered cylinder, sphere and cloth
  // that measured better than the darkest region luma times 0.5, 0.8 or 1 (issue 17 notes).
  m.ambient = 0.0;
  // Outline pixels, their outward normal from the blurred mask, away from the box's edge.
  cv::Mat1b inner;
  cv::erode(mask, inner, cv::Mat(), cv::Point(-1, -1), 1);
  cv::Mat1f soft, gx, gy;
  mask.convertTo(soft, CV_32F, 1.0 / 255);
  cv::GaussianBlur(soft, soft, cv::Size(), 2.0);
  cv::Sobel(soft, gx, CV_32F, 1, 0);
  cv::Sobel(soft, gy, CV_32F, 0, 1);
  struct Sample {
    double nx, ny, luma;
  };
  std::vector<Sample> samples;
  for (int y = 3; y < mask.rows - 3; ++y)
    for (int x = 3; x < mask.cols - 3; ++x) {
      if (!mask(y, x) || inner(y, x)) continue;
      const double len = std::hypot(gx(y, x), gy(y, x));
      if (len < 1e-3) continue;
      samples.push_back({-gx(y, x) / len, -gy(y, x) / len, contourLuma(y, x)});
    }
  cv::Vec3d fit(0, 0, 0);
  double rms = 1e9;
  std::vector<uint8_t> use(samples.size(), 1);
  for (int pass = 0; pass < 3 && samples.size() >= 16; ++pass) {
    cv::Matx33d a = cv::Matx33d::zeros();
    cv::Vec3d b(0, 0, 0);
    double sum = 0, sum2 = 0;
    int count = 0;
    for (size_t i = 0; i < samples.size(); ++i) {
      if (!use[i]) continue;
      const cv::Vec3d row(1.0, samples[i].nx, samples[i].ny);
      a += row * row.t();
      b += row * samples[i].luma;
      sum += samples[i].luma, sum2 += samples[i].luma * samples[i].luma, ++count;
    }
    if (count < 16) break;
    // A ridge on the direction terms: an outline facing one way only (a cylinder's two sides)
    // leaves the other component undetermined, and it is then 0.
    a(1, 1) += 1e-6 * count, a(2, 2) += 1e-6 * count;
    fit = a.solve(b, cv::DECOMP_CHOLESKY);
    double res = 0;
    for (size_t i = 0; i < samples.size(); ++i)
      if (use[i]) {
        const double e = fit[0] + fit[1] * samples[i].nx + fit[2] * samples[i].ny - samples[i].luma;
        res += e * e;
      }
    rms = std::sqrt(res / count);
    const double total = sum2 - sum * sum / count;
    m.contourFit = total > 1e-9 ? 1.0 - res / total : 0.0;
    // The side facing away from the light is clamped at the ambient: it does not follow n . l.
    for (size_t i = 0; i < samples.size(); ++i)
      use[i] = fit[1] * samples[i].nx + fit[2] * samples[i].ny > -0.05 * std::abs(fit[0]);
  }
  const double k = m.peak - fit[0];
  // The contour explains its luma when the fit's residual is small beside the shading's span
  // (R^2 says nothing for a light from the viewer, where the contour is evenly dark).
  if (k > 4.0 && fit[0] >= 0.0 && rms < options.maxContourResidual * k) {
    cv::Vec2d lxy(fit[1] / k, fit[2] / k);
    const double len = cv::norm(lxy);
    if (len > 0.95) lxy *= 0.95 / len;
    m.direction = cv::Vec3d(lxy[0], lxy[1], std::sqrt(1.0 - lxy.dot(lxy)));
    m.ambient = fit[0];
    m.fromContour = true;
  }
  return m;
}

Status NormalField::compute(const cv::Mat1b& luma, const cv::Mat1b& mask, cv::Rect box,
                            const LightModel* fixed) {
  try {
    box &= cv::Rect(0, 0, luma.cols, luma.rows);
    box_ = box;
    if (box.empty()) return Status::error("normal field: empty box");
    const cv::Mat1b m = mask(box) != 0;
    m.convertTo(weight_, CV_32F, 1.0 / 255);
    cv::Mat1f l;
    luma(box).convertTo(l, CV_32F);
    cv::Mat s;
    normalisedBlur(l, weight_, options_.lumaSigma, s);
    smooth_ = s;
    if (fixed) {
      light_ = *fixed;
    } else {
      cv::Mat c;
      normalisedBlur(l, weight_, 1.0, c);
      light_ = estimateLight(smooth_, c, m, options_);
      if (cv::norm(options_.light) > 0) {
        light_.direction = cv::normalize(options_.light);
        light_.fromContour = false;
      } else {
        light_.estimated = true;
      }
    }
    cv::Mat1f gx, gy;
    cv::Sobel(smooth_, gx, CV_32F, 1, 0, 3, 0.125);
    cv::Sobel(smooth_, gy, CV_32F, 0, 1, 3, 0.125);
    const double span = std::max(1.0, light_.peak - light_.ambient);
    const cv::Vec3d ld = light_.direction;
    cv::Mat3f raw(box.size(), cv::Vec3f(0.f, 0.f, 1.f));
    const float floor = static_cast<float>(leanFloor(light_, options_));
    for (int y = 0; y < box.height; ++y)
      for (int x = 0; x < box.width; ++x) {
        if (!m(y, x)) continue;
        const float sh =
            static_cast<float>(std::clamp((smooth_(y, x) - light_.ambient) / span, 0.0, 1.0));
        raw(y, x) = invert(sh, {gx(y, x), gy(y, x)}, ld, floor);
      }
    cv::Mat n = raw;
    if (options_.normalSigma > 0) normalisedBlur(raw, weight_, options_.normalSigma, n);
    normals_ = n;
    // Bounded: never past maxSlant from the viewer, never facing away.
    const float zMin = static_cast<float>(std::cos(options_.maxSlantDeg * CV_PI / 180.0));
    for (int y = 0; y < box.height; ++y)
      for (int x = 0; x < box.width; ++x) {
        cv::Vec3f& v = normals_(y, x);
        if (!m(y, x)) {
          v = {0.f, 0.f, 1.f};
          continue;
        }
        const float xy = std::hypot(v[0], v[1]);
        float z = std::max(v[2], 0.f);
        const float len = std::hypot(xy, z);
        if (!(len > 1e-6f)) {
          v = {0.f, 0.f, 1.f};
          continue;
        }
        z /= len;
        if (z < zMin) z = zMin;
        const float r = xy > 1e-9f ? std::sqrt(1.f - z * z) / xy : 0.f;
        v = {v[0] * r, v[1] * r, z};
      }
    return Status::success();
  } catch (const cv::Exception& e) {
    return Status::error(std::string("normal field: ") + e.what());
  } catch (const std::bad_alloc&) {
    return Status::error("normal field: out of memory");
  }
}

cv::Vec3f NormalField::at(cv::Point2f p) const {
  const int x = static_cast<int>(std::lround(p.x)) - box_.x;
  const int y = static_cast<int>(std::lround(p.y)) - box_.y;
  if (x < 0 || y < 0 || x >= normals_.cols || y >= normals_.rows) return {0.f, 0.f, 1.f};
  return normals_(y, x);
}

cv::Mat1f NormalField::shade() const {
  cv::Mat1f out(normals_.size(), 0.f);
  const cv::Vec3f l(light_.direction);
  for (int y = 0; y < normals_.rows; ++y)
    for (int x = 0; x < normals_.cols; ++x) out(y, x) = std::max(0.f, normals_(y, x).dot(l));
  return out;
}

}  // namespace retexture
