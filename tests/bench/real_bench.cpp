// SPDX-License-Identifier: GPL-3.0-or-later
// RealBench: one palindrome per clip (coarse code, fine code, checker) and a 720p timing pass.
#include "real_bench.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "contact_sheet.hpp"
#include "loop_check.hpp"
#include "metrics/code_decoder.hpp"
#include "metrics/coordinate_texture.hpp"
#include "real_table.hpp"

namespace retexture::bench {

namespace fs = std::filesystem;

namespace {
bool wanted(const RealBench::Options& o, const std::string& name) {
  return o.clips.empty() || std::find(o.clips.begin(), o.clips.end(), name) != o.clips.end();
}

std::string scoreLabel(int frame, const MaskScore& s) {
  char b[96];
  std::snprintf(b, sizeof b, "frame %d IoU %.2f cov %.2f", frame, s.iou, s.coverageRatio);
  std::string l = b;
  if (s.occluderTextured >= 0) l += " occ " + std::to_string(int(100 * s.occluderTextured)) + "%";
  return l;
}
}  // namespace

bool RealBench::prepare(const Options& o, std::vector<RealClip>& clips, std::string& texture) {
  std::vector<RealClip> all;
  std::string error;
  if (!RealClipList::read(o.list, all, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return false;
  }
  clips.clear();
  for (RealClip& c : all)
    if (wanted(o, c.name)) clips.push_back(std::move(c));
  std::error_code ec;
  fs::create_directories(o.out, ec);
  texture = checkerTexture(o.out);
  if (texture.empty()) {
    std::fprintf(stderr, "cannot write into %s\n", o.out.c_str());
    return false;
  }
  return true;
}

int RealBench::run(const Options& o) {
  std::vector<RealClip> clips;
  std::string texture;
  if (!prepare(o, clips, texture)) return 1;
  std::vector<RealResult> rows;
  for (const RealClip& c : clips) {
    std::fprintf(stderr, "%s (%s) ...\n", c.name.c_str(), o.engine.label().c_str());
    rows.push_back(runClip(o, c, texture));
    if (!rows.back().error.empty()) std::fprintf(stderr, "  %s\n", rows.back().error.c_str());
  }
  RealTable::printMarkdown(rows, std::cout);
  if (Status st = RealTable::writeCsv(rows, o.out); !st) {
    std::fprintf(stderr, "%s\n", st.message().c_str());
    return 1;
  }
  std::printf("wrote %s/real.csv, real_frames.csv and sheet_<clip>.png\n", o.out.c_str());
  int failures = 0;
  for (const RealResult& r : rows) failures += !r.error.empty();
  return rows.empty() || failures ? 1 : 0;
}

RealResult RealBench::runClip(const Options& o, const RealClip& clip, const std::string& texture) {
  RealResult r;
  r.clip = clip.name;
  r.config = o.engine.label();
  std::vector<std::string> files = RealClipList::framePaths(o.cache + "/" + clip.name);
  if (o.frames > 0 && static_cast<int>(files.size()) > o.frames) files.resize(o.frames);
  std::vector<cv::Mat3b> frames;
  for (const std::string& f : files) frames.push_back(cv::imread(f, cv::IMREAD_COLOR));
  if (frames.size() < 2 || frames[0].empty()) {
    r.error = "no frames in " + o.cache + "/" + clip.name + " (run tests/real/extract_clip.sh)";
    return r;
  }
  r.width = frames[0].cols;
  r.height = frames[0].rows;
  r.frames = static_cast<int>(frames.size());
  const cv::Mat1b key = RealClipList::keyMask(clip, frames[0].size());
  if (key.empty() || !cv::countNonZero(key)) {
    r.error = "no key mask " + clip.maskDir + "/key.png";
    return r;
  }
  score(clip, frames, key, o, texture, r);
  if (r.error.empty() && o.timing) time(frames, key, o, texture, r);
  return r;
}

void RealBench::score(const RealClip& clip, const std::vector<cv::Mat3b>& frames,
                      const cv::Mat1b& key, const Options& o, const std::string& texture,
                      RealResult& r) {
  const cv::Size size = frames[0].size();
  const std::map<int, cv::Mat1b> refs = RealClipList::masks(clip, "ref", size);
  const std::map<int, cv::Mat1b> occs = RealClipList::masks(clip, "occ", size);
  const int n = r.frames;
  ContactSheet sheet(size.width >= size.height ? 360 : 240, size.width >= size.height ? 4 : 6);
  int64_t totalUs = 0, tracked = 0;
  const auto hook = [&](size_t step, int frame, const std::vector<cv::Mat3b>& outs,
                        const FrameStats& s) {
    r.lost += s.event == FrameEvent::TrackingLost;
    r.reacquired += s.event == FrameEvent::Reacquired;
    r.rekeys += step > 0 && s.event == FrameEvent::Initialised;
    const bool forward = step < size_t(n);
    if (forward && s.state != EngineState::Tracking) ++r.lostFrames;
    if (forward && s.state == EngineState::Tracking && s.event == FrameEvent::None) {
      totalUs += s.us.total;
      ++tracked;
    }
    const auto ref = refs.find(frame);
    const bool shown = frame % 30 == 0 || frame == n - 1;
    if (!forward && step + 1 < 2 * size_t(n) - 1) return;
    if (ref == refs.end() && !shown) return;
    const cv::Mat1b t = textured(outs);
    const auto occ = occs.find(frame);
    const cv::Mat1b o = occ == occs.end() ? cv::Mat1b() : occ->second;
    MaskScore sc;
    if (ref != refs.end()) {
      sc = MaskScore::of(t, ref->second, o);
      if (forward) r.refs.push_back({frame, sc});
    }
    if (shown || !forward)
      sheet.add(outs.back(), forward ? scoreLabel(frame, sc) : "frame 0 at the end",
                {{ref == refs.end() ? cv::Mat1b() : ref->second, {0, 255, 0}},
                 {o, {0, 0, 255}},
                 {t, {255, 0, 255}}});
  };
  EngineMethod::Tweak tweak = [&o](EngineConfig& c) { o.engine.apply(c); };
  const LoopCheck::Result l = LoopCheck::run(frames, key, tweak, texture, hook);
  if (!l.error.empty()) {
    r.error = l.error;
    return;
  }
  r.loopMedian = l.medianPx;
  r.loopP90 = l.p90Px;
  r.loopMeasured = l.measured;
  r.nativeTotalMs = tracked ? totalUs / 1000.0 / tracked : 0;
  const std::string path = o.out + "/sheet_" + clip.name + ".png";
  if (!sheet.write(path)) r.error = "cannot write " + path;
}

void RealBench::time(const std::vector<cv::Mat3b>& frames, const cv::Mat1b& key, const Options& o,
                     const std::string& texture, RealResult& r) {
  const cv::Size size = scaledSize({r.width, r.height}, {1280, 720});
  cv::Mat1b scaledKey;
  cv::resize(key, scaledKey, size, 0, 0, cv::INTER_NEAREST);
  const std::string keyPath = o.out + "/key_720p_" + r.clip + ".png";
  if (!cv::imwrite(keyPath, scaledKey)) {
    r.error = "cannot write " + keyPath;
    return;
  }
  EngineConfig c;  // the user's look: default config, the checker texture, the key mask
  c.texturePath = texture;
  c.regionSource = RegionSource::Mask;
  c.regionMaskPath = keyPath;
  o.engine.apply(c);
  Engine engine(c);
  if (!engine.valid()) {
    r.error = engine.error().message();
    return;
  }
  r.timingWidth = size.width;
  r.timingHeight = size.height;
  for (const cv::Mat3b& f : frames) {
    cv::Mat3b big;
    cv::resize(f, big, size, 0, 0, cv::INTER_LINEAR);
    FrameView v = EngineMethod::viewOf(big);
    r.timing.add(engine.process(v));
  }
}

cv::Size RealBench::scaledSize(cv::Size clip, cv::Size target) {
  const double s = std::sqrt(double(target.area()) / clip.area());
  return {2 * int(clip.width * s / 2 + 0.5), 2 * int(clip.height * s / 2 + 0.5)};
}

cv::Mat1b RealBench::textured(const std::vector<cv::Mat3b>& outs) {
  // The codes' opacity (fine.B - coarse.B) is the engine's own coverage, alpha >= 0.5.
  const cv::Size size = outs[0].size();
  const metrics::CodeDecoder decoder(metrics::CoordinateTexture::sizeFor(size));
  return decoder.decode(outs[0], outs[1]).alpha >= 0.5f;
}

std::string RealBench::checkerTexture(const std::string& dir) {
  // Two colours no clip's surface has, and a 1-px grid: slides and floods are easy to see.
  cv::Mat3b t(512, 512);
  for (int y = 0; y < t.rows; ++y)
    for (int x = 0; x < t.cols; ++x) {
      const bool odd = ((x / 32) + (y / 32)) % 2;
      t(y, x) = odd ? cv::Vec3b(200, 40, 220) : cv::Vec3b(40, 220, 230);
      if (x % 32 == 0 || y % 32 == 0) t(y, x) = cv::Vec3b(20, 20, 20);
    }
  const std::string path = dir + "/checker.png";
  return cv::imwrite(path, t) ? path : std::string();
}

}  // namespace retexture::bench
