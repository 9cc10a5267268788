// SPDX-License-Identifier: GPL-3.0-or-later
// RegistrationSamples: the key frame's region pixels per pyramid level, each bound to its triangle.
#include "tracking/registration_samples.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace retexture {

std::vector<SampleLevel> RegistrationSamples::build(const BoxPyramid& keyPyramid,
                                                    const cv::Mat1b& region,
                                                    const std::vector<cv::Point2f>& keyPositions,
                                                    const std::vector<cv::Vec3i>& triangles,
                                                    int finestLevel, int maxSamples,
                                                    int minSamples) {
  std::vector<SampleLevel> levels;
  const int top = keyPyramid.levels() - 1;
  for (int level = std::min(finestLevel, top); level <= top; ++level) {
    SampleLevel l =
        buildLevel(keyPyramid.level(level), region, level, keyPositions, triangles, maxSamples);
    if (static_cast<int>(l.samples.size()) < minSamples && !levels.empty()) break;
    levels.push_back(std::move(l));
  }
  std::reverse(levels.begin(), levels.end());  // coarse to fine
  return levels;
}

SampleLevel RegistrationSamples::buildLevel(const BoxPyramid::Level& key, const cv::Mat1b& region,
                                            int level, const std::vector<cv::Point2f>& keyPositions,
                                            const std::vector<cv::Vec3i>& triangles,
                                            int maxSamples) {
  SampleLevel out;
  out.level = level;
  const float s = 1.f / static_cast<float>(1 << level);
  // The region at this level, over the key pyramid's box (level px of the frame).
  const cv::Point o(cvRound(key.origin.x), cvRound(key.origin.y));
  const cv::Rect keyBox(o, key.image.size());
  cv::Mat1b mask;
  cv::resize(region, mask, cv::Size(), s, s, cv::INTER_AREA);
  const cv::Rect within = keyBox & cv::Rect(cv::Point(), mask.size());
  if (within.empty()) return out;
  out.box = cv::boundingRect(mask(within) > 127) + within.tl();
  if (out.box.empty()) return out;
  // Thin to maxSamples on a regular grid: every step-th pixel in x and y.
  const double count = cv::countNonZero(mask(out.box) > 127);
  const int step = std::max(1, static_cast<int>(std::ceil(std::sqrt(count / maxSamples))));
  out.step = step;
  cv::Mat1b taken(mask.size(), uint8_t{0});
  for (size_t t = 0; t < triangles.size(); ++t) {
    const cv::Vec3i& tri = triangles[t];
    const cv::Point2f a = keyPositions[tri[0]] * s, b = keyPositions[tri[1]] * s,
                      c = keyPositions[tri[2]] * s;
    const float det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    if (std::abs(det) < 1e-9f) continue;
    const cv::Rect& bx = out.box;
    const int x0 = std::max(bx.x, static_cast<int>(std::floor(std::min({a.x, b.x, c.x}))));
    const int y0 = std::max(bx.y, static_cast<int>(std::floor(std::min({a.y, b.y, c.y}))));
    const int x1 = std::min(bx.br().x - 1, static_cast<int>(std::ceil(std::max({a.x, b.x, c.x}))));
    const int y1 = std::min(bx.br().y - 1, static_cast<int>(std::ceil(std::max({a.y, b.y, c.y}))));
    for (int y = y0 - y0 % step; y <= y1; y += step) {
      if (y < y0) continue;
      for (int x = x0 - x0 % step; x <= x1; x += step) {
        if (x < x0 || taken(y, x) || mask(y, x) <= 127) continue;
        const float wb = ((x - a.x) * (c.y - a.y) - (c.x - a.x) * (y - a.y)) / det;
        const float wc = ((b.x - a.x) * (y - a.y) - (x - a.x) * (b.y - a.y)) / det;
        const float wa = 1.f - wb - wc;
        if (wa < -1e-4f || wb < -1e-4f || wc < -1e-4f) continue;
        taken(y, x) = 1;
        RegistrationSample sample;
        sample.triangle = static_cast<int>(t);
        sample.bary = cv::Vec3f(wa, wb, wc);
        sample.keyValue = key.image(y - o.y, x - o.x);
        out.samples.push_back(sample);
      }
    }
  }
  out.contrast = robustSpread(out.samples);
  return out;
}

float RegistrationSamples::robustSpread(const std::vector<RegistrationSample>& samples) {
  if (samples.empty()) return 0.f;
  std::vector<float> v;
  v.reserve(samples.size());
  for (const RegistrationSample& s : samples) v.push_back(s.keyValue);
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  const float median = *mid;
  for (float& x : v) x = std::abs(x - median);
  std::nth_element(v.begin(), mid, v.end());
  return 1.4826f * *mid;
}

}  // namespace retexture
