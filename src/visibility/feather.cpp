// SPDX-License-Identifier: GPL-3.0-or-later
// Feather: Gaussian-smoothed mask, re-thresholded at 1/2 with a linear ramp.
#include "visibility/feather.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace retexture {

Status Feather::apply(const cv::Mat1b& mask, cv::Mat1b& coverage) {
  if (mask.empty()) return Status::error("feather: empty mask");
  if (!(options_.sigma > 0.0) || !(options_.ramp > 0.0))
    return Status::error("feather: sigma and ramp must be positive");
  try {
    // 0 / 4096 keeps 12 bits of the blur in 16-bit fixed point (8 bits would band the ramp).
    cv::compare(mask, 0, binary_, cv::CMP_NE);
    binary_.convertTo(smooth_, CV_16S, 4096.0 / 255.0);
    const int radius = std::max(1, static_cast<int>(std::ceil(3.0 * options_.sigma)));
    cv::GaussianBlur(smooth_, smooth_, {2 * radius + 1, 2 * radius + 1}, options_.sigma,
                     options_.sigma, cv::BORDER_REPLICATE);
    // Across a straight edge the smoothed mask's slope at its 1/2 level is 1 / (sigma sqrt(2 pi)).
    const double slope = 1.0 / (options_.sigma * std::sqrt(2.0 * CV_PI));
    const double gain = 255.0 / (slope * options_.ramp) / 4096.0;
    // coverage = 127.5 + gain * (s - 2048), saturated to 0..255.
    smooth_.convertTo(coverage, CV_8U, gain, 127.5 - gain * 2048.0);
    return Status::success();
  } catch (const cv::Exception& e) {
    return Status::error(std::string("feather: ") + e.what());
  }
}

}  // namespace retexture
