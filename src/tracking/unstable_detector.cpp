// SPDX-License-Identifier: GPL-3.0-or-later
// UnstableDetector: Guo et al.'s three inconsistencies (matching, orientation, relative motion).
#include "tracking/unstable_detector.hpp"

#include <algorithm>
#include <cmath>

#include "mesh/mesh.hpp"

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
    const double area = Mesh::signedArea(current, triangles[t]);
    if (area > std::max(0.25, options_.minAreaRatio * keyAreas[t])) continue;
    ++bad;
    for (int k = 0; k < 3; ++k) flags[triangles[t][k]] |= kFlipped;
  }
  return bad;
}

void UnstableDetector::relativeMotion(const std::vector<cv::Point2f>& previous,
                                      const std::vector<cv::Point2f>& current,
                                      const std::vector<std::vector<int>>& rings,
                                      std::vector<uint8_t>& flags) const {
  std::vector<float> xs, ys;
  const double maxMotion2 = options_.maxMotion * options_.maxMotion;
  for (size_t i = 0; i < previous.size(); ++i) {
    const cv::Point2f t = current[i] - previous[i];
    if (!(t.dot(t) <= maxMotion2)) {
      flags[i] |= kOddMotion;
      continue;
    }
    const std::vector<int>& ring = rings[i];
    if (ring.size() < 2) continue;
    xs.clear();
    ys.clear();
    for (int j : ring) {
      const cv::Point2f tj = current[j] - previous[j];
      xs.push_back(tj.x);
      ys.push_back(tj.y);
    }
    const size_t mid = xs.size() / 2;
    std::nth_element(xs.begin(), xs.begin() + mid, xs.end());
    std::nth_element(ys.begin(), ys.begin() + mid, ys.end());
    const cv::Point2f median(xs[mid], ys[mid]);
    const cv::Point2f d = t - median;
    const double dev = std::sqrt(d.dot(d));
    const double scale = std::sqrt(median.dot(median));
    if (dev > options_.motionThreshold || (dev > 1.0 && dev > options_.relativeMotion * scale))
      flags[i] |= kOddMotion;
  }
}

}  // namespace retexture
