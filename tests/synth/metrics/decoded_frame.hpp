// SPDX-License-Identifier: GPL-3.0-or-later
// DecodedFrame: what a retextured frame shows, decoded back to texture coordinates.
#pragma once

#include <opencv2/core.hpp>

namespace retexture::metrics {

struct DecodedFrame {
  cv::Mat2f coord;  // texture coordinate (u, v) shown at each pixel; meaningful where valid
  cv::Mat1b valid;  // 255 where the code is fully opaque and decodes consistently
  cv::Mat1f alpha;  // compositing alpha, 0-1: alpha >= 0.5 counts as retextured
};

}  // namespace retexture::metrics
