// SPDX-License-Identifier: GPL-3.0-or-later
// ResultTable: prints bench rows as a fixed-width table and writes them as CSV.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "bench_row.hpp"
#include "retexture/status.hpp"

namespace retexture::bench {

class ResultTable {
 public:
  static void print(const std::vector<BenchRow>& rows, std::ostream& out);
  // One line per row (summary) and one per row and frame (per-frame metrics).
  static Status writeCsv(const std::vector<BenchRow>& rows, const std::string& path);
  static Status writeFramesCsv(const std::vector<BenchRow>& rows, const std::string& path);
  // The table as GitHub markdown, for docs/benchmarks.md.
  static void printMarkdown(const std::vector<BenchRow>& rows, std::ostream& out);
  // Rows whose scene has occluders or returning surface (the hard scenes, arm): occluder pixels
  // textured (max and mean %) and the drift of the returning surface (mean of the per-frame
  // median and p90, the worst and the last frame's median).
  static void printSurfaceEvents(const std::vector<BenchRow>& rows, std::ostream& out);
  static void printSurfaceEventsMarkdown(const std::vector<BenchRow>& rows, std::ostream& out);
};

}  // namespace retexture::bench
