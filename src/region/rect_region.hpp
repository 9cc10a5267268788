// SPDX-License-Identifier: GPL-3.0-or-later
// RectRegion: the region as GrabCut's foreground inside a user rectangle on the key frame.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "region/region_mask.hpp"
#include "retexture/engine_config.hpp"
#include "retexture/status.hpp"

namespace retexture {

class RectRegion {
 public:
  // bgr: the key frame. The rectangle is clipped to the frame; nothing inside it is an error
  // ("empty region"). region: 0/255, the parts kRule keeps (*warning names the dropped ones).
  static Status select(const cv::Mat3b& bgr, const RectI& rect, cv::Mat1b& region,
                       std::string* warning = nullptr);

  // A rectangle frames one surface, and GrabCut's foreground in it is that surface, in several
  // parts where something crosses it (a tie over a shirt: parts of comparable size), plus
  // islands of background that resemble it, which are small. A part of at least a tenth of the
  // largest one is kept as part of the surface.
  static constexpr PartRule kRule{64, 0.1};
};

}  // namespace retexture
