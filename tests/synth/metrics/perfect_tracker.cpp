// SPDX-License-Identifier: GPL-3.0-or-later
// PerfectTracker: UV straight from the ground truth.
#include "metrics/perfect_tracker.hpp"

#include <opencv2/imgproc.hpp>

namespace retexture::metrics {

Status PerfectTracker::track(const synth::ClipFrame& f, bool key, cv::Mat2f& uv, cv::Mat1f& alpha) {
  if (key) {
    // Centre the key frame's surface coordinates on the texture.
    cv::Vec2d sum(0, 0);
    int n = 0;
    for (int y = 0; y < f.gt.rows; ++y)
      for (int x = 0; x < f.gt.cols; ++x)
        if (f.mask(y, x)) {
          sum += cv::Vec2d(f.gt(y, x));
          ++n;
        }
    const double half = context().texture->size() / 2.0;
    offset_ =
        n ? cv::Vec2f(static_cast<float>(half - sum[0] / n), static_cast<float>(half - sum[1] / n))
          : cv::Vec2f(0, 0);
  }
  uv.create(f.gt.size());
  alpha.create(f.gt.size());
  for (int y = 0; y < uv.rows; ++y) {
    for (int x = 0; x < uv.cols; ++x) {
      const bool in = f.mask(y, x) != 0;
      uv(y, x) = in ? f.gt(y, x) + offset_ : cv::Vec2f(0, 0);
      alpha(y, x) = in ? 1.0f : 0.0f;
    }
  }
  return Status::success();
}

}  // namespace retexture::metrics
