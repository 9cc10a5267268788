// SPDX-License-Identifier: GPL-3.0-or-later
// UnstableDetector: Guo et al.'s three inconsistencies (matching, orientation, relative motion).
#include "tracking/unstable_detector.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core/hal/intrin.hpp>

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

// The upper medians (element size/2 of the sorted values, as std::nth_element would give) of the
// x and of the y motions of a ring, both at once: each motion sits in the low two lanes of a SIMD
// register and the lanes sort independently. Insertion sort, since rings hold a handful of values
// and this runs for every node every frame. Each insertion bubbles through the sorted part with
// min/max rather than stopping at the first smaller value: a branch there is mispredicted at
// nearly every comparison of random motions.
cv::Point2f upperMedians(const cv::Point2f* motion, const int* ring, size_t size, float* sorted) {
  for (size_t i = 0; i < size; ++i) {
    cv::v_float32x4 x = cv::v_load_low(&motion[ring[i]].x);
    for (size_t j = i; j > 0; --j) {
      const cv::v_float32x4 a = cv::v_load(sorted + 4 * (j - 1));
      cv::v_store(sorted + 4 * j, cv::v_max(a, x));
      x = cv::v_min(a, x);
    }
    cv::v_store(sorted, x);
  }
  return cv::Point2f(sorted[4 * (size / 2)], sorted[4 * (size / 2) + 1]);
}

}  // namespace

void UnstableDetector::relativeMotion(const std::vector<cv::Point2f>& previous,
                                      const std::vector<cv::Point2f>& current,
                                      const NodeRings& rings, std::vector<uint8_t>& flags) {
  // Each node's motion once, rather than once per ring it belongs to.
  const size_t n = std::min(previous.size(), static_cast<size_t>(rings.nodes()));
  motion_.resize(n);
  for (size_t i = 0; i < n; ++i) motion_[i] = current[i] - previous[i];
  // Rings rarely hold more than a dozen nodes; larger ones spill to the heap.
  constexpr size_t kInline = 16;
  alignas(16) float inlineSort[4 * kInline];
  const double maxMotion2 = options_.maxMotion * options_.maxMotion;
  for (size_t i = 0; i < n; ++i) {
    const cv::Point2f t = motion_[i];
    if (!(t.dot(t) <= maxMotion2)) {
      flags[i] |= kOddMotion;
      continue;
    }
    const size_t size = rings.size(static_cast<int>(i));
    if (size < 2) continue;
    float* sort = inlineSort;
    if (size > kInline) {
      spill_.resize(4 * size);
      sort = spill_.data();
    }
    const cv::Point2f median =
        upperMedians(motion_.data(), rings.begin(static_cast<int>(i)), size, sort);
    const cv::Point2f d = t - median;
    const double dev = std::sqrt(d.dot(d));
    const double scale = std::sqrt(median.dot(median));
    if (dev > options_.motionThreshold || (dev > 1.0 && dev > options_.relativeMotion * scale))
      flags[i] |= kOddMotion;
  }
}

}  // namespace retexture
