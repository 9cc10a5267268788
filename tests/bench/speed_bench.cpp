// SPDX-License-Identifier: GPL-3.0-or-later
// SpeedBench: clips and scenes at each size and thread count, one SpeedPass each.
#include "speed_bench.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "generator/scene_renderer.hpp"
#include "look_meter.hpp"
#include "metrics/temp_dir.hpp"
#include "real_bench.hpp"
#include "real_clip_list.hpp"
#include "speed_pass.hpp"
#include "speed_table.hpp"

namespace retexture::bench {

namespace fs = std::filesystem;

int SpeedBench::run(const Options& o) {
  std::error_code ec;
  fs::create_directories(o.out, ec);
  const std::string texture = o.out + "/speed_texture.png";
  if (!cv::imwrite(texture, LookMeter::checkerTexture(512, 32))) {
    std::fprintf(stderr, "cannot write into %s\n", o.out.c_str());
    return 1;
  }
  const int threadsBefore = cv::getNumThreads();
  std::vector<SpeedRow> rows;
  const std::vector<Clip> clips = realClips(o, rows);
  for (const Clip& c : clips)
    for (cv::Size size : o.sizes)
      for (int t : o.threads) rows.push_back(measure(c, size, t, o, texture));
  for (synth::SceneKind kind : o.scenes)
    for (cv::Size size : o.sizes) {
      const Clip c = scene(kind, size, o);
      for (int t : o.threads) rows.push_back(measure(c, size, t, o, texture));
    }
  cv::setNumThreads(threadsBefore);
  SpeedTable::printMarkdown(rows, std::cout);
  std::ofstream md(o.out + "/speed.md");
  SpeedTable::printMarkdown(rows, md);
  if (Status st = SpeedTable::writeCsv(rows, o.out + "/speed.csv"); !st || !md) {
    std::fprintf(stderr, "cannot write %s/speed.csv or speed.md\n", o.out.c_str());
    return 1;
  }
  std::printf("wrote %s/speed.csv and speed.md\n", o.out.c_str());
  const bool failed =
      std::any_of(rows.begin(), rows.end(), [](const SpeedRow& r) { return !r.error.empty(); });
  return rows.empty() || failed ? 1 : 0;
}

std::vector<SpeedBench::Clip> SpeedBench::realClips(const Options& o,
                                                    std::vector<SpeedRow>& failed) {
  std::vector<Clip> out;
  if (o.list.empty()) return out;
  std::vector<RealClip> list;
  std::string error;
  if (!RealClipList::read(o.list, list, error)) {
    SpeedRow r;
    r.source = "clip list", r.error = error;
    failed.push_back(r);
    return out;
  }
  for (const RealClip& rc : list) {
    if (!o.clips.empty() && std::find(o.clips.begin(), o.clips.end(), rc.name) == o.clips.end())
      continue;
    Clip c;
    c.name = rc.name;
    c.real = true;
    std::vector<std::string> files = RealClipList::framePaths(o.cache + "/" + rc.name);
    if (o.frames > 0 && static_cast<int>(files.size()) > o.frames) files.resize(o.frames);
    for (const std::string& f : files) c.frames.push_back(cv::imread(f, cv::IMREAD_COLOR));
    if (c.frames.size() >= 2 && !c.frames[0].empty())
      c.key = RealClipList::keyMask(rc, c.frames[0].size());
    if (c.key.empty() || !cv::countNonZero(c.key)) {
      SpeedRow r;
      r.source = rc.name, r.real = true;
      r.error = "no frames in " + o.cache + "/" + rc.name + " or no key mask";
      failed.push_back(r);
      continue;
    }
    out.push_back(std::move(c));
  }
  return out;
}

SpeedBench::Clip SpeedBench::scene(synth::SceneKind kind, cv::Size size, const Options& o) {
  synth::SceneConfig c;
  c.kind = kind, c.width = size.width, c.height = size.height, c.seed = o.seed;
  c.frames = o.frames > 0 ? o.frames : 30;
  c.supersample = 1;  // only timed: no need for the accuracy rows' antialiasing
  synth::SceneRenderer renderer(c);
  Clip clip;
  clip.name = synth::sceneName(kind);
  for (int i = 0; i < c.frames; ++i) {
    synth::ClipFrame f = renderer.render(i);
    if (i == 0) clip.key = f.mask;
    clip.frames.push_back(f.image);
  }
  return clip;
}

SpeedRow SpeedBench::measure(const Clip& clip, cv::Size target, int threads, const Options& o,
                             const std::string& texture) {
  SpeedRow r;
  r.source = clip.name, r.real = clip.real, r.threads = threads;
  const cv::Size size = RealBench::scaledSize(clip.frames[0].size(), target);
  r.width = size.width, r.height = size.height;
  std::fprintf(stderr, "%s %dx%d, %zu frames, %d thread(s) ...\n", clip.name.c_str(), size.width,
               size.height, clip.frames.size(), threads);
  metrics::TempDir tmp;
  cv::Mat1b key;
  cv::resize(clip.key, key, size, 0, 0, cv::INTER_NEAREST);
  EngineConfig c;  // the user's look: default config, a checker texture, the key mask
  c.texturePath = texture;
  c.regionSource = RegionSource::Mask;
  c.regionMaskPath = tmp.file("key.png");
  o.engine.apply(c);
  if (!cv::imwrite(c.regionMaskPath, key)) {
    r.error = "cannot write " + c.regionMaskPath;
    return r;
  }
  cv::setNumThreads(threads);
  cv::Mat3b keyFrame;
  cv::resize(clip.frames[0], keyFrame, size, 0, 0, cv::INTER_LINEAR);
  SpeedPass pass(c, keyFrame);
  if (Status st = pass.start(); !st) {
    r.error = st.message();
    return r;
  }
  cv::Mat3b frame;
  for (const cv::Mat3b& f : clip.frames) {
    cv::resize(f, frame, size, 0, 0, cv::INTER_LINEAR);  // a no-op copy at the clip's own size
    pass.add(frame);
  }
  pass.finish(r);
  return r;
}

}  // namespace retexture::bench
