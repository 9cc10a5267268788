// SPDX-License-Identifier: GPL-3.0-or-later
// ClipRetexturerImpl: the offline passes (track forward, track backward, smooth, render).
#pragma once

#include <memory>
#include <vector>

#include "engine/engine_impl.hpp"
#include "engine/frame_copy.hpp"
#include "engine/mesh_frame.hpp"
#include "retexture/clip_retexturer.hpp"

namespace retexture {

class ClipRetexturerImpl {
 public:
  explicit ClipRetexturerImpl(const ClipConfig& config);
  const Status& error() const { return error_; }
  Status run(ClipFrames& frames, ClipOutput& out, const ClipProgressFn& progress);
  const std::vector<FrameStats>& stats() const { return stats_; }
  // The recorded (smoothed) mesh of every frame of the last run, for tests.
  const std::vector<MeshFrame>& states() const { return states_; }

 private:
  Status runPasses(ClipFrames& frames, ClipOutput& out, const ClipProgressFn& progress);
  // Tracks frames from `first` stepping by `step` until `end` (exclusive), recording each one.
  // The first frame is the key frame; record = false keeps what another pass recorded there.
  Status trackPass(ClipFrames& frames, ClipPass pass, uint64_t first, int64_t end, int step,
                   const ClipProgressFn& progress);
  Status renderPass(ClipFrames& frames, ClipOutput& out, const ClipProgressFn& progress);
  // The key frame's outcome: an error a user can act on when the region could not be set up.
  Status keyFrameStatus(const FrameStats& stats) const;

  ClipConfig config_;
  Status error_;
  std::unique_ptr<EngineImpl> engine_;
  std::vector<MeshFrame> states_;
  std::vector<FrameStats> stats_;
  FrameCopy output_, overlay_;
};

}  // namespace retexture
