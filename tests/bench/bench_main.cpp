// SPDX-License-Identifier: GPL-3.0-or-later
// retexture-bench: drift, coverage, jitter and speed of the engine and baselines on ground-truth
// clips; also loop closure (palindrome) for real clips with --palindrome.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "bench_row.hpp"
#include "core_bench.hpp"
#include "drift_plot.hpp"
#include "engine_method.hpp"
#include "flow_method.hpp"
#include "keep_freed_memory.hpp"
#include "key_frame_stall.hpp"
#include "look_meter.hpp"
#include "loop_check.hpp"
#include "metrics/clip_runner.hpp"
#include "metrics/perfect_tracker.hpp"
#include "metrics/static_paste.hpp"
#include "real_bench.hpp"
#include "result_table.hpp"
#include "shape_bench.hpp"
#include "speed_bench.hpp"

using namespace retexture;
using namespace retexture::bench;
namespace fs = std::filesystem;

namespace {

struct Options {
  bool quick = false;
  bool speed = true;  // 1280x720 and 1920x1080 rows
  bool loop = true;   // palindrome loop closure for the engine at 640x480
  int frames = 0;     // 0: each scene's own length (90; turn-back 120)
  bool look = true;   // shading, outline, shimmer and render cost (issue 20)
  bool lookOnly = false;
  bool costOnly = false;     // only the look's cost rows
  bool shapeOnly = false;    // only the RotoTexture rows (shape.md)
  std::string shapePicture;  // write the Poisson vs spring picture there and stop
  std::string shapePart;     // --shape-part jitter|cost|distortion: only those rows
  int speedFrames = 30;
  uint64_t seed = 1;
  double sceneSpeed = 1.0;  // 0: a still subject (only the sensor noise changes)
  std::string out = "bench-out";
  std::vector<synth::SceneKind> scenes = synth::allScenes();
  std::string palindrome, mask, texture;  // one real clip's loop closure
  bool real = false;                      // --real: the clips of tests/real/clips.txt
  bool speedBench = false;                // --speed: the real-time table (issue 16)
  bool scenesGiven = false;
  bool cores = false;  // --cores: with --real, 1 vs 2 threads per stage
  bool outGiven = false, framesGiven = false;
  RealBench::Options realOptions;
};

void usage() {
  std::printf(
      "usage: retexture-bench [--quick] [--out DIR] [--frames N] [--scenes a,b] [--seed S]\n"
      "                       [--no-speed] [--speed-frames N] [--no-loop] [--scene-speed X]\n"
      "                       [--no-look | --look-only]\n"
      "       retexture-bench --palindrome DIR --mask MASK.png [--texture TEX.png] [--frames N]\n"
      "--quick: panel, cloth-plain and cylinder at 640x480, 60 frames, no speed rows or loop.\n"
      "--scenes: names, or 'default' (the six default scenes) and 'hard' (satin, hand,\n"
      "  turn-back, exposure, h264, lookalike: the camera-like scenes, not run by default).\n"
      "--frames: default each scene's own length (90; turn-back 120).\n"
      "--scene-speed: scene time per frame (default 1; 0 = a still subject, e.g. for cut reuse).\n"
      "--look-cost-only: only the look table's cost rows.\n"
      "--shape-only: only the RotoTexture table (shape.md): key-frame distortion of "
      "mapping=poisson\n"
      "  vs spring against the true surface metric, drift with mapping=spring, and the key\n"
      "  frame's mapping cost at 1280x720.\n"
      "--shape-part jitter|cost|distortion: only the per-frame jitter, the 720p cost or the\n"
      "  key-frame distortion rows of it.\n"
      "--shape-picture FILE: the cylinder's key frame with a checker, Poisson | spring (PNG).\n"
      "--look-only: only the look table (look.md): shading error against the true shade,\n"
      "  outline coverage error, shimmer on a still 60-degree panel, and the render stage's cost\n"
      "  at 1280x720 before (guo, bilinear) and after (ratio, trilinear), in the same run.\n"
      "--palindrome: plays DIR's frame_%%04d.png (or its sorted PNGs) 0..N-1..0 and reports how\n"
      "  far frame 0's texture moved by the end (loop closure, no ground truth needed).\n"
      "       retexture-bench --real tests/real/clips.txt --cache DIR [--clips a,b] [--out DIR]\n"
      "                       [--frames N] [--no-timing] [--cores] [--engine-opt key=value ...]\n"
      "--real: loop closure, events, IoU against the committed reference masks and 720p stage\n"
      "  timings per clip (frames from tests/real/extract_clip.sh); writes real.csv,\n"
      "  real_frames.csv and sheet_<clip>.png into --out (default bench-out/real).\n"
      "       retexture-bench --speed [--real tests/real/clips.txt --cache DIR] [--clips a,b]\n"
      "                       [--scenes a,b|none] [--frames N] [--out DIR] [--engine-opt k=v]\n"
      "--speed: per stage mean / p99 / max ms, the key frame, the compositing floor (warp +\n"
      "  composite of the key frame's mesh) and DIS-fast on the same frames, at 1280x720 and\n"
      "  1920x1080 (a real clip keeps its aspect), 1 and 2 threads, and heap allocations per\n"
      "  frame after the key frame; writes speed.csv and speed.md (default bench-out/speed).\n"
      "  Frames: every extracted one of a real clip, 30 per rendered scene (--frames caps both).\n"
      "--cores: with --real, instead each stage's mean at 720p and 1080p under 1 and 2 OpenCV "
      "threads.\n"
      "--key-frame-stall (with --real): only the streaming thread's worst frame at 720p with the\n"
      "  key frame made in line (key-frame-mode=sync) and aside (async, frames paced at 30 fps),\n"
      "  the frames passed through untouched meanwhile, and the outputs' difference after it.\n"
      "--engine-opt keys: %s\n",
      EngineOptions::keys().c_str());
}

// The real-clip options; false when `a` is none of them.
bool parseReal(const std::string& a, int& i, int argc, char** argv, Options& o, bool& ok) {
  const bool more = i + 1 < argc;
  RealBench::Options& r = o.realOptions;
  if (a == "--real" && more) {
    o.real = true;
    r.list = argv[++i];
  } else if (a == "--cache" && more) {
    r.cache = argv[++i];
  } else if (a == "--cores") {
    o.cores = true;
  } else if (a == "--no-timing") {
    r.timing = false;
  } else if (a == "--key-frame-stall") {
    r.keyFrameStall = true;
  } else if (a == "--clips" && more) {
    std::stringstream list(argv[++i]);
    std::string name;
    while (std::getline(list, name, ',')) r.clips.push_back(name);
  } else if (a == "--engine-opt" && more) {
    if (Status st = r.engine.add(argv[++i]); !st) {
      std::fprintf(stderr, "%s\n", st.message().c_str());
      ok = false;
    }
  } else {
    return false;
  }
  return true;
}

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    bool ok = true;
    if (parseReal(a, i, argc, argv, o, ok)) {
      if (!ok) return false;
    } else if (a == "--speed") {
      o.speedBench = true;
    } else if (a == "--quick") {
      o.quick = true;
    } else if (a == "--no-speed") {
      o.speed = false;
    } else if (a == "--no-loop") {
      o.loop = false;
    } else if (a == "--no-look") {
      o.look = false;
    } else if (a == "--look-only") {
      o.lookOnly = true;
    } else if (a == "--shape-only") {
      o.shapeOnly = true;
    } else if (a == "--shape-part" && more) {
      o.shapeOnly = true;
      o.shapePart = argv[++i];
      if (o.shapePart != "jitter" && o.shapePart != "cost" && o.shapePart != "distortion") {
        std::fprintf(stderr, "--shape-part: '%s' is not jitter, cost or distortion\n",
                     o.shapePart.c_str());
        return false;
      }
    } else if (a == "--shape-picture" && more) {
      o.shapePicture = argv[++i];
    } else if (a == "--look-cost-only") {
      o.lookOnly = o.costOnly = true;
    } else if (a == "--out" && more) {
      o.out = argv[++i];
      o.outGiven = true;
    } else if (a == "--frames" && more) {
      o.frames = std::atoi(argv[++i]);
      o.framesGiven = true;
    } else if (a == "--speed-frames" && more) {
      o.speedFrames = std::atoi(argv[++i]);
    } else if (a == "--scene-speed" && more) {
      o.sceneSpeed = std::atof(argv[++i]);
    } else if (a == "--seed" && more) {
      o.seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--palindrome" && more) {
      o.palindrome = argv[++i];
    } else if (a == "--mask" && more) {
      o.mask = argv[++i];
    } else if (a == "--texture" && more) {
      o.texture = argv[++i];
    } else if (a == "--scenes" && more) {
      o.scenes.clear();
      o.scenesGiven = true;
      std::stringstream list(argv[++i]);
      std::string name;
      while (std::getline(list, name, ',')) {
        if (name == "none") continue;
        if (name == "default" || name == "hard") {
          const auto more = name == "hard" ? synth::hardScenes() : synth::allScenes();
          o.scenes.insert(o.scenes.end(), more.begin(), more.end());
          continue;
        }
        synth::SceneKind k;
        if (!synth::parseScene(name, k)) {
          std::fprintf(stderr, "unknown scene '%s'\n", name.c_str());
          return false;
        }
        o.scenes.push_back(k);
      }
    } else {
      std::fprintf(stderr, "unknown or incomplete option '%s'\n", a.c_str());
      return false;
    }
  }
  return (o.frames == 0 || o.frames >= 2) && o.speedFrames >= 2;
}

