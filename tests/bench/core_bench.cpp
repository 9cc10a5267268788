// SPDX-License-Identifier: GPL-3.0-or-later
// CoreBench: the same frames through a 1-thread and a 2-thread engine, stage means side by side.
#include "core_bench.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine_method.hpp"
#include "retexture/engine.hpp"

namespace retexture::bench {

namespace {

// Per stage, ms of every tracked frame (key and lost frames are skipped).
struct Samples {
  static constexpr const char* kStages[] = {"tracking", "visibility", "warp", "composite", "total"};
  std::vector<double> ms[5];

  void add(const FrameStats& s) {
    if (s.state != EngineState::Tracking || s.event != FrameEvent::None) return;
    const StageTimes& u = s.us;
    const int64_t us[5] = {u.pyramid + u.track + u.stabilize + u.anchor, u.visibility, u.warp,
                           u.composite, u.total};
    for (int i = 0; i < 5; ++i) ms[i].push_back(us[i] / 1000.0);
  }
  // Mean, median and minimum of stage i: the minimum is the frame on which the machine's other
  // load stayed out of the way, the nearest to an idle second core.
  cv::Vec3d summary(int i) const {
    std::vector<double> v = ms[i];
    if (v.empty()) return {};
    std::sort(v.begin(), v.end());
    double sum = 0;
    for (double x : v) sum += x;
    return {sum / v.size(), v[v.size() / 2], v.front()};
  }
};

// The pixel count of `pixels` at the clip's aspect, even sides.
cv::Size scaledSize(cv::Size clip, double pixels) {
  const double s = std::sqrt(pixels / (double(clip.width) * clip.height));
  return {2 * int(clip.width * s / 2 + 0.5), 2 * int(clip.height * s / 2 + 0.5)};
}

// One clip at one size: timings[0] under 1 thread, timings[1] under 2.
std::string timeBoth(const std::vector<cv::Mat3b>& frames, const cv::Mat1b& key, cv::Size size,
                     const RealBench::Options& o, const std::string& texture,
                     Samples (&timings)[2]) {
  cv::Mat1b scaledKey;
  cv::resize(key, scaledKey, size, 0, 0, cv::INTER_NEAREST);
  const std::string keyPath = o.out + "/key_cores.png";
  if (!cv::imwrite(keyPath, scaledKey)) return "cannot write " + keyPath;
  EngineConfig c;
  c.texturePath = texture;
  c.regionSource = RegionSource::Mask;
  c.regionMaskPath = keyPath;
  o.engine.apply(c);
  std::unique_ptr<Engine> engines[2] = {std::make_unique<Engine>(c), std::make_unique<Engine>(c)};
  for (const auto& e : engines)
    if (!e->valid()) return e->error().message();
  cv::Mat3b big, work;
  for (size_t i = 0; i < frames.size(); ++i) {
    cv::resize(frames[i], big, size, 0, 0, cv::INTER_LINEAR);
    for (int k = 0; k < 2; ++k) {
      const int e = (static_cast<int>(i) + k) % 2;  // alternate which engine goes first
      big.copyTo(work);
      cv::setNumThreads(e + 1);
      FrameView v = EngineMethod::viewOf(work);
      timings[e].add(engines[e]->process(v));
    }
  }
  cv::setNumThreads(-1);  // OpenCV's default again
  return {};
}

void printRows(const std::string& clip, cv::Size size, const Samples (&t)[2]) {
  for (int i = 0; i < 5; ++i) {
    const cv::Vec3d one = t[0].summary(i), two = t[1].summary(i);
    std::printf(
        "| %s | %dx%d | %s | %zu | %.2f / %.2f / %.2f | %.2f / %.2f / %.2f | %.2f | %.2f |\n",
        clip.c_str(), size.width, size.height, Samples::kStages[i], t[0].ms[i].size(), one[0],
        one[1], one[2], two[0], two[1], two[2], two[0] > 0 ? one[0] / two[0] : 0.0,
        two[2] > 0 ? one[2] / two[2] : 0.0);
  }
  std::fflush(stdout);
}

}  // namespace

int CoreBench::run(const RealBench::Options& o) {
  std::vector<RealClip> clips;
  std::string texture;
  if (!RealBench::prepare(o, clips, texture)) return 1;
  std::printf(
      "| clip | size | stage | frames | 1 thread ms: mean / median / min | 2 threads ms: "
      "mean / median / min | 1 / 2, mean | 1 / 2, min |\n");
  std::printf("| --- | --- | --- | ---: | ---: | ---: | ---: | ---: |\n");
  int failures = 0, ran = 0;
  for (const RealClip& clip : clips) {
    std::vector<std::string> files = RealClipList::framePaths(o.cache + "/" + clip.name);
    if (o.frames > 0 && static_cast<int>(files.size()) > o.frames) files.resize(o.frames);
    std::vector<cv::Mat3b> frames;
    for (const std::string& f : files) frames.push_back(cv::imread(f, cv::IMREAD_COLOR));
    const cv::Mat1b key =
        frames.empty() ? cv::Mat1b() : RealClipList::keyMask(clip, frames[0].size());
    if (frames.size() < 2 || key.empty()) {
      std::fprintf(stderr, "%s: no frames or key mask\n", clip.name.c_str());
      ++failures;
      continue;
    }
    for (double pixels : {1280.0 * 720.0, 1920.0 * 1080.0}) {
      const cv::Size size = scaledSize(frames[0].size(), pixels);
      Samples t[2];
      const std::string e = timeBoth(frames, key, size, o, texture, t);
      if (!e.empty()) {
        std::fprintf(stderr, "%s: %s\n", clip.name.c_str(), e.c_str());
        ++failures;
        continue;
      }
      printRows(clip.name, size, t);
      ++ran;
    }
  }
  return ran == 0 || failures ? 1 : 0;
}

}  // namespace retexture::bench
