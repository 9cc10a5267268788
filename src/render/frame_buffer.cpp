// SPDX-License-Identifier: GPL-3.0-or-later
// FrameBuffer: per-frame scratch images that keep their allocation while the box changes size.
#include "render/frame_buffer.hpp"

#include <algorithm>

namespace retexture {

void FrameBuffer::reuseAs(cv::Mat& m, cv::Size size, cv::Size cap, int type) {
  cv::Size whole(0, 0);
  cv::Point ofs(0, 0);
  if (!m.empty() && m.type() == type && m.u && m.u->refcount == 1) m.locateROI(whole, ofs);
  if (whole.width < size.width || whole.height < size.height) {
    m.release();
    m.create(std::min(cap.height, size.height + size.height / 4 + 16),
             std::min(cap.width, size.width + size.width / 4 + 16), type);
    ofs = cv::Point(0, 0);
  }
  m.adjustROI(ofs.y, size.height - ofs.y - m.rows, ofs.x, size.width - ofs.x - m.cols);
}

}  // namespace retexture
