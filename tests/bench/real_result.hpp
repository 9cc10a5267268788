// SPDX-License-Identifier: GPL-3.0-or-later
// RealResult: what the real-clip bench measured on one clip with one engine configuration.
#pragma once

#include <string>
#include <vector>

#include "mask_score.hpp"
#include "stage_timing.hpp"

namespace retexture::bench {

struct RealResult {
  std::string clip, config, error;
  int width = 0, height = 0, frames = 0;
  double loopMedian = -1, loopP90 = -1, loopMeasured = 0;  // px, px, fraction of the key region
  int lost = 0, reacquired = 0, rekeys = 0;  // events over the palindrome; re-key = Initialised
  int lostFrames = 0;                        // forward frames not in Tracking
  struct Ref {
    int frame = 0;
    MaskScore score;
  };
  std::vector<Ref> refs;     // forward half, every frame with a reference mask
  double nativeTotalMs = 0;  // mean engine ms per frame at the clip's own size
  int timingWidth = 0, timingHeight = 0;
  StageTiming timing;  // the clip scaled to 1280x720's pixel count

  double iouMin() const;
  double iouMean() const;
  double iouAt(int frame) const;  // -1 without a reference there
  double coverageMax() const;
  double occluderMax() const;  // -1 when no reference frame has an occluder
};

}  // namespace retexture::bench
