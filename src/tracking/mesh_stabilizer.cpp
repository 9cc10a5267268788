// SPDX-License-Identifier: GPL-3.0-or-later
// MeshStabilizer: flags unstable nodes and repairs them until no triangle is flipped.
#include "tracking/mesh_stabilizer.hpp"

#include <opencv2/calib3d.hpp>

#include "mesh/mesh.hpp"
#include "tracking/node_repair.hpp"

namespace retexture {

void MeshStabilizer::setMesh(const std::vector<cv::Vec3i>& triangles,
                             const std::vector<std::vector<int>>& rings,
                             const std::vector<double>& keyAreas,
                             const std::vector<uint8_t>& onBoundary,
                             const std::vector<uint8_t>& flags) {
  onBoundary_ = onBoundary;
  triangles_ = triangles;
  rings_ = NodeRings(rings);
  keyAreas_ = keyAreas;
  smoother_.setMesh(triangles_, rings_.nodes());
  if (stiffness_ > 0.0 && flags.size() == static_cast<size_t>(rings_.nodes())) {
    setConfidences(flags);
    smoother_.prepare(confidence_);
  }
}

void MeshStabilizer::setConfidences(const std::vector<uint8_t>& flags) {
  // Only nodes that passed every detector are measurements; the rest are interpolated. Outline
  // nodes count for little: their windows see the background (on box.mp4 at 0.3 they dragged
  // spikes out of the box), but with none at all the outline wanders on the rig.
  const size_t n = flags.size();
  confidence_.resize(n);
  for (size_t i = 0; i < n; ++i)
    confidence_[i] = flags[i] != kStable                          ? 0.f
                     : (i < onBoundary_.size() && onBoundary_[i]) ? 0.05f
                                                                  : 1.f;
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
    setConfidences(flags);
    repaired_ = track.positions;
    if (smoother_.smooth(previous, track.positions, confidence_)) {
      std::fill(again_.begin(), again_.end(), kStable);
      if (detector_.orientation(track.positions, triangles_, keyAreas_, again_) > 0)
        track.positions = repaired_;  // the smooth field folded somewhere: keep the repair
    }
  }
  // Out of repair rounds, a fold may be left; it must not reach the output.
  if (unfold(previous, track.positions, triangles_, flags) > 0) ++report.iterations;
  return report;
}

namespace {

// Marks the nodes of triangles with signed area <= 0 (as FrameStats::flippedTriangles counts
// them) in `ok` with 0. Returns the number of such triangles.
int markFolded(const std::vector<cv::Point2f>& p, const std::vector<cv::Vec3i>& triangles,
               std::vector<uint8_t>& ok) {
  int folded = 0;
  for (const cv::Vec3i& t : triangles) {
    if (Mesh::signedArea(p, t) > 0.0) continue;
    ++folded;
    for (int k = 0; k < 3; ++k) ok[t[k]] = 0;
  }
  return folded;
}

}  // namespace

int MeshStabilizer::unfold(const std::vector<cv::Point2f>& previous,
                           std::vector<cv::Point2f>& current,
                           const std::vector<cv::Vec3i>& triangles, std::vector<uint8_t>& flags) {
  const size_t n = current.size();
  std::vector<uint8_t> ok(n, 1);
  const int folded = markFolded(current, triangles, ok);
  if (folded == 0) return 0;
  for (size_t i = 0; i < n && i < flags.size(); ++i)
    if (!ok[i]) flags[i] |= kFlipped;
  NodeRepair::followGlobalModel(previous, current, ok);
  const std::vector<uint8_t> first = ok;
  std::fill(ok.begin(), ok.end(), 1);
  if (markFolded(current, triangles, ok) == 0) return folded;

  // Still folded: one similarity for all, fitted to the nodes that were never folded. Its
  // determinant a^2 + b^2 is positive, so the previous frame's orientation survives.
  std::vector<cv::Point2f> from, to;
  for (size_t i = 0; i < n; ++i)
    if (first[i]) {
      from.push_back(previous[i]);
      to.push_back(current[i]);
    }
  cv::Mat m;
  if (from.size() >= 3) m = cv::estimateAffinePartial2D(from, to, cv::noArray(), cv::RANSAC);
  const bool usable =
      !m.empty() &&
      m.at<double>(0, 0) * m.at<double>(1, 1) - m.at<double>(0, 1) * m.at<double>(1, 0) > 1e-6;
  for (size_t i = 0; i < n; ++i) {
    const cv::Point2f p = previous[i];
    current[i] =
        !usable ? p
                : cv::Point2f(static_cast<float>(m.at<double>(0, 0) * p.x +
                                                 m.at<double>(0, 1) * p.y + m.at<double>(0, 2)),
                              static_cast<float>(m.at<double>(1, 0) * p.x +
                                                 m.at<double>(1, 1) * p.y + m.at<double>(1, 2)));
  }
  return folded;
}

}  // namespace retexture
