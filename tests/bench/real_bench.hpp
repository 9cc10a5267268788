// SPDX-License-Identifier: GPL-3.0-or-later
// RealBench: `retexture-bench --real`: the engine on public real clips, scored by loop closure,
// events, reference masks and stage timings (no ground truth; run by hand, never in CTest).
#pragma once

#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "engine_options.hpp"
#include "real_clip_list.hpp"
#include "real_result.hpp"

namespace retexture::bench {

class RealBench {
 public:
  struct Options {
    std::string list;   // tests/real/clips.txt
    std::string cache;  // CACHE/<clip>/frame_%04d.png, from tests/real/extract_clip.sh
    std::string out = "bench-out/real";
    std::vector<std::string> clips;  // empty: all
    EngineOptions engine;
    int frames = 0;              // 0: every extracted frame
    bool timing = true;          // the 1280x720 timing pass
    bool keyFrameStall = false;  // only the key frame's stall, sync against async (KeyFrameStall)
  };
  // Prints the markdown table, writes CSV and contact sheets into out; 0 when every clip ran.
  static int run(const Options& o);
  // `target`'s pixel count at the clip's aspect, even sides (a portrait clip at 1280x720 becomes
  // 720x1280).
  static cv::Size scaledSize(cv::Size clip, cv::Size target);
  // The engine's own coverage from its coarse- and fine-code outputs (alpha >= 0.5).
  static cv::Mat1b textured(const std::vector<cv::Mat3b>& outputs);
  // The timing pass's texture (checker.png in dir); empty if it cannot be written.
  static std::string checkerTexture(const std::string& dir);
  // The passes' common start: the list's clips that o.clips selects, o.out created and the
  // checker written there. False (said on stderr) if the list or the directory fails.
  static bool prepare(const Options& o, std::vector<RealClip>& clips, std::string& texture);

 private:
  static RealResult runClip(const Options& o, const RealClip& clip, const std::string& texture);
  static void score(const RealClip& clip, const std::vector<cv::Mat3b>& frames,
                    const cv::Mat1b& key, const Options& o, const std::string& texture,
                    RealResult& r);
  static void time(const std::vector<cv::Mat3b>& frames, const cv::Mat1b& key, const Options& o,
                   const std::string& texture, RealResult& r);
};

}  // namespace retexture::bench
