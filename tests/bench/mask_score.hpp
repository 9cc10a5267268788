// SPDX-License-Identifier: GPL-3.0-or-later
// MaskScore: how well the textured region matches a reference mask of the visible surface.
#pragma once

#include <opencv2/core.hpp>

namespace retexture::bench {

struct MaskScore {
  double iou = -1;               // |T ∩ R| / |T ∪ R|
  double coverageRatio = -1;     // |T| / |R|: > 1 when the texture floods beyond the surface
  double occluderTextured = -1;  // |T ∩ O| / |O|, -1 without occluder pixels

  // `textured` T, `reference` R and `occluder` O (may be empty) are non-zero where set; same size.
  static MaskScore of(const cv::Mat1b& textured, const cv::Mat1b& reference,
                      const cv::Mat1b& occluder);
};

}  // namespace retexture::bench
