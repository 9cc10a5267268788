// SPDX-License-Identifier: GPL-3.0-or-later
// RealTable: fixed columns, "-" where a value was not measured.
#include "real_table.hpp"

#include <cstdio>
#include <fstream>

#include "table_number.hpp"

namespace retexture::bench {

void RealTable::printMarkdown(const std::vector<RealResult>& rows, std::ostream& out) {
  out << "| clip | config | size, frames | loop median / p90 px (decoded) | lost / reacq / re-key"
         " | lost frames | IoU min / mean / turn | coverage max | occluder textured max | ms/frame"
         " own size | 720p tracking ms mean / p99 / max | 720p visibility ms | 720p total ms |\n";
  out << "| --- | --- | --- | --- | --- | ---: | --- | ---: | ---: | ---: | --- | --- | --- |\n";
  for (const RealResult& r : rows) {
    if (!r.error.empty()) {
      out << "| " << r.clip << " | " << r.config << " | error: " << r.error
          << " | | | | | | | | | | |\n";
      continue;
    }
    const double occ = r.occluderMax();
    out << "| " << r.clip << " | " << r.config << " | " << r.width << "x" << r.height << ", "
        << r.frames << " | " << tableNumber(r.loopMedian) << " / " << tableNumber(r.loopP90) << " ("
        << tableNumber(100 * r.loopMeasured, "%.0f") << "%) | " << r.lost << " / " << r.reacquired
        << " / " << r.rekeys << " | " << r.lostFrames << " | " << tableNumber(r.iouMin()) << " / "
        << tableNumber(r.iouMean()) << " / " << tableNumber(r.iouAt(r.frames - 1)) << " | "
        << tableNumber(r.coverageMax()) << " | "
        << (occ < 0 ? "-" : tableNumber(100 * occ, "%.1f%%")) << " | "
        << tableNumber(r.nativeTotalMs, "%.1f") << " | " << r.timing.cell("tracking") << " | "
        << r.timing.cell("visibility") << " | " << r.timing.cell("total") << " |\n";
  }
}

Status RealTable::writeCsv(const std::vector<RealResult>& rows, const std::string& dir) {
  std::ofstream clips(dir + "/real.csv"), frames(dir + "/real_frames.csv");
  if (!clips || !frames) return Status::error("cannot write CSV files into " + dir);
  clips << "clip,config,width,height,frames,loop_median_px,loop_p90_px,loop_measured,lost,"
           "reacquired,rekeys,lost_frames,iou_min,iou_mean,iou_turn,coverage_max,occluder_max,"
           "native_total_ms,timing_width,timing_height";
  for (const std::string& s : StageTiming::stages())
    clips << "," << s << "_mean," << s << "_p99," << s << "_max";
  clips << ",error\n";
  frames << "clip,config,frame,iou,coverage_ratio,occluder_textured\n";
  for (const RealResult& r : rows) {
    clips << r.clip << "," << r.config << "," << r.width << "," << r.height << "," << r.frames
          << "," << r.loopMedian << "," << r.loopP90 << "," << r.loopMeasured << "," << r.lost
          << "," << r.reacquired << "," << r.rekeys << "," << r.lostFrames << "," << r.iouMin()
          << "," << r.iouMean() << "," << r.iouAt(r.frames - 1) << "," << r.coverageMax() << ","
          << r.occluderMax() << "," << r.nativeTotalMs << "," << r.timingWidth << ","
          << r.timingHeight;
    for (const std::string& s : StageTiming::stages()) {
      const StageTiming::Summary t = r.timing.summary(s);
      clips << "," << t.mean << "," << t.p99 << "," << t.max;
    }
    clips << ",\"" << r.error << "\"\n";
    for (const RealResult::Ref& f : r.refs)
      frames << r.clip << "," << r.config << "," << f.frame << "," << f.score.iou << ","
             << f.score.coverageRatio << "," << f.score.occluderTextured << "\n";
  }
  return Status::success();
}

}  // namespace retexture::bench
