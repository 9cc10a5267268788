// SPDX-License-Identifier: GPL-3.0-or-later
// StageTiming: mean, p99 and max per engine stage over a clip, from FrameStats::us.
#pragma once

#include <string>
#include <vector>

#include "retexture/frame_stats.hpp"

namespace retexture::bench {

class StageTiming {
 public:
  struct Summary {
    double mean = 0, p99 = 0, max = 0;  // ms
  };
  // The stages reported, in order; "tracking" = pyramid + track + stabilize + anchor.
  static const std::vector<std::string>& stages();
  void add(const FrameStats& stats);  // frames that were not tracked (key, lost) are skipped
  Summary summary(const std::string& stage) const;
  // "mean / p99 / max" in ms for a table, "-" without tracked frames.
  std::string cell(const std::string& stage) const;
  size_t frames() const { return samples_.empty() ? 0 : samples_[0].size(); }

 private:
  std::vector<std::vector<double>> samples_;  // per stage, ms
};

}  // namespace retexture::bench
