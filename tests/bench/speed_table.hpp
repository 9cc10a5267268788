// SPDX-License-Identifier: GPL-3.0-or-later
// SpeedTable: `retexture-bench --speed` as markdown (summary with the ratios, stages) and CSV.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "retexture/status.hpp"
#include "speed_row.hpp"

namespace retexture::bench {

class SpeedTable {
 public:
  // The summary (total, key frame, floor, DIS, ratios, speedup, allocations), then the stages.
  static void printMarkdown(const std::vector<SpeedRow>& rows, std::ostream& out);
  // One line per row: every stage's mean, p99 and max and the summary's columns.
  static Status writeCsv(const std::vector<SpeedRow>& rows, const std::string& path);
  // The total mean of the one-thread row over this row's, for the same clip and size; -1 if none.
  static double speedup(const std::vector<SpeedRow>& rows, const SpeedRow& row);
};

}  // namespace retexture::bench
