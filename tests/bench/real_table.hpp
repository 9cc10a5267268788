// SPDX-License-Identifier: GPL-3.0-or-later
// RealTable: the real-clip bench's markdown table and CSV files.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "real_result.hpp"
#include "retexture/status.hpp"

namespace retexture::bench {

class RealTable {
 public:
  static void printMarkdown(const std::vector<RealResult>& rows, std::ostream& out);
  // real.csv: one line per clip; real_frames.csv: one per clip and reference frame.
  static Status writeCsv(const std::vector<RealResult>& rows, const std::string& dir);
};

}  // namespace retexture::bench