// What the incremental cut saves: the same engine rebuilding the cut's graph every frame.
std::unique_ptr<EngineMethod> cutRebuild() {
  return std::make_unique<EngineMethod>("cut-rebuild",
                                        [](EngineConfig& c) { c.visibilityReuse = false; });
}

void addMethods(metrics::ClipRunner& runner, bool accuracy) {
  if (accuracy) runner.add(std::make_unique<metrics::PerfectTracker>());
  runner.add(std::make_unique<EngineMethod>("engine"));
  runner.add(std::make_unique<EngineMethod>(
      "dense", [](EngineConfig& c) { c.tracker = TrackerKind::Dense; }));
  runner.add(std::make_unique<EngineMethod>("dense-no-occluder", [](EngineConfig& c) {
    c.tracker = TrackerKind::Dense;
    c.occluderMask = false;
  }));
  if (accuracy) runner.add(std::make_unique<metrics::StaticPaste>());
  runner.add(std::make_unique<FlowMethod>());
  runner.add(
      std::make_unique<EngineMethod>("no-stabilize", [](EngineConfig& c) { c.stabilize = false; }));
  runner.add(std::make_unique<EngineMethod>("no-visibility",
                                            [](EngineConfig& c) { c.visibility = false; }));
  runner.add(cutRebuild());
}

