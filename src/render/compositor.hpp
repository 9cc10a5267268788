// SPDX-License-Identifier: GPL-3.0-or-later
// Compositor: samples the texture at each pixel's UV and blends it in YCbCr (eq. 10-12).
#pragma once

#include <opencv2/core.hpp>

#include "mapping/uv_map.hpp"
#include "render/texture.hpp"
#include "render/yuv_planes.hpp"
#include "retexture/engine_config.hpp"

namespace retexture {

class Compositor {
 public:
  // Writes, at every pixel of map.box with coverage c > 0 (alpha = c / 255):
  //   Y  = Yi + alpha * (m * Yt + (1 - m) * Yi - Yi)   (eq. 12)
  //   Cb = Cbi + alpha * (Cbt - Cbi), Cr likewise     (eq. 10-11)
  // with (Yt, Cbt, Crt) the texture sampled bilinearly at uv under `wrap`. Chroma planes that are
  // subsampled get the texture's chroma at their own resolution, with the block's mean coverage as
  // alpha. Samples with zero coverage are not written. Luma-only work never touches chroma.
  void composite(const UvMap& map, const Texture& texture, TextureWrap wrap, double shadingWeight,
                 const YuvPlanes& frame);

 private:
  cv::Mat3b sampled_;  // scratch: texture Y, Cr, Cb at luma resolution over the box
  cv::Mat2f chromaUv_;
  cv::Mat1b chromaCoverage_;
  cv::Mat3b chromaSampled_;
};

}  // namespace retexture
