// SPDX-License-Identifier: GPL-3.0-or-later
// Feather: Gaussian-smoothed mask, re-thresholded at 1/2 with a linear ramp.
#include "visibility/feather.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "render/frame_buffer.hpp"

namespace retexture {

Status Feather::apply(const cv::Mat1b& mask, cv::Mat1b& coverage) {
  if (mask.empty()) return Status::error("feather: empty mask");
  if (!(options_.sigma > 0.0) || !(options_.ramp > 0.0))
    return Status::error("feather: sigma and ramp must be positive");
  try {
    // 8-bit blur (OpenCV's fixed-point path); the ramp below steps by under 2 of 255 levels.
    // Views of kept buffers: the mask's box changes size every frame, and fresh box-sized
    // buffers were two allocations (with their page faults) per frame. ISOLATED: the blur must
    // not read the stale pixels beyond the view.
    binary_ = FrameBuffer::viewOf(binaryBuffer_, mask.size());
    smooth_ = FrameBuffer::viewOf(smoothBuffer_, mask.size());
    cv::compare(mask, 0, binary_, cv::CMP_NE);
    const int radius = std::max(1, static_cast<int>(std::ceil(3.0 * options_.sigma)));
    cv::GaussianBlur(binary_, smooth_, {2 * radius + 1, 2 * radius + 1}, options_.sigma,
                     options_.sigma, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
    // Across a straight edge the smoothed mask's slope at its 1/2 level is 1 / (sigma sqrt(2 pi)).
    const double slope = 1.0 / (options_.sigma * std::sqrt(2.0 * CV_PI));
    const double gain = 1.0 / (slope * options_.ramp);
    // coverage = 127.5 + gain * (s - 127.5), saturated to 0..255.
    smooth_.convertTo(coverage, CV_8U, gain, 127.5 - gain * 127.5);

    return Status::success();
  } catch (const std::exception& e) {  // cv::Exception or bad_alloc
    return Status::error(std::string("feather: ") + e.what());
  }
}

}  // namespace retexture