// What the incremental cut saves where it can reuse its graph: a still subject, reuse vs rebuild.
void addReuseMethods(metrics::ClipRunner& runner) {
  runner.add(std::make_unique<EngineMethod>("engine"));
  runner.add(cutRebuild());
}

using LookRow = std::function<void(const std::string&, const std::string&, double)>;

// Shading error, outline coverage error and shimmer against the rendered truth at 640x480.
void lookAccuracy(const Options& o, const LookRow& row) {
  const int frames = std::min(o.frames > 0 ? o.frames : 90, 30);
  for (synth::SceneKind kind : {synth::SceneKind::Panel, synth::SceneKind::ClothFabric,
                                synth::SceneKind::ClothPlain, synth::SceneKind::Cylinder}) {
    synth::SceneConfig c;
    c.kind = kind, c.frames = frames, c.seed = o.seed;
    std::vector<synth::ClipFrame> clip;
    LookMeter::render(c, clip);
    const std::string name = synth::sceneName(kind);
    for (ShadingModel m : {ShadingModel::Ratio, ShadingModel::Guo})
      row(name, std::string("shading error, ") + toString(m) + " (median rel.)",
          LookMeter::shading(clip, m).medianError);
    for (bool vis : {true, false}) {
      const OutlineResult r = LookMeter::outline(clip, vis);
      const std::string v = vis ? "visibility on" : "visibility off";
      row(name, "outline MAE key, " + v, r.keyMae);
      row(name, "outline MAE tracked, " + v, r.trackedMae);
      row(name, "outline MAE tracked, thresholded, " + v, r.trackedBinaryMae);
    }
  }
  synth::SceneConfig still;
  still.kind = synth::SceneKind::Panel, still.frames = frames, still.speed = 0.0;
  still.panelTilt = 60.0, still.seed = o.seed;
  std::vector<synth::ClipFrame> clip;
  LookMeter::render(still, clip);
  const ShimmerResult tri = LookMeter::shimmer(clip, TextureFilter::Trilinear, 2.0);
  const ShimmerResult bil = LookMeter::shimmer(clip, TextureFilter::Bilinear, 2.0);
  row("panel-still-60", "temporal std of luma, input", tri.inputStd);
  row("panel-still-60", "temporal std of luma, trilinear", tri.outputStd);
  row("panel-still-60", "temporal std of luma, bilinear", bil.outputStd);
}

