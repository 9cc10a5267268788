// SPDX-License-Identifier: GPL-3.0-or-later
// UnstableDetector: Guo et al.'s three inconsistencies (matching, orientation, relative motion).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "mesh/node_rings.hpp"

namespace retexture {

// Bit flags per node; 0 = stable.
enum UnstableReason : uint8_t {
  kStable = 0,
  kMismatch = 1,   // patch colour changed, LK failed, or forward-backward error too large
  kFlipped = 2,    // an incident triangle flipped or collapsed
  kOddMotion = 4,  // moves unlike its neighbours, or further than the per-frame bound
};

struct DetectorOptions {
  double matchThreshold = 30.0;  // PatchSampler::difference
  double motionThreshold = 4.0;  // px from the neighbours' median motion
  double relativeMotion = 0.5;   // ... or this fraction of the median's length, if over 1 px
  // A triangle below this fraction of its key area (or below 0.25 px^2) counts as flipped. Small:
  // perspective legitimately shrinks triangles, and a false flag starts a cascade of repairs.
  double minAreaRatio = 0.02;
  double maxMotion = 80.0;  // px a node may move in one frame
};

class UnstableDetector {
 public:
  explicit UnstableDetector(const DetectorOptions& options) : options_(options) {}

  // Matching inconsistency from patch differences and the tracker's own verdict.
  void matching(const std::vector<float>& patchDifference, const std::vector<uint8_t>& trackedOk,
                std::vector<uint8_t>& flags) const;

  // Orientation inconsistency. Returns the number of bad triangles.
  int orientation(const std::vector<cv::Point2f>& current, const std::vector<cv::Vec3i>& triangles,
                  const std::vector<double>& keyAreas, std::vector<uint8_t>& flags) const;

  // Relative-motion inconsistency against the component-wise median of the one-ring's motions,
  // plus the absolute per-frame bound.
  void relativeMotion(const std::vector<cv::Point2f>& previous,
                      const std::vector<cv::Point2f>& current, const NodeRings& rings,
                      std::vector<uint8_t>& flags);

  const DetectorOptions& options() const { return options_; }

 private:
  DetectorOptions options_;
  // relativeMotion's scratch, kept to avoid reallocating.
  std::vector<cv::Point2f> motion_;
  std::vector<float> spill_;  // four lanes per ring member
};

}  // namespace retexture
