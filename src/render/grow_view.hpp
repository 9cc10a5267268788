// SPDX-License-Identifier: GPL-3.0-or-later
// growView: per-frame images as views of buffers that only grow, so a warmed-up stage allocates
// nothing per frame.
#pragma once

#include <algorithm>
#include <opencv2/core.hpp>

namespace retexture {

// A view of `buffer`'s top-left corner of `size`. The buffer grows by a quarter beyond what is
// asked, so that a region that grows a little each frame does not reallocate each frame.
template <typename M>
M growView(M& buffer, cv::Size size) {
  if (buffer.cols < size.width || buffer.rows < size.height)
    buffer.create(std::max(buffer.rows, size.height + size.height / 4 + 8),
                  std::max(buffer.cols, size.width + size.width / 4 + 8));
  return M(buffer(cv::Rect(cv::Point(), size)));
}

// The same for an untyped buffer of `type`.
inline cv::Mat growView(cv::Mat& buffer, cv::Size size, int type) {
  if (buffer.type() != type || buffer.cols < size.width || buffer.rows < size.height)
    buffer.create(
        std::max(buffer.type() == type ? buffer.rows : 0, size.height + size.height / 4 + 8),
        std::max(buffer.type() == type ? buffer.cols : 0, size.width + size.width / 4 + 8), type);
  return buffer(cv::Rect(cv::Point(), size));
}

}  // namespace retexture
