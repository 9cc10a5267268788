// SPDX-License-Identifier: GPL-3.0-or-later
// The bench's own parts: loop closure, the DIS baseline, the table/CSV and the plot.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "drift_plot.hpp"
#include "flow_method.hpp"
#include "generator/scene_renderer.hpp"
#include "loop_check.hpp"
#include "metrics/clip_runner.hpp"
#include "metrics/static_paste.hpp"
#include "result_table.hpp"
#include "speed_table.hpp"

using namespace retexture;
using namespace retexture::bench;

namespace {
BenchRow row(const std::string& method, double drift, bool measured) {
  BenchRow r;
  r.scene = "panel";
  r.width = 640;
  r.height = 480;
  r.frames = 3;
  r.measured = measured;
  r.result.name = method;
  r.result.metrics.driftMedianMean = drift;
  for (int i = 0; i < 3; ++i) {
    metrics::FrameMetrics f;
    f.index = i;
    f.driftMedian = drift * i;
    r.result.metrics.frames.push_back(f);
  }
  return r;
}
SpeedRow speedRow(int threads, double totalMs) {
  SpeedRow r;
  r.source = "vest", r.real = true, r.width = 1280, r.height = 720, r.threads = threads;
  r.frames = 3, r.floorMs = 2, r.disMs = 8, r.nodesMean = 400;
  for (int i = 0; i < 2; ++i) {
    FrameStats s;
    s.state = EngineState::Tracking;
    s.us.total = static_cast<int64_t>(totalMs * 1000);
    r.timing.add(s);
  }
  return r;
}
}  // namespace

TEST(LoopCheck, AStillClipClosesExactly) {
  synth::SceneConfig c;
  c.noiseSigma = 0;
  synth::SceneRenderer renderer(c);
  const synth::ClipFrame f = renderer.render(0);
  const std::vector<cv::Mat3b> frames(6, f.image);
  const LoopCheck::Result r = LoopCheck::run(frames, f.mask, {});
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_GT(r.measured, 0.5);
  EXPECT_LT(r.medianPx, 0.3);
  EXPECT_LT(r.meanAbsDiff, 1.0);
}

TEST(LoopCheck, RejectsAMismatchedMask) {
  const std::vector<cv::Mat3b> frames(2, cv::Mat3b(48, 64, cv::Vec3b(1, 2, 3)));
  EXPECT_FALSE(LoopCheck::run(frames, cv::Mat1b(10, 10, uchar(255)), {}).error.empty());
}

TEST(FlowBaseline, TracksThePanelFarBetterThanStaticPaste) {
  synth::SceneConfig c;
  c.frames = 20;
  metrics::ClipRunner runner(c);
  runner.add(std::make_unique<FlowMethod>());
  runner.add(std::make_unique<metrics::StaticPaste>());
  ASSERT_TRUE(runner.run());
  const double flow = runner.results()[0].metrics.driftMedianMean;
  const double still = runner.results()[1].metrics.driftMedianMean;
  EXPECT_GT(still, 10.0);
  EXPECT_LT(flow, still / 4);
  EXPECT_GT(runner.results()[0].metrics.iouMin, 0.7);  // its outline erodes about 1% a frame
}

TEST(ResultTable, PrintsAndWritesEveryRow) {
  const std::vector<BenchRow> rows = {row("engine", 1.25, true), row("engine", 0, false)};
  std::ostringstream text;
  ResultTable::print(rows, text);
  EXPECT_NE(text.str().find("drift.med"), std::string::npos);
  EXPECT_NE(text.str().find("1.25"), std::string::npos);
  const std::string path = ::testing::TempDir() + "retexture_bench_rows.csv";
  ASSERT_TRUE(ResultTable::writeCsv(rows, path));
  std::ifstream in(path);
  std::string header, first, second, extra;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, second);
  EXPECT_FALSE(static_cast<bool>(std::getline(in, extra)));
  EXPECT_EQ(header.rfind("scene,method,res,n,drift.med", 0), 0u);
  EXPECT_EQ(first.rfind("panel,engine,640x480,3,1.25,", 0), 0u);
  EXPECT_EQ(second.rfind("panel,engine,640x480,3,-,", 0), 0u);  // speed-only: no drift
  in.close();
  std::remove(path.c_str());
}

TEST(DriftPlot, DrawsOneLinePerMeasuredMethod) {
  const std::vector<BenchRow> rows = {row("engine", 4, true), row("static", 8, true)};
  const cv::Mat3b img = DriftPlot::draw(rows, "panel", 640, 480);
  ASSERT_FALSE(img.empty());
  int blue = 0, red = 0;  // the first two line colours
  for (const cv::Vec3b& p : img) {
    blue += p == cv::Vec3b(200, 90, 20);
    red += p == cv::Vec3b(40, 40, 220);
  }
  EXPECT_GT(blue, 50);
  EXPECT_GT(red, 50);
  EXPECT_EQ(DriftPlot::tile({img, img, img}).size(), cv::Size(2 * img.cols, 2 * img.rows));
}

TEST(SpeedTable, ReadsTheRatiosAndTheSpeedupOffOneRow) {
  const std::vector<SpeedRow> rows = {speedRow(1, 12), speedRow(2, 6)};
  EXPECT_LT(SpeedTable::speedup(rows, rows[0]), 0);  // the one-thread row has none
  EXPECT_DOUBLE_EQ(SpeedTable::speedup(rows, rows[1]), 2.0);
  std::ostringstream md;
  SpeedTable::printMarkdown(rows, md);
  // 400 nodes; total / floor 3.0, total / DIS 0.75, speedup 2.00 on the two-thread row.
  EXPECT_NE(md.str().find("| 1280x720 | 2 | 3 (2) | 400 | 6.00 / 6.00 / 6.0 | - | - | 2.00 | 8.00 "
                          "| 3.0 | 0.75 | 2.00 |"),
            std::string::npos)
      << md.str();
  const std::string path = ::testing::TempDir() + "retexture_speed_rows.csv";
  ASSERT_TRUE(SpeedTable::writeCsv(rows, path));
  std::ifstream in(path);
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(
      header.rfind(
          "clip,real,width,height,threads,frames,tracked,untracked,nodes_mean,pyramid_mean", 0),
      0u);
  EXPECT_EQ(first.rfind("vest,1,1280,720,1,3,2,0,400,", 0), 0u);
  in.close();
  std::remove(path.c_str());
}
