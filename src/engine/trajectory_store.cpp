// SPDX-License-Identifier: GPL-3.0-or-later
// TrajectoryStore: trajectories keyed by (generation, node id), split where a node was not seen.
#include "engine/trajectory_store.hpp"

namespace retexture {

void TrajectoryStore::build(const std::vector<MeshFrame>& frames,
                            const std::vector<GenerationJoin>& joins) {
  tracks_.clear();
  for (size_t f = 0; f < frames.size(); ++f) {
    const MeshFrame& m = frames[f];
    if (!m.tracked || !m.topology) continue;
    const std::vector<int>& ids = m.topology->ids;
    for (size_t n = 0; n < m.positions.size() && n < ids.size(); ++n) {
      uint32_t generation = m.generation;
      for (const GenerationJoin& j : joins)
        if (j.from == generation && j.ids.count(ids[n])) generation = j.to;
      const uint64_t key = (uint64_t(generation) << 32) | uint32_t(ids[n]);
      tracks_[key].push_back({uint32_t(f), uint32_t(n)});
    }
  }
}

void TrajectoryStore::smooth(const TrajectorySmoother& smoother, const std::vector<uint8_t>& pinned,
                             std::vector<MeshFrame>& frames) const {
  std::vector<cv::Point2f> run;
  std::vector<uint8_t> runPinned;
  for (const auto& entry : tracks_) {
    const std::vector<Sample>& track = entry.second;
    for (size_t begin = 0; begin < track.size();) {
      size_t end = begin + 1;
      while (end < track.size() && track[end].frame == track[end - 1].frame + 1) ++end;
      run.clear();
      runPinned.clear();
      for (size_t k = begin; k < end; ++k) {
        run.push_back(frames[track[k].frame].positions[track[k].node]);
        runPinned.push_back(track[k].frame < pinned.size() ? pinned[track[k].frame] : 0);
      }
      smoother.smooth(run, runPinned);
      for (size_t k = begin; k < end; ++k)
        frames[track[k].frame].positions[track[k].node] = run[k - begin];
      begin = end;
    }
  }
}

}  // namespace retexture
