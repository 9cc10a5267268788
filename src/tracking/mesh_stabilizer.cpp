// SPDX-License-Identifier: GPL-3.0-or-later
// MeshStabilizer: flags unstable nodes and repairs them until no triangle is flipped.
#include "tracking/mesh_stabilizer.hpp"

#include "tracking/node_repair.hpp"

namespace retexture {

void MeshStabilizer::setMesh(const std::vector<cv::Vec3i>& triangles,
                             const std::vector<std::vector<int>>& rings,
                             const std::vector<double>& keyAreas,
                             const std::vector<uint8_t>& onBoundary) {
  onBoundary_ = onBoundary;
  triangles_ = triangles;
  rings_ = rings;
  keyAreas_ = keyAreas;
  smoother_.setMesh(triangles_, static_cast<int>(rings_.size()));
}

StabilizeReport MeshStabilizer::run(const FrameView& frame,
                                    const std::vector<cv::Point2f>& previous,
                                    const std::vector<PatchSampler::Patch>& previousPatches,
                                    TrackResult& track, std::vector<uint8_t>& flags) {
  StabilizeReport report;
  const size_t n = previous.size();
  flags.assign(n, kStable);

  PatchSampler::sampleAll(frame, track.positions, patches_);
  differences_.resize(n);
  for (size_t i = 0; i < n; ++i)
    differences_[i] = i < previousPatches.size()
                          ? PatchSampler::difference(previousPatches[i], patches_[i])
                          : 0.f;
  detector_.matching(differences_, track.good, flags);
  detector_.relativeMotion(previous, track.positions, rings_, flags);
  detector_.orientation(track.positions, triangles_, keyAreas_, flags);

  for (uint8_t f : flags) {
    report.unstable += f != kStable;
    report.mismatch += (f & kMismatch) != 0;
    report.flipped += (f & kFlipped) != 0;
    report.oddMotion += (f & kOddMotion) != 0;
  }

  stable_.resize(n);
  for (size_t i = 0; i < n; ++i) stable_[i] = flags[i] == kStable;
  report.repaired = NodeRepair::repair(previous, track.positions, stable_, rings_);

  // Repairs can themselves fold the mesh: flag the nodes of bad triangles and repair again.
  again_.resize(n);
  for (int it = 0; it < maxIterations_; ++it) {
    std::fill(again_.begin(), again_.end(), kStable);
    if (detector_.orientation(track.positions, triangles_, keyAreas_, again_) == 0) break;
    ++report.iterations;
    for (size_t i = 0; i < n; ++i) {
      stable_[i] = again_[i] == kStable;
      if (!stable_[i]) flags[i] |= kFlipped;
    }
    if (it + 1 == maxIterations_) {
      // Out of rounds: the nodes of folded triangles move with the whole mesh's robust model.
      NodeRepair::followGlobalModel(previous, track.positions, stable_);
      break;
    }
    report.repaired += NodeRepair::repair(previous, track.positions, stable_, rings_);
  }
  if (stiffness_ > 0.0) {
    // Only nodes that passed every detector are measurements; the rest are interpolated. Outline
    // nodes count for little: their windows see the background (on box.mp4 at 0.3 they dragged
    // spikes out of the box), but with none at all the outline wanders on the rig.
    confidence_.resize(n);
    for (size_t i = 0; i < n; ++i)
      confidence_[i] = flags[i] != kStable                          ? 0.f
                       : (i < onBoundary_.size() && onBoundary_[i]) ? 0.05f
                                                                    : 1.f;
    repaired_ = track.positions;
    if (smoother_.smooth(previous, track.positions, confidence_)) {
      std::fill(again_.begin(), again_.end(), kStable);
      if (detector_.orientation(track.positions, triangles_, keyAreas_, again_) > 0)
        track.positions = repaired_;  // the smooth field folded somewhere: keep the repair
    }
  }
  return report;
}

}  // namespace retexture
