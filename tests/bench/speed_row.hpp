// SPDX-License-Identifier: GPL-3.0-or-later
// SpeedRow: one clip at one size and thread count in `retexture-bench --speed`.
#pragma once

#include <cstdint>
#include <string>

#include "stage_timing.hpp"

namespace retexture::bench {

struct SpeedRow {
  std::string source, error;  // a real clip's or a rendered scene's name
  bool real = false;
  int width = 0, height = 0, frames = 0, threads = 0;
  int untracked = 0;
  double nodesMean = -1;  // mesh nodes per tracked frame (the processing resolution keeps it flat)
                          // // frames after the key frame that were not tracked (lost, reacquired)
  StageTiming timing;     // tracked frames only
  double keyMs = -1;      // the key frame's total
  double maxAllMs = -1;   // the largest total over every frame, key and reacquire frames included
  double floorMs = -1;    // mean warp + composite of the key frame's mesh, no motion
  double disMs = -1;      // mean DIS-fast flow, previous -> current luma
  double allocMean = -1, allocBytesMean = -1;  // heap allocations per frame after the key frame
  uint64_t allocMax = 0;
  bool allocCounted = false;  // false: no malloc hook in this build

  double totalMean() const { return timing.frames() ? timing.summary("total").mean : -1; }
};

}  // namespace retexture::bench
