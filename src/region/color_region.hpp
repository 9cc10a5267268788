// SPDX-License-Identifier: GPL-3.0-or-later
// ColorRegion: the largest connected region whose chroma is near a key colour.
#pragma once

#include <opencv2/core.hpp>

#include "retexture/engine_config.hpp"
#include "retexture/status.hpp"

namespace retexture {

class ColorRegion {
 public:
  // bgr: the key frame. A pixel belongs when the Euclidean distance of its (Cb, Cr), BT.601,
  // to the key colour's is <= tolerance. Holes are closed; largest component only; empty is an
  // error.
  static Status select(const cv::Mat3b& bgr, ColorRgb color, int tolerance, cv::Mat1b& region);
};

}  // namespace retexture
