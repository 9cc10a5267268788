// SPDX-License-Identifier: GPL-3.0-or-later
// MipSampler: samples a texture's mip pyramid at per-pixel UV, trilinearly at the UV footprint.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "retexture/engine_config.hpp"

namespace retexture {

class MipSampler {
 public:
  // Level blocks: kBlockColumns columns of a strip's rows share one level and blend fraction.
  static constexpr int kBlockColumns = 16;
  // Brilinear: the blend ramps over the middle quarter of each level, so that three blocks in
  // four read one level: trilinear's cost is the blending blocks' second remap. At 3/8 rather
  // than 1/4 (the middle half) it cost 0.06-0.2 ms less per 720p frame on one thread, and the
  // still 60-degree panel's shimmer stayed 0.076 levels (input 0.75).
  static constexpr float kPureBand = 0.375f;
  struct BlockLevel {
    int level = 0;      // the lower level, or the only one where blend is 0
    float blend = 0.f;  // towards level + 1
  };

  // Buffers sampleRows() needs, kept by the caller across frames (one per thread or chunk) so
  // that sampling allocates nothing once they have grown to the strips' size.
  struct Scratch {
    cv::Mat2f fold;
    cv::Mat upper;  // samples of the level above, where blocks blend
    std::vector<BlockLevel> blocks;
  };

  // The mip level (log2 of the footprint, in level-0 texels per pixel) for the UV derivatives
  // along x and y: log2 max(|duv/dx|, |duv/dy|), the isotropic footprint of OpenGL's trilinear
  // rule, from a cheap log2 (exact at powers of two, within 0.01 elsewhere). Below 0 is
  // magnification.
  static float level(cv::Vec2f ddx, cv::Vec2f ddy);

  // Samples `levels` (a Texture pyramid; 8-bit, 3 or 4 channels) at rows [r0, r1) of `uv`
  // (level-0 texel coordinates) into the same rows of `sampled` (levels[0]'s type, uv's size).
  // Bilinear at level 0 where `trilinear` is false. Otherwise the rows are cut into blocks of
  // kBlockColumns columns, and each block takes the level lambda of the largest footprint among
  // its drawn pixels (`coverage` > 0, uv's size) at every 4th column and row of the strip (all its
  // drawn pixels where none is on that grid); derivatives are forward differences within [r0, r1).
  // A block reads level floor(lambda) and floor(lambda) + 1 bilinearly, blended by lambda's
  // fraction f remapped to clamp((f - kPureBand) / (1 - 2 kPureBand), 0, 1): within kPureBand of
  // a whole level it reads that level alone (so a block minified by at most 2^kPureBand is
  // exactly bilinear). Blocks that draw nothing take a neighbour's level.
  // Without `scratch`, the buffers are allocated for this call.
  static void sampleRows(const std::vector<cv::Mat>& levels, const cv::Mat2f& uv,
                         const cv::Mat1b& coverage, int r0, int r1, TextureWrap wrap,
                         bool trilinear, cv::Mat& sampled, Scratch* scratch = nullptr);
};

}  // namespace retexture
