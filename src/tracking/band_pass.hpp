// SPDX-License-Identifier: GPL-3.0-or-later
// subtractLowPass: the band-pass images NodeTracker and KeyAnchor run LK on.
#pragma once

#include <opencv2/core.hpp>

namespace retexture {

// out = gain * (image - low) + 128: the detail of image without its shading. Gain 3 spreads
// low-contrast weave over more of LK's 8 bits. out may be a region of a larger image.
inline void subtractLowPass(const cv::Mat1b& image, const cv::Mat1b& low, cv::Mat1b& out) {
  constexpr double kGain = 3.0;
  cv::addWeighted(image, kGain, low, -kGain, 128.0, out);
}

}  // namespace retexture
