// SPDX-License-Identifier: GPL-3.0-or-later
// RectRegion: the region as GrabCut's foreground inside a user rectangle on the key frame.
#pragma once

#include <opencv2/core.hpp>

#include "retexture/engine_config.hpp"
#include "retexture/status.hpp"

namespace retexture {

class RectRegion {
 public:
  // bgr: the key frame. The rectangle is clipped to the frame; nothing inside it is an error
  // ("empty region"). region: 0/255, largest component only.
  static Status select(const cv::Mat3b& bgr, const RectI& rect, cv::Mat1b& region);
};

}  // namespace retexture
