// SPDX-License-Identifier: GPL-3.0-or-later
// UvAligner: the affine map that makes an extra key frame's coordinates continue earlier ones.
#pragma once

#include <opencv2/core.hpp>

#include "mapping/uv_map.hpp"

namespace retexture {

class UvAligner {
 public:
  // Below this many shared pixels the fit is not trusted.
  static constexpr int kMinSamples = 200;
  // `earlier`: the earlier propagation's map at the extra key frame; its coverage says where
  // its key frame saw the surface, `earlierCut` (may be empty, frame-sized box) where it shows it
  // at all. `own`: the extra key frame's own map. Fits uv_earlier ~ A [uv_own; 1] (least squares,
  // refitted without outliers) over the pixels both saw, or failing enough of them over those the
  // earlier propagation shows. False (A = identity): too little overlap.
  static bool fit(const UvMap& earlier, const UvMap& earlierCut, const UvMap& own,
                  cv::Matx23d& transform);
};

}  // namespace retexture
