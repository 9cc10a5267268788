// SPDX-License-Identifier: GPL-3.0-or-later
// UnstableDetector: Guo et al.'s three inconsistencies (matching, orientation, relative motion).
#include "tracking/unstable_detector.hpp"

#include <algorithm>
#include <cmath>

namespace retexture {

void UnstableDetector::matching(const std::vector<float>& patchDifference,
                                const std::vector<uint8_t>& trackedOk,
                                std::vector<uint8_t>& flags) const {
  for (size_t i = 0; i < flags.size(); ++i)
    if (!trackedOk[i] || !(patchDifference[i] <= options_.matchThreshold)) flags[i] |= kMismatch;
}

int UnstableDetector::orientation(const std::vector<cv::Point2f>& current,
                                  const std::vector<cv::Vec3i>& triangles,
                                  const std::vector<double>& keyAreas,
                                  std::vector<uint8_t>& flags) const {
  int bad = 0;
  for (size_t t = 0; t < triangles.size(); ++t) {
    // Mesh::signedArea, inlined: this runs over every triangle several times a frame.
    const cv::Vec3i& tri = triangles[t];
    const cv::Point2d a = current[tri[0]], b = current[tri[1]], c = current[tri[2]];
    const double area = 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
    if (area > std::max(0.25, options_.minAreaRatio * keyAreas[t])) continue;
    ++bad;
    for (int k = 0; k < 3; ++k) flags[triangles[t][k]] |= kFlipped;
  }
  return bad;
}

namespace {

// The upper median (element size/2 of the sorted values), as std::nth_element would give, by
// insertion sort: rings hold a handful of values and this runs twice for every node every frame.
// Each insertion bubbles through the sorted part with min/max rather than stopping at the first
// smaller value: a branch there is mispredicted at nearly every comparison of random motions.
float upperMedian(float* v, size_t size) {
  for (size_t i = 1; i < size; ++i) {
    float x = v[i];
    for (size_t j = i; j > 0; --j) {
      const float a = v[j - 1];
      v[j] = std::max(a, x);
      x = std::min(a, x);
    }
    v[0] = x;
  }
  return v[size / 2];
}

}  // namespace

void UnstableDetector::relativeMotion(const std::vector<cv::Point2f>& previous,
                                      const std::vector<cv::Point2f>& current,
                                      const NodeRings& rings, std::vector<uint8_t>& flags) const {
  // Rings rarely hold more than a dozen nodes; larger ones spill to the heap.
  constexpr size_t kInline = 16;
  float inlineXs[kInline], inlineYs[kInline];
  std::vector<float> spillXs, spillYs;
  const double maxMotion2 = options_.maxMotion * options_.maxMotion;
  const size_t n = std::min(previous.size(), static_cast<size_t>(rings.nodes()));
  for (size_t i = 0; i < n; ++i) {
    const cv::Point2f t = current[i] - previous[i];
    if (!(t.dot(t) <= maxMotion2)) {
      flags[i] |= kOddMotion;
      continue;
    }
    const int* ring = rings.begin(static_cast<int>(i));
    const size_t size = rings.size(static_cast<int>(i));
    if (size < 2) continue;
    float* xs = inlineXs;
    float* ys = inlineYs;
    if (size > kInline) {
      spillXs.resize(size);
      spillYs.resize(size);
      xs = spillXs.data();
      ys = spillYs.data();
    }
    for (size_t k = 0; k < size; ++k) {
      const int j = ring[k];
      xs[k] = current[j].x - previous[j].x;
      ys[k] = current[j].y - previous[j].y;
    }
    const cv::Point2f median(upperMedian(xs, size), upperMedian(ys, size));
    const cv::Point2f d = t - median;
    const double dev = std::sqrt(d.dot(d));
    const double scale = std::sqrt(median.dot(median));
    if (dev > options_.motionThreshold || (dev > 1.0 && dev > options_.relativeMotion * scale))
      flags[i] |= kOddMotion;
  }
}

}  // namespace retexture
