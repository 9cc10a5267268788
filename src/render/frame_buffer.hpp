// SPDX-License-Identifier: GPL-3.0-or-later
// FrameBuffer: per-frame scratch images that keep their allocation while the box changes size.
#pragma once

#include <opencv2/core.hpp>

namespace retexture {

class FrameBuffer {
 public:
  // Makes `m` a `size` view of an allocation kept across frames: the box changes size nearly every
  // frame, and a fresh multi-megabyte buffer each time costs page faults. Grows with some slack,
  // up to `cap`; a buffer shared with someone else is never reused.
  static void reuseAs(cv::Mat& m, cv::Size size, cv::Size cap, int type);
};

}  // namespace retexture
