// SPDX-License-Identifier: GPL-3.0-or-later
// KeyFrameStall: the key frame's stall of the streaming thread, sync against async, at 720p.
#include "key_frame_stall.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "engine_method.hpp"
#include "retexture/engine.hpp"

namespace retexture::bench {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// The clip's frames at the pixel count of 1280x720 (its own aspect), as the real bench's timing.
std::vector<cv::Mat3b> scaled(const std::vector<std::string>& files, cv::Size& size) {
  std::vector<cv::Mat3b> out;
  for (const std::string& f : files) {
    const cv::Mat3b in = cv::imread(f, cv::IMREAD_COLOR);
    if (in.empty()) break;
    if (out.empty()) {
      const double s = std::sqrt(1280.0 * 720.0 / (in.cols * in.rows));
      size = cv::Size(2 * int(in.cols * s / 2 + 0.5), 2 * int(in.rows * s / 2 + 0.5));
    }
    cv::Mat3b big;
    cv::resize(in, big, size, 0, 0, cv::INTER_LINEAR);
    out.push_back(big);
  }
  return out;
}

// Sync: every frame in a row (its time is its own); outputs kept for the placement check.
void runSync(const EngineConfig& c, const std::vector<cv::Mat3b>& frames, KeyFrameStall::Row& r,
             std::vector<cv::Mat3b>& outs) {
  Engine e(c);
  for (size_t i = 0; i < frames.size(); ++i) {
    cv::Mat3b f = frames[i].clone();
    FrameView v = EngineMethod::viewOf(f);
    const Clock::time_point t = Clock::now();
    const FrameStats s = e.process(v);
    const double ms = msSince(t);
    r.syncLost += s.state != EngineState::Tracking;
    if (i == 0)
      r.syncKeyMs = ms;
    else
      r.syncMaxOtherMs = std::max(r.syncMaxOtherMs, ms);
    outs.push_back(f);
  }
}

// Async: frames arrive every 1/30 s; while the key frame is being made they pass without
// process(), as the element passes them (passFrame(), which copies the luma).
void runAsync(const EngineConfig& c, const std::vector<cv::Mat3b>& frames, KeyFrameStall::Row& r,
              std::vector<cv::Mat3b>& outs) {
  Engine e(c);
  const Clock::time_point start = Clock::now();
  bool inUse = false;
  for (size_t i = 0; i < frames.size(); ++i) {
    std::this_thread::sleep_until(start + std::chrono::microseconds(33333 * i));
    cv::Mat3b f = frames[i].clone();
    FrameView v = EngineMethod::viewOf(f);
    const Clock::time_point t = Clock::now();
    FrameStats s;
    if (i > 0 && e.initialising())
      e.passFrame(v);
    else
      s = e.process(v);
    const double ms = msSince(t);
    if (ms > r.asyncMaxMs) r.asyncMaxMs = ms, r.asyncMaxFrame = static_cast<int>(i);
    if (i == 0) r.asyncKeyMs = ms;
    if (!inUse && s.passedThrough > 0) {
      inUse = true;
      r.passedThrough = s.passedThrough;
      r.asideMs = s.us.initAside / 1000.0;
      r.catchUpMs = ms;
      std::fprintf(stderr,
                   "  catch-up frame %zu: init %.1f recover %.1f pyramid %.1f track %.1f "
                   "stabilize %.1f anchor %.1f visibility %.1f warp %.1f composite %.1f ms\n",
                   i, s.us.init / 1e3, s.us.recover / 1e3, s.us.pyramid / 1e3, s.us.track / 1e3,
                   s.us.stabilize / 1e3, s.us.anchor / 1e3, s.us.visibility / 1e3, s.us.warp / 1e3,
                   s.us.composite / 1e3);
    }
    if (inUse && s.state != EngineState::Tracking) ++r.asyncLost;
    outs.push_back(f);
  }
}

}  // namespace

int KeyFrameStall::run(const RealBench::Options& o, std::ostream& out) {
  std::vector<RealClip> clips;
  std::string texture;
  if (!RealBench::prepare(o, clips, texture)) return 1;
  std::vector<Row> rows;
  for (const RealClip& c : clips) {
    std::fprintf(stderr, "%s ...\n", c.name.c_str());
    rows.push_back(runClip(o, c, texture));
  }
  out << "| clip | 720p size | frames | sync key frame ms | sync worst other ms | async worst ms "
         "(frame) | async key frame call ms | aside ms | catch-up frame ms | passed through | "
         "not tracked: sync, async after | mean abs diff to sync after |\n"
         "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  int failures = 0;
  char b[512];
  for (const Row& r : rows) {
    if (!r.error.empty()) {
      out << "| " << r.clip << " | " << r.error << " |\n";
      ++failures;
      continue;
    }
    std::snprintf(b, sizeof b,
                  "| %s | %dx%d | %d | %.0f | %.1f | %.1f (%d) | %.1f | %.0f | %.1f | %d | %d, %d "
                  "| %.2f |\n",
                  r.clip.c_str(), r.width, r.height, r.frames, r.syncKeyMs, r.syncMaxOtherMs,
                  r.asyncMaxMs, r.asyncMaxFrame, r.asyncKeyMs, r.asideMs, r.catchUpMs,
                  r.passedThrough, r.syncLost, r.asyncLost, r.placeDiffMean);
    out << b;
  }
  return rows.empty() || failures ? 1 : 0;
}

KeyFrameStall::Row KeyFrameStall::runClip(const RealBench::Options& o, const RealClip& clip,
                                          const std::string& texture) {
  Row r;
  r.clip = clip.name;
  std::vector<std::string> files = RealClipList::framePaths(o.cache + "/" + clip.name);
  files.resize(std::min<size_t>(files.size(), o.frames > 0 ? o.frames : 90));
  cv::Size size;
  const std::vector<cv::Mat3b> frames = scaled(files, size);
  if (frames.size() < 2) {
    r.error = "no frames in " + o.cache + "/" + clip.name;
    return r;
  }
  r.width = size.width, r.height = size.height, r.frames = static_cast<int>(frames.size());
  cv::Mat1b key;
  cv::resize(RealClipList::keyMask(clip, size), key, size, 0, 0, cv::INTER_NEAREST);
  const std::string keyPath = o.out + "/stall_key_" + clip.name + ".png";
  if (key.empty() || !cv::imwrite(keyPath, key)) {
    r.error = "no key mask";
    return r;
  }
  EngineConfig c;
  c.texturePath = texture;
  c.regionSource = RegionSource::Mask;
  c.regionMaskPath = keyPath;
  o.engine.apply(c);
  std::vector<cv::Mat3b> syncOut, asyncOut;
  c.keyFrameMode = KeyFrameMode::Sync;
  runSync(c, frames, r, syncOut);
  c.keyFrameMode = KeyFrameMode::Async;
  runAsync(c, frames, r, asyncOut);
  // Where the texture is after the catch-up: the outputs' mean absolute difference (0-255).
  if (r.passedThrough > 0) {
    double sum = 0;
    int n = 0;
    for (size_t i = static_cast<size_t>(r.passedThrough); i < frames.size(); ++i, ++n)
      sum += cv::norm(syncOut[i], asyncOut[i], cv::NORM_L1) / (3.0 * size.area());
    r.placeDiffMean = n ? sum / n : -1;
  }
  return r;
}

}  // namespace retexture::bench
