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
  cv::Mat1f shade;  // Lambertian factor at the pixel centre (image = albedo(gt) * shade + noise)
  // 255 where an occluder (another material) is the nearest surface and the region lies behind
  // it: the pixels a method must not texture although they are inside the region's outline.
  cv::Mat1b occluder;
  cv::Mat1f highlight;      // specular sheen at the pixel centre (0-1, added to albedo * shade)
  cv::Vec3f gain{1, 1, 1};  // exposure and white balance per channel (B, G, R) of this frame
  // image = gain * 255 * (albedo(gt) * shade + highlight) + noise, before any compression.
  cv::Mat1f coverage;  // fraction of the pixel's sub-samples showing the region (0-1)
};

}  // namespace retexture::synth
