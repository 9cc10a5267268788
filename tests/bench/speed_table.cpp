// SPDX-License-Identifier: GPL-3.0-or-later
// SpeedTable: fixed columns, "-" where a value was not measured.
#include "speed_table.hpp"

#include <cstdio>
#include <fstream>

#include "table_number.hpp"

namespace retexture::bench {

namespace {

double ratio(double a, double b) {
  return a >= 0 && b > 0 ? a / b : -1;
}

std::string head(const SpeedRow& r) {
  return "| " + r.source + (r.real ? "" : " (rendered)") + " | " + std::to_string(r.width) + "x" +
         std::to_string(r.height) + " | " + std::to_string(r.threads) + " | ";
}

void summary(const std::vector<SpeedRow>& rows, std::ostream& out) {
  out << "| clip | size | threads | frames (tracked) | nodes | total ms mean / p99 / max | key "
         "frame ms"
         " | max ms, all frames | floor ms | DIS-fast ms | total / floor | total / DIS"
         " | speedup 1 -> 2 threads | allocations / frame after key, mean / max | KiB / frame |\n";
  out << "| --- | --- | ---: | --- | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | "
         "--- "
         "| ---: |\n";
  for (const SpeedRow& r : rows) {
    if (!r.error.empty()) {
      out << head(r) << "error: " << r.error << " | | | | | | | | | | | |\n";
      continue;
    }
    const double total = r.totalMean();
    const std::string allocs =
        r.allocCounted ? tableNumber(r.allocMean, "%.1f") + " / " + std::to_string(r.allocMax)
                       : "-";
    out << head(r) << r.frames << " (" << r.timing.frames() << ") | "
        << tableNumber(r.nodesMean, "%.0f") << " | " << r.timing.cell("total") << " | "
        << tableNumber(r.keyMs, "%.1f") << " | " << tableNumber(r.maxAllMs, "%.1f") << " | "
        << tableNumber(r.floorMs) << " | " << tableNumber(r.disMs) << " | "
        << tableNumber(ratio(total, r.floorMs), "%.1f") << " | "
        << tableNumber(ratio(total, r.disMs)) << " | " << tableNumber(SpeedTable::speedup(rows, r))
        << " | " << allocs << " | "
        << tableNumber(r.allocCounted ? r.allocBytesMean / 1024 : -1, "%.0f") << " |\n";
  }
}

void stages(const std::vector<SpeedRow>& rows, std::ostream& out) {
  out << "| clip | size | threads |";
  for (const std::string& s : StageTiming::stages())
    if (s != "total") out << " " << s << " |";
  out << "\n| --- | --- | ---: |";
  for (size_t i = 1; i < StageTiming::stages().size(); ++i) out << " --- |";
  out << "\n";
  for (const SpeedRow& r : rows) {
    if (!r.error.empty()) continue;
    out << head(r);
    for (const std::string& s : StageTiming::stages())
      if (s != "total") out << r.timing.cell(s) << " | ";
    out << "\n";
  }
}
}  // namespace

double SpeedTable::speedup(const std::vector<SpeedRow>& rows, const SpeedRow& row) {
  if (row.threads == 1) return -1;
  for (const SpeedRow& r : rows)
    if (r.threads == 1 && r.source == row.source && r.width == row.width &&
        r.height == row.height && r.error.empty())
      return ratio(r.totalMean(), row.totalMean());
  return -1;
}

void SpeedTable::printMarkdown(const std::vector<SpeedRow>& rows, std::ostream& out) {
  summary(rows, out);
  out << "\nPer stage, tracked frames, ms mean / p99 / max:\n\n";
  stages(rows, out);
}

Status SpeedTable::writeCsv(const std::vector<SpeedRow>& rows, const std::string& path) {
  std::ofstream csv(path);
  if (!csv) return Status::error("cannot write " + path);
  csv << "clip,real,width,height,threads,frames,tracked,untracked,nodes_mean";
  for (const std::string& s : StageTiming::stages())
    csv << "," << s << "_mean," << s << "_p99," << s << "_max";
  csv << ",key_ms,max_all_ms,floor_ms,dis_ms,total_over_floor,total_over_dis,speedup,"
         "alloc_mean,alloc_max,alloc_bytes_mean,error\n";
  for (const SpeedRow& r : rows) {
    csv << r.source << "," << r.real << "," << r.width << "," << r.height << "," << r.threads << ","
        << r.frames << "," << r.timing.frames() << "," << r.untracked << "," << r.nodesMean;
    for (const std::string& s : StageTiming::stages()) {
      const StageTiming::Summary t = r.timing.summary(s);
      csv << "," << t.mean << "," << t.p99 << "," << t.max;
    }
    const double total = r.totalMean();
    csv << "," << r.keyMs << "," << r.maxAllMs << "," << r.floorMs << "," << r.disMs << ","
        << ratio(total, r.floorMs) << "," << ratio(total, r.disMs) << "," << speedup(rows, r) << ","
        << r.allocMean << "," << (r.allocCounted ? double(r.allocMax) : -1.0) << ","
        << r.allocBytesMean << ",\"" << r.error << "\"\n";
  }
  return Status::success();
}

}  // namespace retexture::bench
