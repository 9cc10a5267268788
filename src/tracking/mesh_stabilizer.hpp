// SPDX-License-Identifier: GPL-3.0-or-later
// MeshStabilizer: flags unstable nodes and repairs them until no triangle is flipped.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "tracking/motion_smoother.hpp"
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

  // stiffness > 0 runs the MotionSmoother after the paper's repair; 0 leaves it out.
  void setStiffness(double stiffness) {
    stiffness_ = stiffness;
    SmootherOptions options;
    options.stiffness = stiffness;
    smoother_.setOptions(options);
  }

  // The mesh's topology and its key-frame triangle areas.
  // onBoundary: outline nodes, whose LK windows see the background and lag behind the object;
  // they are not measurements for the smoother.
  // flags: the nodes' current flags, if known (a mesh edit in mid-clip); the smoother's system is
  // then factorised here, as part of the edit, rather than in the next run().
  void setMesh(const std::vector<cv::Vec3i>& triangles, const std::vector<std::vector<int>>& rings,
               const std::vector<double>& keyAreas, const std::vector<uint8_t>& onBoundary = {},
               const std::vector<uint8_t>& flags = {});
  void setOptions(const DetectorOptions& options) { detector_ = UnstableDetector(options); }

  // previous: last frame's final positions, previousPatches: the patches there. track: this
  // frame's LK result; its positions are repaired in place. flags: the reasons per node.
  StabilizeReport run(const FrameView& frame, const std::vector<cv::Point2f>& previous,
                      const std::vector<PatchSampler::Patch>& previousPatches, TrackResult& track,
                      std::vector<uint8_t>& flags);

  // The guarantee behind run(): no triangle leaves with signed area <= 0. The nodes of folded
  // triangles follow the robust global model of the others; if that still folds something, the
  // whole mesh moves by one similarity from `previous`, which keeps its orientation. flags gets
  // kFlipped on the nodes of folded triangles. Returns how many triangles were folded.
  static int unfold(const std::vector<cv::Point2f>& previous, std::vector<cv::Point2f>& current,
                    const std::vector<cv::Vec3i>& triangles, std::vector<uint8_t>& flags);

 private:
  // The smoother's confidence per node from its flags, into confidence_.
  void setConfidences(const std::vector<uint8_t>& flags);

  UnstableDetector detector_;
  int maxIterations_;
  std::vector<cv::Vec3i> triangles_;
  NodeRings rings_;
  std::vector<double> keyAreas_;
  std::vector<uint8_t> onBoundary_;
  std::vector<PatchSampler::Patch> patches_;
  std::vector<float> differences_;
  // Per-frame scratch, kept to avoid reallocating.
  std::vector<uint8_t> stable_, again_;
  std::vector<float> confidence_;
  std::vector<cv::Point2f> repaired_;
  double stiffness_ = 0.0;
  MotionSmoother smoother_;
};

}  // namespace retexture
