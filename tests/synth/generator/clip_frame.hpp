// SPDX-License-Identifier: GPL-3.0-or-later
// ClipFrame: one rendered frame with its exact ground truth.
#pragma once

#include <opencv2/core.hpp>

namespace retexture::synth {

struct ClipFrame {
  int index = 0;
  cv::Mat3b image;  // BGR, what a camera would deliver
  cv::Mat2f gt;    // surface coordinate (s, t) in texture px at each pixel centre; NaN outside mask
  cv::Mat1b mask;  // 255 where the region's surface is visible at the pixel centre
  cv::Mat1f shade;     // Lambertian factor at the pixel centre (image = albedo(gt) * shade + noise)
  cv::Mat1f coverage;  // fraction of the pixel's sub-samples showing the region (0-1)
};

}  // namespace retexture::synth