// The render stage (warp + composite) at 1280x720, before and after, in the same run.
void lookCost(const Options& o, const LookRow& row) {
  for (synth::SceneKind kind :
       {synth::SceneKind::Panel, synth::SceneKind::ClothFabric, synth::SceneKind::Cylinder}) {
    synth::SceneConfig c;
    c.kind = kind, c.width = 1280, c.height = 720, c.frames = o.speedFrames, c.supersample = 1;
    c.seed = o.seed;
    std::vector<synth::ClipFrame> frames720;
    LookMeter::render(c, frames720);
    for (const bool i420 : {false, true}) {  // BGR, and I420 as webcams give
      const CostResult r = LookMeter::cost(frames720, i420);
      const std::string name =
          std::string(synth::sceneName(kind)) + (i420 ? "-720p-i420" : "-720p");
      row(name, "warp+comp ms, before (guo, bilinear)", r.beforeMs);
      row(name, "warp+comp ms, ratio shading alone", r.ratioMs);
      row(name, "warp+comp ms, trilinear filter alone", r.trilinearMs);
      row(name, "warp+comp ms, after (ratio, trilinear)", r.afterMs);
      row(name, "visibility=false: warp+comp ms, before (guo, bilinear, no matte)",
          r.noCutBeforeMs);
      row(name, "visibility=false: warp+comp ms, after (ratio, trilinear, matte)", r.noCutAfterMs);
      row(name, "added ms, median of per-frame after - before", r.addedMs);
      row(name, "visibility=false: added ms, median of per-frame after - before", r.noCutAddedMs);
    }
  }
}

// The look table: one line per scene and measurement, printed and written to DIR/look.md.
int runLook(const Options& o) {
  std::ostringstream md;
  md << "| scene | measurement | value |\n| --- | --- | ---: |\n";
  const LookRow row = [&](const std::string& scene, const std::string& what, double v) {
    std::printf("%-18s %-44s %8.4f\n", scene.c_str(), what.c_str(), v);
    md << "| " << scene << " | " << what << " | " << cv::format("%.4f", v) << " |\n";
  };
  if (!o.costOnly) lookAccuracy(o, row);
  lookCost(o, row);
  std::ofstream(o.out + "/look.md") << md.str();
  std::printf("wrote %s/look.md\n", o.out.c_str());
  return 0;
}

// The RotoTexture table: printed and written to DIR/shape.md.
int runShape(const Options& o) {
  std::ostringstream md;
  md << "| scene | measurement | value |\n| --- | --- | ---: |\n";
  const ShapeBench::Row row = [&](const std::string& scene, const std::string& what, double v) {
    std::printf("%-18s %-52s %8.4f\n", scene.c_str(), what.c_str(), v);
    std::fflush(stdout);
    md << "| " << scene << " | " << what << " | " << cv::format("%.4f", v) << " |\n";
  };
  ShapeBench::run(row, o.frames, o.seed, true, o.speed, o.shapePart, o.realOptions.engine);
  std::ofstream(o.out + "/shape.md") << md.str();
  std::printf("wrote %s/shape.md\n", o.out.c_str());
  return 0;
}

