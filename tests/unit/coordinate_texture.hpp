// SPDX-License-Identifier: GPL-3.0-or-later
// Test helpers for the engine tests that read texture coordinates back out of the composite.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace retexture {

// Coordinate texture: B = u, G = v, R = 255, so every fully retextured pixel says where in the
// texture it samples (mod 256) and red 255 says it is fully retextured (scenes keep red < 240).
inline void writeCoordinateTexture(const std::string& path) {
  cv::Mat3b tex(256, 256);
  for (int v = 0; v < 256; ++v)
    for (int u = 0; u < 256; ++u) tex(v, u) = cv::Vec3b(uchar(u), uchar(v), 255);
  cv::imwrite(path, tex);
}

inline bool fullyTextured(const cv::Vec3b& bgr) {
  return bgr[2] >= 254;
}

// A difference of 8-bit coordinates, mod 256, in [-128, 128).
inline int wrapped(int d) {
  return ((d % 256) + 384) % 256 - 128;
}

// Zero-mean, unit-variance fine noise: LK tracks it, and it carries no large-scale shading.
inline cv::Mat1f finePattern(cv::Size size, uint64_t seed) {
  cv::Mat1f p(size);
  cv::RNG rng(seed);
  rng.fill(p, cv::RNG::UNIFORM, -1.0, 1.0);
  cv::GaussianBlur(p, p, cv::Size(0, 0), 1.2);
  cv::Scalar mean, sd;
  cv::meanStdDev(p, mean, sd);
  return (p - mean[0]) / sd[0];
}

// The pattern as a grey modulation of a BGR base colour.
inline cv::Mat3b paintPattern(const cv::Mat1f& p, cv::Scalar base, double amplitude) {
  cv::Mat3f f;
  cv::merge(std::vector<cv::Mat>{p, p, p}, f);
  const cv::Mat3f g = f * amplitude + base;
  cv::Mat3b out;
  g.convertTo(out, CV_8UC3);
  return out;
}

}  // namespace retexture
