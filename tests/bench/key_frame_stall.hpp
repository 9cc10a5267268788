// SPDX-License-Identifier: GPL-3.0-or-later
// KeyFrameStall: the streaming thread's worst frame with the key frame made in line (sync) and
// aside (async, frames paced like a 30 fps camera), on the real clips scaled to 720p.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

#include "real_bench.hpp"

namespace retexture::bench {

class KeyFrameStall {
 public:
  struct Row {
    std::string clip, error;
    int width = 0, height = 0, frames = 0;
    double syncKeyMs = 0, syncMaxOtherMs = 0;  // sync: the key frame, the worst other frame
    int syncLost = 0;                          // sync: frames not tracked
    double asyncMaxMs = 0;                     // async: the worst frame on the streaming thread
    int asyncMaxFrame = -1;
    double asyncKeyMs = 0;      // async: the key frame's call (copy and thread start)
    double asideMs = 0;         // the initialisation on its own thread
    double catchUpMs = 0;       // the frame that took the key frame into use
    int passedThrough = -1;     // frames untouched meanwhile
    int asyncLost = 0;          // frames not tracked after the catch-up
    double placeDiffMean = -1;  // mean |async - sync| of the textured outputs after catch-up
  };
  // Prints a markdown table; 0 when every clip ran.
  static int run(const RealBench::Options& o, std::ostream& out);

 private:
  static Row runClip(const RealBench::Options& o, const RealClip& clip, const std::string& texture);
};

}  // namespace retexture::bench
