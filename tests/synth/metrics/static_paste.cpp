// SPDX-License-Identifier: GPL-3.0-or-later
// StaticPaste: the key frame's UV and mask, frozen.
#include "metrics/static_paste.hpp"

namespace retexture::metrics {

Status StaticPaste::track(const synth::ClipFrame& f, bool key, cv::Mat2f& uv, cv::Mat1f& alpha) {
  if (key) {
    // Only the key frame's mask is read: what a user would have drawn.
    uv_ = keyUv(f.mask);
    f.mask.convertTo(alpha_, CV_32F, 1.0 / 255);
  }
  uv = uv_;
  alpha = alpha_;
  return Status::success();
}

}  // namespace retexture::metrics
