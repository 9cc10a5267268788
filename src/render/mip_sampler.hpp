// SPDX-License-Identifier: GPL-3.0-or-later
// MipSampler: samples a texture's mip pyramid at per-pixel UV, trilinearly at the UV footprint.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "retexture/engine_config.hpp"

namespace retexture {

class MipSampler {
 public:
  // Buffers sampleRows() needs, kept by the caller across frames (one per thread or chunk) so
  // that sampling allocates nothing once they have grown to the strips' size.
  struct Scratch {
    cv::Mat2f fold;
    cv::Mat1f rho2, frac;
    cv::Mat1b lower;
    std::vector<cv::Mat> byLevel;
    std::vector<cv::Vec2i> spans;
  };

  // The mip level (log2 of the footprint, in level-0 texels per pixel) for the UV derivatives
  // along x and y: log2 max(|duv/dx|, |duv/dy|), the isotropic footprint of OpenGL's trilinear
  // rule, from a cheap log2 (exact at powers of two, within 0.01 elsewhere). Below 0 is
  // magnification.
  static float level(cv::Vec2f ddx, cv::Vec2f ddy);

  // Samples `levels` (a Texture pyramid; 8-bit, 3 or 4 channels) at rows [r0, r1) of `uv`
  // (level-0 texel coordinates) into the same rows of `sampled` (levels[0]'s type, uv's size).
  // `coverage` (uv's size) marks the pixels that will be drawn; the others sample level 0 and do
  // not count towards the levels a strip needs.
  // Bilinear at level 0 where `trilinear` is false or no footprint of the rows exceeds 2^(1/4)
  // texels per pixel (the result is then exactly today's bilinear sampling); otherwise bilinear
  // in levels floor(L) and floor(L) + 1, blended by L's fraction. Derivatives are taken within
  // the rows [r0, r1). Without `scratch`, the buffers are allocated for this call.
  static void sampleRows(const std::vector<cv::Mat>& levels, const cv::Mat2f& uv,
                         const cv::Mat1b& coverage, int r0, int r1, TextureWrap wrap,
                         bool trilinear, cv::Mat& sampled, Scratch* scratch = nullptr);
};

}  // namespace retexture
