// SPDX-License-Identifier: GPL-3.0-or-later
// CodeDecoder: turns the two retextured outputs (coarse and fine code) into texture coordinates.
#pragma once

#include <opencv2/core.hpp>

#include "metrics/decoded_frame.hpp"

namespace retexture::metrics {

class CodeDecoder {
 public:
  explicit CodeDecoder(int textureSize);
  // Pixels count as valid when alpha >= 0.98, the coarse code is not clamped, the fine code
  // agrees with the coarse one, and the result is locally linear (which rejects the fine code's
  // wrap seams, where bilinear sampling mixes both ends of the ramp).
  DecodedFrame decode(const cv::Mat3b& coarse, const cv::Mat3b& fine) const;

 private:
  double coarseStep_;  // texture px per coarse level
};

}  // namespace retexture::metrics
