// SPDX-License-Identifier: GPL-3.0-or-later
// NodeTimeFilter: RotoTexture's eq. 4 on the tracked mesh nodes, the frame's global motion and
// the nodes' own motion about it filtered apart.
#pragma once

#include <opencv2/core.hpp>
#include <unordered_map>
#include <vector>

namespace retexture {

// One frame's tracked nodes, borrowed. `global` maps the key frame's node positions to this
// frame's (a robust homography; hasGlobal false when none could be fitted).
struct NodeFrame {
  const std::vector<cv::Point2f>* positions = nullptr;
  const std::vector<int>* ids = nullptr;  // node identities: mesh edits renumber nodes
  cv::Matx33d global = cv::Matx33d::eye();
  bool hasGlobal = false;
};

// The paper smooths its feature points with the same partial Laplacian as the mapping,
// X(t) += w/2 (X(t-1) - 2 X(t) + X(t+1)). On a tracked mesh that filter also smooths a hand-held
// camera's shake, which is real motion: a stronger w lags it and the texture drifts. So each
// frame's node positions are split into the global homography's prediction and the node's
// residual about it. The prediction takes eq. 4 with w; the residual (LK's per-node noise on low
// texture, and the cloth's own slow folding) takes it with its own weight, 0.5 by default: the
// [1 2 1] / 4 binomial, the strongest three-tap low-pass that does not ring.
class NodeTimeFilter {
 public:
  // Fits frame.global to key -> positions (the same node order). False: no model.
  static bool fitGlobal(const std::vector<cv::Point2f>& key,
                        const std::vector<cv::Point2f>& positions, cv::Matx33d& global);

  // out = cur's positions filtered with their neighbours in time (prev, next may be null; a
  // node missing from a neighbour counts as itself there). keyPositions: cur's nodes at the key
  // frame. w: eq. 4's weight for the global motion, nodeW: for the residual. Without a global
  // model in any of the frames both parts take w, as the plain filter would.
  void smooth(const NodeFrame* prev, const NodeFrame& cur, const NodeFrame* next,
              const std::vector<cv::Point2f>& keyPositions, double w, double nodeW,
              std::vector<cv::Point2f>& out);

 private:
  static void index(const NodeFrame* f, std::unordered_map<int, size_t>& out);
  std::unordered_map<int, size_t> prevIndex_, nextIndex_;  // scratch, kept between frames
};

}  // namespace retexture
