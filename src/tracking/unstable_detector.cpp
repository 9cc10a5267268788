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
// insertion sort: rings hold a handful of values and this runs for every node every frame.
float upperMedian(float* v, size_t size) {
  for (size_t i = 1; i < size; ++i) {
    const float x = v[i];
    size_t j = i;
    for (; j > 0 && v[j - 1] > x; --j) v[j] = v[j - 1];
    v[j] = x;
  }
  return v[size / 2];
}

}  // namespace

void UnstableDetector::relativeMotion(const std::vector<cv::Point2f>& previous,
                                      const std::vector<cv::Point2f>& current,
                                      const std::vector<std::vector<int>>& rings,
                                      std::vector<uint8_t>& flags) const {
  std::vector<float> xs, ys;
  std::vector<cv::Point2f> motion(previous.size());
  for (size_t i = 0; i < previous.size(); ++i) motion[i] = current[i] - previous[i];
  const double maxMotion2 = options_.maxMotion * options_.maxMotion;
  for (size_t i = 0; i < previous.size(); ++i) {
    const cv::Point2f t = motion[i];
    if (!(t.dot(t) <= maxMotion2)) {
      flags[i] |= kOddMotion;
      continue;
    }
    const std::vector<int>& ring = rings[i];
    if (ring.size() < 2) continue;
    xs.resize(ring.size());
    ys.resize(ring.size());
    for (size_t k = 0; k < ring.size(); ++k) {
      const cv::Point2f tj = motion[ring[k]];
      xs[k] = tj.x;
      ys[k] = tj.y;
    }
    const cv::Point2f median(upperMedian(xs.data(), xs.size()), upperMedian(ys.data(), ys.size()));
    const cv::Point2f d = t - median;
    const double dev = std::sqrt(d.dot(d));
    const double scale = std::sqrt(median.dot(median));
    if (dev > options_.motionThreshold || (dev > 1.0 && dev > options_.relativeMotion * scale))
      flags[i] |= kOddMotion;
  }
}

}  // namespace retexture
