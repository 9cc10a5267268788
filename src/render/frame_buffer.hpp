// SPDX-License-Identifier: GPL-3.0-or-later
// FrameBuffer: per-frame scratch images that keep their allocation while the box changes size.
#pragma once

#include <algorithm>
#include <opencv2/core.hpp>

namespace retexture {

class FrameBuffer {
 public:
  // Makes `m` a `size` view of an allocation kept across frames: the box changes size nearly every
  // frame, and a fresh multi-megabyte buffer each time costs page faults. Grows with some slack,
  // up to `cap`; a buffer shared with someone else is never reused.
  static void reuseAs(cv::Mat& m, cv::Size size, cv::Size cap, int type);

  // The same for a view that is kept apart from its buffer (a member that other code holds on
  // to, so the view itself cannot be the allocation): `size` at the top-left of `buffer`, which
  // only grows, by a quarter beyond what is asked.
  template <typename M>
  static M viewOf(M& buffer, cv::Size size) {
    if (buffer.cols < size.width || buffer.rows < size.height)
      buffer.create(std::max(buffer.rows, size.height + size.height / 4 + 8),
                    std::max(buffer.cols, size.width + size.width / 4 + 8));
    return M(buffer(cv::Rect(cv::Point(), size)));
  }
  // An untyped buffer of `type`.
  static cv::Mat viewOf(cv::Mat& buffer, cv::Size size, int type) {
    if (buffer.type() != type) buffer.release();
    if (buffer.cols < size.width || buffer.rows < size.height)
      buffer.create(std::max(buffer.rows, size.height + size.height / 4 + 8),
                    std::max(buffer.cols, size.width + size.width / 4 + 8), type);
    return buffer(cv::Rect(cv::Point(), size));
  }
};

}  // namespace retexture
