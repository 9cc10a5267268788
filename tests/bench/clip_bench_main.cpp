// SPDX-License-Identifier: GPL-3.0-or-later
// retexture-clip-bench: the ClipRetexturer on rendered clips (issue 18's acceptance points 1-4):
// the seam at a key frame in the middle, look-ahead smoothing against the live engine, an extra
// key frame on the half-turning cylinder, and the passes' throughput at 1280x720. Reports only.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include "clip_scene_run.hpp"
#include "engine_method.hpp"
#include "metrics/clip_runner.hpp"
#include "metrics/perfect_tracker.hpp"

using namespace retexture;
using namespace retexture::bench;

namespace {

void printRow(const char* what, const synth::SceneConfig& s, uint64_t key,
              const ClipSceneResult& r) {
  if (!r.error.empty()) {
    std::printf("%-10s %-13s key %3llu: error: %s\n", what, synth::sceneName(s.kind),
                static_cast<unsigned long long>(key), r.error.c_str());
    return;
  }
  std::printf(
      "%-10s %-13s %dx%d key %2llu/%d | fwd drift med %.2f p90 %.2f | bwd drift med %.2f p90 %.2f"
      " | jitter mean %.3f key-1 %.3f key+1 %.3f (5x5 mean %.3f, %.3f, %.3f) | iou min %.3f mean"
      " %.3f | extra drift med %.2f"
      " p90 %.2f (%d fr) | track %.1f ms render %.1f ms = %.1f fps (cpu %.1f ms/frame) | untracked "
      "%d\n",
      what, synth::sceneName(s.kind), s.width, s.height, static_cast<unsigned long long>(key),
      s.frames, r.forward.driftMedianMean, r.forward.driftP90Mean, r.backward.driftMedianMean,
      r.backward.driftP90Mean, r.jitterMean, r.jitterBefore, r.jitterAfter, r.jitterSmoothMean,
      r.jitterSmoothBefore, r.jitterSmoothAfter, r.iouMin, r.iouMean, r.extraDriftMedian,
      r.extraDriftP90, r.extraFrames, r.trackMs, r.renderMs, 1000.0 / (r.trackMs + r.renderMs),
      r.cpuMs, r.untrackedFrames);
  std::fflush(stdout);
}

ClipSceneResult runClip(const synth::SceneConfig& s, uint64_t key, double smoothing,
                        std::vector<uint64_t> extra = {}, bool measure = true,
                        bool reversed = false) {
  ClipSceneOptions o;
  o.reversed = reversed;
  o.scene = s;
  o.keyFrame = key;
  o.extraKeys = std::move(extra);
  o.measure = measure;
  o.tweak = [smoothing](ClipConfig& c) { c.trajectorySmoothing = smoothing; };
  return ClipSceneRun(o).run();
}

void seam(synth::SceneKind kind) {
  synth::SceneConfig s;
  s.kind = kind;
  s.frames = 90;
  printRow("seam", s, 45, runClip(s, 45, 0.0));
  printRow("seam+sm", s, 45, runClip(s, 45, ClipConfig().trajectorySmoothing));
}

// The seam's control: the same clip played backwards with the key frame on the same scene frame
// (45), so that each pass of one run covers the motion of the other pass of the other run. Where
// the halves of a scene move differently (the cylinder turns 32 degrees before frame 45 and 13
// after), "bwd" of the clip is to be compared with "fwd" of the reversed clip: a backward pass
// that tracks as well as a forward one gives the same drift over the same motion.
void seamControl(synth::SceneKind kind) {
  synth::SceneConfig s;
  s.kind = kind;
  s.frames = 90;
  printRow("clip", s, 45, runClip(s, 45, 0.0));
  printRow("reversed", s, 44, runClip(s, 44, 0.0, {}, true, true));
}

std::vector<double> gWeights = {ClipConfig().trajectorySmoothing};

void smoothing(synth::SceneKind kind) {
  synth::SceneConfig s;
  s.kind = kind;
  s.frames = 90;
  metrics::ClipRunner live(s);
  live.add(std::make_unique<EngineMethod>("engine"));
  live.add(std::make_unique<metrics::PerfectTracker>());
  double floor = 0;
  if (live.run() && live.results()[0].error.empty()) {
    const metrics::ClipMetrics& m = live.results()[0].metrics;
    floor = live.results()[1].metrics.jitterMean;
    std::printf(
        "%-10s %-13s %dx%d key  0/%d | live engine drift med %.2f p90 %.2f | jitter mean"
        " %.3f (above the perfect tracker's %.3f: %.3f) | iou min %.3f mean %.3f\n",
        "live", synth::sceneName(kind), s.width, s.height, s.frames, m.driftMedianMean,
        m.driftP90Mean, m.jitterMean, floor, excessJitter(m.jitterMean, floor), m.iouMin,
        m.iouMean);
  }
  printRow("clip w=0", s, 0, runClip(s, 0, 0.0));
  for (double w : gWeights) {
    const std::string name = "clip w=" + std::to_string(w).substr(0, 4);
    const ClipSceneResult r = runClip(s, 0, w);
    printRow(name.c_str(), s, 0, r);
    std::printf("%-10s %-13s jitter above the perfect tracker's: %.3f\n", name.c_str(),
                synth::sceneName(kind), excessJitter(r.jitterMean, floor));
    if (std::getenv("CLIP_BENCH_FRAMES"))
      for (const auto& f : r.forward.frames)
        std::printf("  frame %d jitter %.3f drift %.3f\n", f.index, f.jitter, f.driftMedian);
  }
}

void extraKey() {
  synth::SceneConfig s;
  s.kind = synth::SceneKind::TurnHalf;
  s.frames = synth::sceneFrames(s.kind);
  const uint64_t middle = static_cast<uint64_t>(s.frames / 2);
  printRow("one key", s, 0, runClip(s, 0, ClipConfig().trajectorySmoothing));
  printRow("extra key", s, 0, runClip(s, 0, ClipConfig().trajectorySmoothing, {middle}));
}

void speed(synth::SceneKind kind, int frames) {
  synth::SceneConfig s;
  s.kind = kind;
  s.width = 1280;
  s.height = 720;
  s.frames = frames;
  printRow(
      "speed", s, static_cast<uint64_t>(frames / 2),
      runClip(s, static_cast<uint64_t>(frames / 2), ClipConfig().trajectorySmoothing, {}, false));
}

}  // namespace

