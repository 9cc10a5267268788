// SPDX-License-Identifier: GPL-3.0-or-later
// ColorRegion: the connected parts of the key frame whose chroma is near a key colour.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "region/region_mask.hpp"
#include "retexture/engine_config.hpp"
#include "retexture/status.hpp"

namespace retexture {

class ColorRegion {
 public:
  // bgr: the key frame. A pixel belongs when the Euclidean distance of its (Cb, Cr), BT.601,
  // to the key colour's is <= tolerance. Holes are closed; the parts kRule keeps stay (*warning
  // names the dropped ones); empty is an error.
  static Status select(const cv::Mat3b& bgr, ColorRgb color, int tolerance, cv::Mat1b& region,
                       std::string* warning = nullptr);

  // A key colour selects over the whole frame: a shirt split by a tie gives two parts of
  // comparable size, and both are the user's; but the key also fires on small look-alike
  // patches (a highlight, a reflection, a same-coloured object far off). A part of at least a
  // tenth of the largest one is kept as part of the surface.
  static constexpr PartRule kRule{64, 0.1};
};

}  // namespace retexture
