// SPDX-License-Identifier: GPL-3.0-or-later
// MeshStabilizer: flags unstable nodes and repairs them until no triangle is flipped.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "tracking/node_tracker.hpp"
#include "tracking/patch_sampler.hpp"
#include "tracking/unstable_detector.hpp"

namespace retexture {

struct StabilizeReport {
  int unstable = 0;  // nodes with any flag
  int mismatch = 0;  // per reason; a node may have several
  int flipped = 0;
  int oddMotion = 0;
  int repaired = 0;
  int iterations = 0;  // repair rounds run for flipped triangles
};

class MeshStabilizer {
 public:
  explicit MeshStabilizer(const DetectorOptions& options, int maxIterations = 5)
      : detector_(options), maxIterations_(maxIterations) {}

  // The mesh's topology and its key-frame triangle areas.
  void setMesh(const std::vector<cv::Vec3i>& triangles, const std::vector<std::vector<int>>& rings,
               const std::vector<double>& keyAreas);
  void setOptions(const DetectorOptions& options) { detector_ = UnstableDetector(options); }

  // previous: last frame's final positions, previousPatches: the patches there. track: this
  // frame's LK result; its positions are repaired in place. flags: the reasons per node.
  StabilizeReport run(const FrameView& frame, const std::vector<cv::Point2f>& previous,
                      const std::vector<PatchSampler::Patch>& previousPatches, TrackResult& track,
                      std::vector<uint8_t>& flags);

 private:
  UnstableDetector detector_;
  int maxIterations_;
  std::vector<cv::Vec3i> triangles_;
  std::vector<std::vector<int>> rings_;
  std::vector<double> keyAreas_;
  std::vector<PatchSampler::Patch> patches_;
  std::vector<float> differences_;
};

}  // namespace retexture
