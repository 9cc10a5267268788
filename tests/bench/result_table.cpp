// SPDX-License-Identifier: GPL-3.0-or-later
// ResultTable: column layout shared by the text, markdown and CSV forms.
#include "result_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

namespace retexture::bench {

namespace {

struct Column {
  const char* title;
  int width;
};

// Every column, in order; value() fills them for a row ("-" where not applicable).
const Column kColumns[] = {
    {"scene", 18},    {"method", 13},  {"res", 9},      {"n", 3},       {"drift.med", 9},
    {"drift.p90", 9}, {"last.med", 8}, {"last.p90", 8}, {"iou.min", 7}, {"iou.mean", 8},
    {"jitter", 6},    {"meas%", 5},    {"ms.total", 8}, {"pyr", 6},     {"track", 6},
    {"stab", 6},      {"anchor", 6},   {"vis", 6},      {"warp", 6},    {"comp", 6},
    {"init", 7},      {"nodes", 5},    {"cut.ms", 6},   {"loop", 5},
};
constexpr int kCount = sizeof(kColumns) / sizeof(kColumns[0]);

std::string num(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}
std::string ms(int64_t us) {
  return num(us / 1000.0, 2);
}

std::vector<std::string> values(const BenchRow& r) {
  const metrics::ClipMetrics& m = r.result.metrics;
  const StageTimes& t = r.result.meanUs;
  const bool q = r.measured && r.result.error.empty();
  const bool e = r.engine && r.result.error.empty();
  const std::string dash = "-";
  std::vector<std::string> v = {
      r.scene,
      r.result.name,
      std::to_string(r.width) + "x" + std::to_string(r.height),
      std::to_string(r.frames),
      q ? num(m.driftMedianMean, 2) : dash,
      q ? num(m.driftP90Mean, 2) : dash,
      q ? num(m.driftMedianLast, 2) : dash,
      q ? num(m.driftP90Last, 2) : dash,
      q ? num(m.iouMin, 3) : dash,
      q ? num(m.iouMean, 3) : dash,
      q ? num(m.jitterMean, 2) : dash,
      q ? num(100 * m.measuredMean, 0) : dash,
      r.result.error.empty() ? ms(t.total) : dash,
      e ? ms(t.pyramid) : dash,
      e ? ms(t.track) : dash,
      e ? ms(t.stabilize) : dash,
      e ? ms(t.anchor) : dash,
      e ? ms(t.visibility) : dash,
      e ? ms(t.warp) : dash,
      e ? ms(t.composite) : dash,
      r.result.error.empty() ? ms(r.result.initUs) : dash,
      e ? num(r.result.nodes, 0) : dash,
      e ? num(r.result.cutUs / 1000.0, 2) : dash,
      r.loopError >= 0 ? num(r.loopError, 2) : dash,
  };
  return v;
}

const Column kEventColumns[] = {
    {"scene", 18},  {"method", 13}, {"occl.max%", 9}, {"occl.mean%", 10}, {"occl.n", 6},
    {"ret.med", 7}, {"ret.p90", 7}, {"ret.worst", 9}, {"ret.last", 8},    {"ret.n", 5},
};
constexpr int kEventCount = sizeof(kEventColumns) / sizeof(kEventColumns[0]);

bool hasEvents(const BenchRow& r) {
  const metrics::ClipMetrics& m = r.result.metrics;
  return r.measured && r.result.error.empty() && (m.occludedFrames > 0 || m.returnedFrames > 0);
}

std::vector<std::string> eventValues(const BenchRow& r) {
  const metrics::ClipMetrics& m = r.result.metrics;
  return {r.scene,
          r.result.name,
          num(100 * m.occluderTexturedMax, 2),
          num(100 * m.occluderTexturedMean, 2),
          std::to_string(m.occludedFrames),
          num(m.returnedMedianMean, 2),
          num(m.returnedP90Mean, 2),
          num(m.returnedMedianMax, 2),
          num(m.returnedMedianLast, 2),
          std::to_string(m.returnedFrames)};
}

using ValuesOf = std::vector<std::string> (*)(const BenchRow&);
using Keep = bool (*)(const BenchRow&);
bool everyRow(const BenchRow&) {
  return true;
}

// A fixed-width table of the kept rows; `errors` adds each failed row's message below it.
void printFixed(const Column* columns, int count, const std::vector<BenchRow>& rows,
                ValuesOf valuesOf, Keep keep, bool errors, std::ostream& out) {
  char cell[64];
  std::string line;
  for (int i = 0; i < count; ++i) {
    std::snprintf(cell, sizeof cell, "%*s ", columns[i].width, columns[i].title);
    line += cell;
  }
  out << line << "\n" << std::string(line.size() - 1, '-') << "\n";
  for (const BenchRow& r : rows) {
    if (!keep(r)) continue;
    const std::vector<std::string> v = valuesOf(r);
    line.clear();
    for (int i = 0; i < count; ++i) {
      std::snprintf(cell, sizeof cell, i < 2 ? "%-*s " : "%*s ", columns[i].width, v[i].c_str());
      line += cell;
    }
    out << line << "\n";
    if (errors && !r.result.error.empty()) out << "    error: " << r.result.error << "\n";
  }
}

void printMarkdownTable(const Column* columns, int count, const std::vector<BenchRow>& rows,
                        ValuesOf valuesOf, Keep keep, std::ostream& out) {
  out << "|";
  for (int i = 0; i < count; ++i) out << " " << columns[i].title << " |";
  out << "\n|";
  for (int i = 0; i < count; ++i) out << (i < 2 ? " --- |" : " ---: |");
  out << "\n";
  for (const BenchRow& r : rows) {
    if (!keep(r)) continue;
    out << "|";
    for (const std::string& s : valuesOf(r)) out << " " << s << " |";
    out << "\n";
  }
}

}  // namespace

void ResultTable::printSurfaceEvents(const std::vector<BenchRow>& rows, std::ostream& out) {
  if (std::none_of(rows.begin(), rows.end(), hasEvents)) return;
  out << "\noccluders and returning surface (occl = occluder pixels textured, n = frames with "
         "occluder; ret = drift of the surface that was out of view and came back, n = frames):\n";
  printFixed(kEventColumns, kEventCount, rows, eventValues, hasEvents, false, out);
}

void ResultTable::printSurfaceEventsMarkdown(const std::vector<BenchRow>& rows, std::ostream& out) {
  printMarkdownTable(kEventColumns, kEventCount, rows, eventValues, hasEvents, out);
}

void ResultTable::print(const std::vector<BenchRow>& rows, std::ostream& out) {
  printFixed(kColumns, kCount, rows, values, everyRow, true, out);
}

void ResultTable::printMarkdown(const std::vector<BenchRow>& rows, std::ostream& out) {
  printMarkdownTable(kColumns, kCount, rows, values, everyRow, out);
}

Status ResultTable::writeCsv(const std::vector<BenchRow>& rows, const std::string& path) {
  std::ofstream f(path);
  if (!f) return Status::error("cannot write " + path);
  for (int i = 0; i < kCount; ++i) f << (i ? "," : "") << kColumns[i].title;
  f << ",error\n";
  for (const BenchRow& r : rows) {
    const std::vector<std::string> v = values(r);
    for (int i = 0; i < kCount; ++i) f << (i ? "," : "") << v[i];
    f << ",\"" << r.result.error << "\"\n";
  }
  return f ? Status::success() : Status::error("cannot write " + path);
}

Status ResultTable::writeFramesCsv(const std::vector<BenchRow>& rows, const std::string& path) {
  std::ofstream f(path);
  if (!f) return Status::error("cannot write " + path);
  f << "scene,method,res,frame,drift_median,drift_p90,iou,jitter,measured,occluder_textured,"
       "returned_median,returned_p90\n";
  for (const BenchRow& r : rows) {
    if (!r.measured) continue;
    for (const metrics::FrameMetrics& m : r.result.metrics.frames)
      f << r.scene << "," << r.result.name << "," << r.width << "x" << r.height << "," << m.index
        << "," << num(m.driftMedian, 3) << "," << num(m.driftP90, 3) << "," << num(m.iou, 4) << ","
        << num(m.jitter, 3) << "," << num(m.measured, 3) << "," << num(m.occluderTextured, 4) << ","
        << num(m.returnedMedian, 3) << "," << num(m.returnedP90, 3) << "\n";
  }
  return f ? Status::success() : Status::error("cannot write " + path);
}

}  // namespace retexture::bench
