// SPDX-License-Identifier: GPL-3.0-or-later
// TrajectoryStore: every node's positions over a clip's recorded frames, for smoothing.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "engine/mesh_frame.hpp"
#include "engine/trajectory_smoother.hpp"

namespace retexture {

// Two key-frame initialisations of the same mesh (the forward and the backward pass): nodes of
// generation `from` whose id is one of `ids` continue the trajectories of generation `to`.
struct GenerationJoin {
  uint32_t from = 0, to = 0;
  std::unordered_set<int> ids;
};

class TrajectoryStore {
 public:
  // Collects the trajectories of `frames` (in frame order).
  void build(const std::vector<MeshFrame>& frames, const std::vector<GenerationJoin>& joins);
  // Smooths every run of consecutive frames of each trajectory and writes it back to `frames`;
  // frames marked in `pinned` keep their positions.
  void smooth(const TrajectorySmoother& smoother, const std::vector<uint8_t>& pinned,
              std::vector<MeshFrame>& frames) const;
  size_t size() const { return tracks_.size(); }

 private:
  struct Sample {
    uint32_t frame, node;
  };
  std::unordered_map<uint64_t, std::vector<Sample>> tracks_;
};

}  // namespace retexture
