// SPDX-License-Identifier: GPL-3.0-or-later
// PinnedRng: cv::theRNG() at a fixed state for one scope, restored after it.
#pragma once

#include <opencv2/core.hpp>

namespace retexture {

// OpenCV's k-means (inside GrabCut and the colour models) draws from the shared cv::theRNG().
// Pinning it makes a key frame's region and models reproducible, whatever drew from it before
// (another engine in the process, a test), and leaves the caller's random sequence untouched.
class PinnedRng {
 public:
  explicit PinnedRng(uint64 seed = 0x5eed5eedULL) : rng_(cv::theRNG()), saved_(rng_.state) {
    rng_.state = seed;
  }
  ~PinnedRng() { rng_.state = saved_; }
  PinnedRng(const PinnedRng&) = delete;
  PinnedRng& operator=(const PinnedRng&) = delete;

 private:
  cv::RNG& rng_;
  uint64 saved_;
};

}  // namespace retexture
