// SPDX-License-Identifier: GPL-3.0-or-later
// TriangleVisibility: which triangles of the tracked mesh the visibility cut shows, with
// hysteresis.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace retexture {

struct TriangleVisibilityOptions {
  // A drawn triangle is hidden when less than hideBelow of its pixels are region; a hidden one is
  // drawn again above showAbove. The gap keeps a triangle on a wobbling outline from blinking.
  double hideBelow = 0.35;
  double showAbove = 0.65;
  // A triangle smaller than this fraction of its key-frame area (or folded) is edge-on or behind
  // the surface (self-occlusion): hidden whatever the cut says.
  double minAreaRatio = 0.15;
};

// Occluded and turned-away surface is not deleted: its triangles and nodes stay in the mesh,
// carried by the tracker's regulariser, with their key-frame coordinates, and are only not drawn.
// Hidden triangles come back as soon as the cut covers them again.
class TriangleVisibility {
 public:
  explicit TriangleVisibility(const TriangleVisibilityOptions& options = {}) : options_(options) {}

  // A new mesh (key frame): every triangle is drawn until the first update judges it afresh.
  void reset(const std::vector<cv::Vec3i>& triangles);
  // After a mesh edit (source[i]: node i's index before it, or -1): kept triangles keep their
  // state, new ones are judged afresh.
  void remap(const std::vector<cv::Vec3i>& before, const std::vector<cv::Vec3i>& after,
             const std::vector<int>& source);
  // region: 8-bit, non-zero = cut foreground, region(0, 0) at frame pixel origin; outside it counts
  // as background. keyAreas: each triangle's signed area at the key frame.
  void update(const cv::Mat1b& region, cv::Point origin, const std::vector<cv::Point2f>& positions,
              const std::vector<cv::Vec3i>& triangles, const std::vector<double>& keyAreas);

  // The drawn triangles (all of them after reset()).
  const std::vector<cv::Vec3i>& drawn() const { return drawn_; }
  bool hidden(size_t triangle) const {
    return triangle < state_.size() && state_[triangle] == kHidden;
  }
  // Per node: 1 when every triangle it belongs to is hidden, or it lies clearly outside the cut.
  const std::vector<uint8_t>& hiddenNodes() const { return hiddenNodes_; }
  int hiddenNodeCount() const { return hiddenNodeCount_; }
  int hiddenTriangleCount() const { return static_cast<int>(state_.size() - drawn_.size()); }

  // No region pixel within 2 px of p.
  static bool outside(const cv::Mat1b& region, cv::Point origin, cv::Point2f p);
  // Fraction of the triangle's pixel centres that are region (0 for one that covers none).
  static double coverage(const cv::Mat1b& region, cv::Point origin, cv::Point2f a, cv::Point2f b,
                         cv::Point2f c);

 private:
  TriangleVisibilityOptions options_;
  enum : uint8_t { kDrawn, kHidden, kFresh };
  std::vector<uint8_t> state_, hiddenNodes_;  // per triangle, per node
  std::vector<cv::Vec3i> drawn_;
  std::vector<double> covered_;  // per triangle, this update's coverage (-1: too small to draw)
  int hiddenNodeCount_ = 0;
};

}  // namespace retexture
