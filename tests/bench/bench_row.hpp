// SPDX-License-Identifier: GPL-3.0-or-later
// BenchRow: one scene x method x resolution result of retexture-bench.
#pragma once

#include <string>

#include "metrics/clip_runner.hpp"

namespace retexture::bench {

struct BenchRow {
  std::string scene;
  int width = 0, height = 0, frames = 0;
  bool measured = true;   // false: a speed-only row (no drift/coverage)
  bool engine = false;    // per-stage times and node counts are meaningful
  double loopError = -1;  // palindrome closing error (8-bit levels in the region), < 0 = not run
  metrics::MethodResult result;
};

}  // namespace retexture::bench
