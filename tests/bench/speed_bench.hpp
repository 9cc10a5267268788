// SPDX-License-Identifier: GPL-3.0-or-later
// SpeedBench: `retexture-bench --speed`: stage costs at 720p and 1080p against the compositing
// floor and DIS-fast, at one and two threads, with heap allocations per frame (issue 16).
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "engine_options.hpp"
#include "generator/scene_config.hpp"
#include "speed_row.hpp"

namespace retexture::bench {

class SpeedBench {
 public:
  struct Options {
    std::string list, cache;         // the real clips (tests/real/clips.txt); no list: none
    std::vector<std::string> clips;  // empty: every clip of the list
    std::vector<synth::SceneKind> scenes = synth::allScenes();
    int frames = 0;  // at most this many per clip; 0: every extracted frame, 30 per scene
    uint64_t seed = 1;
    std::string out = "bench-out/speed";
    EngineOptions engine;
    std::vector<cv::Size> sizes = {{1280, 720}, {1920, 1080}};  // a clip keeps its aspect
    std::vector<int> threads = {1, 2};                          // cv::setNumThreads
  };
  // Prints the markdown tables, writes speed.csv and speed.md into out; 0 when every clip ran.
  static int run(const Options& o);

 private:
  struct Clip {
    std::string name;
    bool real = false;
    std::vector<cv::Mat3b> frames;  // its own size (a scene: rendered at the pass's size)
    cv::Mat1b key;
  };
  static std::vector<Clip> realClips(const Options& o, std::vector<SpeedRow>& failed);
  static Clip scene(synth::SceneKind kind, cv::Size size, const Options& o);
  static SpeedRow measure(const Clip& clip, cv::Size size, int threads, const Options& o,
                          const std::string& texture);
};

}  // namespace retexture::bench
