// SPDX-License-Identifier: GPL-3.0-or-later
// PatchSampler: small Y'CbCr patches around node positions, read from any frame layout.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "retexture/frame_view.hpp"

namespace retexture {

class PatchSampler {
 public:
  static constexpr int kRadius = 2;  // 5x5 luma samples
  static constexpr int kSamples = (2 * kRadius + 1) * (2 * kRadius + 1);
  struct Patch {
    std::array<uint8_t, kSamples> y{};
    float cb = 128.f, cr = 128.f;  // patch means
    bool valid = false;            // entirely inside the frame
  };

  // The patch centred at the pixel nearest `p`.
  static Patch sample(const FrameView& frame, cv::Point2f p);
  static void sampleAll(const FrameView& frame, const std::vector<cv::Point2f>& points,
                        std::vector<Patch>& patches);
  // Asks the cache for the rows `sample(frame, p)` will read; reads nothing itself.
  static void prefetch(const FrameView& frame, cv::Point2f p);
  // Mean |dY| over the patch plus |dCb| + |dCr| of the means: 0..765. Invalid patches: infinity.
  static float difference(const Patch& a, const Patch& b);
};

}  // namespace retexture
