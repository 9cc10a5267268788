// SPDX-License-Identifier: GPL-3.0-or-later
// ClipRetexturerImpl: the offline passes (per key frame: track forward, track backward, smooth;
// then one render pass).
#pragma once

#include <memory>
#include <vector>

#include "engine/frame_copy.hpp"
#include "engine/propagation.hpp"
#include "retexture/clip_retexturer.hpp"

namespace retexture {

class ClipRetexturerImpl {
 public:
  explicit ClipRetexturerImpl(const ClipConfig& config);
  const Status& error() const { return error_; }
  Status run(ClipFrames& frames, ClipOutput& out, const ClipProgressFn& progress);
  const std::vector<FrameStats>& stats() const { return stats_; }
  // The recorded (smoothed) mesh of every frame of the last run: 0 = the key frame's
  // propagation, then one per extra key frame.
  const std::vector<MeshFrame>& states(size_t propagation = 0) const {
    return propagations_[propagation].states;
  }

 private:
  Status runPasses(ClipFrames& frames, ClipOutput& out, const ClipProgressFn& progress);
  Status propagate(Propagation& p, ClipFrames& frames, const ClipProgressFn& progress);
  // Tracks frames from p.keyFrame stepping by `step` until `end` (exclusive), recording each.
  Status trackPass(Propagation& p, ClipFrames& frames, ClipPass pass, int64_t end, int step,
                   const ClipProgressFn& progress);
  // An extra key frame: its coordinates continue those of the propagations before it.
  Status align(size_t index, ClipFrames& frames);
  // Look-ahead: every node's trajectory smoothed over both passes, the key frame kept.
  void smoothTrajectories(Propagation& p);
  Status renderPass(ClipFrames& frames, ClipOutput& out, const ClipProgressFn& progress);
  void renderFrame(uint64_t index, FrameView& frame, FrameStats& stats);
  // The key frame's outcome: an error a user can act on when the region could not be set up.
  Status keyFrameStatus(const FrameStats& stats, uint64_t key) const;

  ClipConfig config_;
  Status error_;
  std::vector<Propagation> propagations_;
  std::vector<std::vector<double>> weights_;  // per propagation, per frame (seams)
  std::vector<UvMap> seen_;                   // per propagation: this frame's warped map
  UvMap merged_;
  std::vector<FrameStats> stats_;
  FrameCopy output_, overlay_;
};

}  // namespace retexture
