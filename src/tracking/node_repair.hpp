// SPDX-License-Identifier: GPL-3.0-or-later
// NodeRepair: moves unstable nodes by the inverse-distance-weighted motion of stable neighbours.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "mesh/node_rings.hpp"

namespace retexture {

class NodeRepair {
 public:
  // Guo et al. eq. 13-14: an unstable node p0 takes t0 = sum(sigma_i t_i / d_i) / sum(sigma_i /
  // d_i) over its one-ring, with sigma_i = 1 for stable neighbours and d_i = |p_i - p0| in the
  // previous frame. Nodes are resolved in order of how many stable neighbours they have, and a
  // repaired node counts as stable for the rest, so the repair propagates inwards. Nodes with no
  // stable node in reach take the fallback motion model (a robust fit over all stable nodes).
  // Returns the number of nodes repaired; `stable` is updated.
  static int repair(const std::vector<cv::Point2f>& previous, std::vector<cv::Point2f>& current,
                    std::vector<uint8_t>& stable, const NodeRings& rings);

  // Moves the nodes not flagged in `stable` by a robust (RANSAC) similarity fitted to the motion of
  // the stable ones; nodes stay put when fewer than 3 are stable. Returns how many moved.
  static int followGlobalModel(const std::vector<cv::Point2f>& previous,
                               std::vector<cv::Point2f>& current,
                               const std::vector<uint8_t>& stable);

  // The IDW motion of eq. 13-14 for node i from the neighbours flagged in `use`.
  // Returns false when no neighbour is usable.
  static bool idwMotion(int i, const std::vector<cv::Point2f>& previous,
                        const std::vector<cv::Point2f>& current, const std::vector<uint8_t>& use,
                        NodeRings::Ring ring, cv::Point2f& motion);
};

}  // namespace retexture
