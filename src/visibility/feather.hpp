// SPDX-License-Identifier: GPL-3.0-or-later
// Feather: anti-aliased coverage from the cut's hard mask, a 1-2 px ramp across the outline.
#pragma once

#include <opencv2/core.hpp>

#include "retexture/status.hpp"

namespace retexture {

struct FeatherOptions {
  double sigma = 1.0;  // px of the Gaussian that smooths the staircase outline
  // px over which coverage goes from 0 to 255 across a straight outline: 1 px is the true
  // coverage ramp of a straight edge (rendered clips: outline coverage error 0.09-0.10 at 1.5 px,
  // worse than the same outline thresholded, against 0.06-0.08 at 1 px).
  double ramp = 1.0;
};

class Feather {
 public:
  explicit Feather(const FeatherOptions& options = {}) : options_(options) {}

  // mask: 8-bit, non-zero = region. coverage: same size, 0..255. The outline is the 0.5 level of
  // the Gaussian-smoothed mask, so it is sub-pixel and smooth along a staircase; coverage ramps
  // linearly over `ramp` px across it, and is exactly 0 / 255 more than ~2 px away. Pixels
  // beyond the kernel's reach of a mask change do not change (no flicker far from the outline).
  Status apply(const cv::Mat1b& mask, cv::Mat1b& coverage);

 private:
  FeatherOptions options_;
  cv::Mat1b binary_, smooth_;              // views of the buffers below
  cv::Mat1b binaryBuffer_, smoothBuffer_;  // kept across frames
};

}  // namespace retexture
