// SPDX-License-Identifier: GPL-3.0-or-later
// CoreBench: `retexture-bench --real LIST --cores`: what a second core buys per stage (issue 16).
#pragma once

#include "real_bench.hpp"

namespace retexture::bench {

class CoreBench {
 public:
  // For each clip, at the pixel count of 1280x720 and of 1920x1080 (the clip's aspect): two
  // engines fed the same frames, one under cv::setNumThreads(1), the other under 2, taking turns
  // frame by frame so that the machine's load hits both alike. Prints each stage's mean, median
  // and minimum and the ratios (markdown); 0 when every clip ran. Uses o.list, o.cache, o.clips,
  // o.frames, o.engine.
  static int run(const RealBench::Options& o);
};

}  // namespace retexture::bench
