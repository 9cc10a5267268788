// SPDX-License-Identifier: GPL-3.0-or-later
// MaskScore: pixel counts of the three masks.
#include "mask_score.hpp"

namespace retexture::bench {

MaskScore MaskScore::of(const cv::Mat1b& textured, const cv::Mat1b& reference,
                        const cv::Mat1b& occluder) {
  MaskScore s;
  if (textured.size() != reference.size()) return s;
  const cv::Mat1b t = textured > 0, r = reference > 0;
  const int both = cv::countNonZero(t & r), either = cv::countNonZero(t | r);
  const int area = cv::countNonZero(r);
  s.iou = either ? double(both) / either : 1.0;
  if (area) s.coverageRatio = double(cv::countNonZero(t)) / area;
  if (occluder.size() == textured.size()) {
    const cv::Mat1b o = occluder > 0;
    if (const int n = cv::countNonZero(o)) s.occluderTextured = double(cv::countNonZero(t & o)) / n;
  }
  return s;
}

}  // namespace retexture::bench