int runPalindrome(const Options& o) {
  std::vector<std::string> files;
  for (int i = 0;; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%04d.png", i);
    if (!fs::exists(o.palindrome + name)) break;
    files.push_back(o.palindrome + name);
  }
  if (files.empty()) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(o.palindrome, ec))
      if (e.path().extension() == ".png") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
  }
  if (o.frames > 0 && static_cast<int>(files.size()) > o.frames) files.resize(o.frames);
  std::vector<cv::Mat3b> frames;
  for (const std::string& f : files) frames.push_back(cv::imread(f, cv::IMREAD_COLOR));
  const cv::Mat1b mask = cv::imread(o.mask, cv::IMREAD_GRAYSCALE);
  if (frames.empty() || frames[0].empty() || mask.empty()) {
    std::fprintf(stderr, "need frames in %s and a readable --mask\n", o.palindrome.c_str());
    return 1;
  }
  const LoopCheck::Result r = LoopCheck::run(frames, mask, {}, o.texture);
  if (!r.error.empty()) {
    std::fprintf(stderr, "%s\n", r.error.c_str());
    return 1;
  }
  std::printf("palindrome of %zu frames (%zu played)\n", frames.size(), 2 * frames.size() - 1);
  std::printf(
      "frame 0 first vs last: texture moved median %.2f px, p90 %.2f px (%.0f%% of the "
      "region decoded); mean abs diff %.2f levels (%s)\n",
      r.medianPx, r.p90Px, 100 * r.measured, r.meanAbsDiff,
      o.texture.empty() ? "coarse coordinate code" : o.texture.c_str());
  return 0;
}

int runSpeed(const Options& o) {
  SpeedBench::Options s;
  if (o.real) s.list = o.realOptions.list;
  s.cache = o.realOptions.cache;
  s.clips = o.realOptions.clips;
  s.engine = o.realOptions.engine;
  if (o.scenesGiven) s.scenes = o.scenes;
  s.frames = o.frames;
  s.seed = o.seed;
  if (o.outGiven) s.out = o.out;
  return SpeedBench::run(s);
}

}  // namespace