int main(int argc, char** argv) {
  bool all = argc < 2;
  for (int i = 1; i < argc; ++i)
    if (!std::strncmp(argv[i], "--weights=", 10)) {
      gWeights.clear();
      for (const char* p = argv[i] + 10; *p;) {
        char* end = nullptr;
        gWeights.push_back(std::strtod(p, &end));
        p = *end == ',' ? end + 1 : end;
        if (end == p && *p) break;
      }
      all = all || argc == 2;
    }
  auto want = [&](const char* mode) {
    if (all) return true;
    for (int i = 1; i < argc; ++i)
      if (!std::strcmp(argv[i], mode)) return true;
    return false;
  };
  if (!all && !want("--seam") && !want("--seam-control") && !want("--smooth") && !want("--extra") &&
      !want("--speed")) {
    std::printf(
        "usage: retexture-clip-bench [--seam] [--seam-control] [--smooth] [--extra] [--speed]\n");
    return 2;
  }
  if (want("--seam"))
    for (synth::SceneKind k : {synth::SceneKind::Panel, synth::SceneKind::ClothFabric,
                               synth::SceneKind::ClothPlain, synth::SceneKind::Cylinder})
      seam(k);
  if (want("--seam-control"))
    for (synth::SceneKind k : {synth::SceneKind::ClothPlain, synth::SceneKind::Cylinder})
      seamControl(k);
  if (want("--smooth"))
    for (synth::SceneKind k : {synth::SceneKind::ClothPlain, synth::SceneKind::Panel}) smoothing(k);
  if (want("--extra")) extraKey();
  if (want("--speed"))
    for (synth::SceneKind k : {synth::SceneKind::Panel, synth::SceneKind::ClothPlain}) speed(k, 60);
  return 0;
}
