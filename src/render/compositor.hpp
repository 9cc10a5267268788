// SPDX-License-Identifier: GPL-3.0-or-later
// Compositor: samples the texture at each pixel's UV and blends it in YCbCr (eq. 10-12).
#pragma once

#include <opencv2/core.hpp>

#include "mapping/uv_map.hpp"
#include "render/texture.hpp"
#include "retexture/engine_config.hpp"
#include "retexture/frame_view.hpp"

namespace retexture {

class Compositor {
 public:
  // At every pixel of map.box with coverage c > 0 (alpha = c / 255), with the texture sampled
  // bilinearly at uv under `wrap` and m = shadingWeight:
  //   Y  = Yi + alpha * (m * Yt + (1 - m) * Yi - Yi)   (eq. 12)
  //   Cb = Cbi + alpha * (Cbt - Cbi), Cr likewise     (eq. 10-11)
  // I420, NV12, YUY2: in place on the frame's planes, in the frame's matrix and range; subsampled
  // chroma gets the texture's chroma at its own resolution, with the block's mean coverage as
  // alpha. RGB family: only the box's pixels are read; since Y'CbCr -> R'G'B' adds a change of Y
  // equally to R, G and B, the result is RGB_t + (1 - m) * (Yi - Yt), blended by alpha (BT.601).
  // GRAY8: luma only. Samples with zero coverage are never written.
  void composite(const UvMap& map, Texture& texture, TextureWrap wrap, double shadingWeight,
                 FrameView& frame);

 private:
  cv::Mat sampled_;  // scratch: texture samples over the box
  cv::Mat2f chromaUv_;
  cv::Mat1b chromaCoverage_;
  cv::Mat3b chromaSampled_;
};

}  // namespace retexture