int main(int argc, char** argv) {
  // The harness renders frames and runs the baselines (DIS flow, UV decoding) between the engine's
  // frames; their large temporaries made glibc trim and regrow the heap about once a frame.
  retexture::keepFreedMemoryInHeap();
  Options o;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      usage();
      return 0;
    }
  if (!parse(argc, argv, o)) {
    usage();
    return 2;
  }
  if (!o.palindrome.empty()) return runPalindrome(o);
  if (o.speedBench) return runSpeed(o);
  if (o.real) {
    if (o.outGiven) o.realOptions.out = o.out;
    o.realOptions.frames = o.framesGiven ? o.frames : 0;
    if (o.realOptions.keyFrameStall) return KeyFrameStall::run(o.realOptions, std::cout);
    return o.cores ? CoreBench::run(o.realOptions) : RealBench::run(o.realOptions);
  }
  if (!o.shapePicture.empty()) {
    const Status st = ShapeBench::picture(o.shapePicture, o.seed);
    if (!st) std::fprintf(stderr, "%s\n", st.message().c_str());
    return st ? 0 : 1;
  }
  if (o.shapeOnly) {
    std::error_code made;
    fs::create_directories(o.out, made);
    return runShape(o);
  }
  if (o.lookOnly) {
    std::error_code made;
    fs::create_directories(o.out, made);
    return runLook(o);
  }
  if (o.quick) {
    o.scenes = {synth::SceneKind::Panel, synth::SceneKind::ClothPlain, synth::SceneKind::Cylinder};
    o.frames = o.frames == 0 ? 60 : std::min(o.frames, 60);
    o.speed = false;
    o.loop = false;
  }
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) {
    std::fprintf(stderr, "cannot create %s: %s\n", o.out.c_str(), ec.message().c_str());
    return 1;
  }
  const auto start = std::chrono::steady_clock::now();
  std::vector<BenchRow> rows;
  struct Pass {
    int w, h;
    bool still;  // the scenes' subject holds still: the webcam case where the cut reuses its graph
  };
  std::vector<Pass> passes = {{640, 480, false}};
  if (o.speed) passes.insert(passes.end(), {{1280, 720, false}, {1920, 1080, false}});
  if (o.speed && o.sceneSpeed != 0.0) passes.push_back({1280, 720, true});
  for (const Pass& res : passes) {
    const bool accuracy = res.w == 640;
    for (synth::SceneKind kind : o.scenes) {
      synth::SceneConfig c;
      c.kind = kind;
      c.width = res.w;
      c.height = res.h;
      c.seed = o.seed;
      c.speed = res.still ? 0.0 : o.sceneSpeed;
      c.frames = !accuracy ? o.speedFrames : o.frames > 0 ? o.frames : synth::sceneFrames(kind);
      // Speed rows only time the engine: no supersampling needed for them.
      if (!accuracy) c.supersample = 1;
      metrics::ClipRunner runner(c, accuracy);
      if (res.still)
        addReuseMethods(runner);
      else
        addMethods(runner, accuracy);
      runner.keepImages(accuracy && o.loop);
      std::fprintf(stderr, "%s%s %dx%d, %d frames ...\n", synth::sceneName(kind),
                   res.still ? " (still)" : "", res.w, res.h, c.frames);
      if (Status st = runner.run(); !st) {
        std::fprintf(stderr, "%s: %s\n", synth::sceneName(kind), st.message().c_str());
        return 1;
      }
      for (const metrics::MethodResult& m : runner.results()) {
        BenchRow r;
        r.scene = std::string(synth::sceneName(kind)) + (res.still ? "-still" : "");
        r.width = res.w;
        r.height = res.h;
        r.frames = c.frames;
        r.measured = accuracy;
        r.engine = m.name.rfind("engine", 0) == 0 || m.name.rfind("no-", 0) == 0 ||
                   m.name == "cut-rebuild";
        r.result = m;
        if (accuracy && o.loop && m.name == "engine") {
          const LoopCheck::Result l = LoopCheck::run(runner.images(), runner.keyMask(), {});
          if (l.error.empty())
            r.loopError = l.medianPx;
          else
            std::fprintf(stderr, "loop check: %s\n", l.error.c_str());
        }
        rows.push_back(r);
      }
    }
  }
  const double minutes =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / 60;

  ResultTable::print(rows, std::cout);
  ResultTable::printSurfaceEvents(rows, std::cout);
  std::printf(
      "(%.1f min; drift in texture px, mean over frames 1..N-1 and at the last frame; "
      "ms per frame; loop = palindrome closing error of the engine, median px)\n",
      minutes);
  Status st = ResultTable::writeCsv(rows, o.out + "/bench.csv");
  if (st) st = ResultTable::writeFramesCsv(rows, o.out + "/frames.csv");
  {
    std::ofstream md(o.out + "/table.md");
    ResultTable::printMarkdown(rows, md);
    std::ofstream txt(o.out + "/table.txt");
    ResultTable::print(rows, txt);
    std::ofstream events(o.out + "/events.md");
    ResultTable::printSurfaceEventsMarkdown(rows, events);
  }
  std::vector<cv::Mat3b> panels;
  for (synth::SceneKind kind : o.scenes) {
    const cv::Mat3b p = DriftPlot::draw(rows, synth::sceneName(kind), 640, 480);
    panels.push_back(p);
    if (st && !cv::imwrite(o.out + "/drift_" + synth::sceneName(kind) + ".png", p))
      st = Status::error("cannot write plots to " + o.out);
  }
  if (st && !panels.empty() && !cv::imwrite(o.out + "/drift.png", DriftPlot::tile(panels)))
    st = Status::error("cannot write " + o.out + "/drift.png");
  if (!st) {
    std::fprintf(stderr, "%s\n", st.message().c_str());
    return 1;
  }
  std::printf("wrote %s/bench.csv, frames.csv, table.md, events.md and drift*.png\n",
              o.out.c_str());
  if (o.look && !o.quick) runLook(o);
  if (!o.quick) runShape(o);
  int failures = 0;
  for (const BenchRow& r : rows) failures += !r.result.error.empty();
  return failures ? 1 : 0;
}
