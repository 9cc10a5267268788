// SPDX-License-Identifier: GPL-3.0-or-later
// Compositor: samples the texture at each pixel's UV and blends it in YCbCr (eq. 10-12 or ratio).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "mapping/uv_map.hpp"
#include "render/mip_sampler.hpp"
#include "render/shade_field.hpp"
#include "render/texture.hpp"
#include "retexture/engine_config.hpp"
#include "retexture/frame_view.hpp"

namespace retexture {

struct CompositeOptions {
  TextureWrap wrap = TextureWrap::Repeat;
  double shadingWeight = 0.6;  // m
  ShadingModel shading = ShadingModel::Ratio;
  TextureFilter filter = TextureFilter::Trilinear;
};

class Compositor {
 public:
  // What each chunk of strips keeps across frames, so that compositing allocates nothing.
  struct StripScratch {
    MipSampler::Scratch sampler;
    cv::Mat1f factor;                // the strip's rows of m + (1 - m) gain (ratio shading)
    std::vector<float> gainScratch;  // ShadeField::gainRow's
  };

  // At every pixel of map.box with coverage c > 0 (alpha = c / 255), with the texture sampled at
  // uv under `wrap` (MipSampler: bilinear, or trilinear at the uv footprint) and m = shadingWeight:
  // shading=guo (eq. 10-12):
  //   Y  = Yi + alpha * (m * Yt + (1 - m) * Yi - Yi)   (eq. 12)
  //   Cb = Cbi + alpha * (Cbt - Cbi), Cr likewise     (eq. 10-11)
  // shading=ratio, with the ShadeField of the frame's luma over the box (gain g, highlight h;
  // luma relative to black), f = m + (1 - m) * g:
  //   Y  = Yi + alpha * (f * Yt + (1 - m) * h(Yi) - Yi)
  //   Cb = Cbi + alpha * (128 + f * (Cbt - 128) - Cbi), Cr likewise
  // I420, NV12, YUY2: in place on the frame's planes, in the frame's matrix and range; subsampled
  // chroma gets the texture's chroma at its own resolution, with the block's mean coverage as
  // alpha. RGB family: only the box's pixels are read; since Y'CbCr -> R'G'B' adds a change of Y
  // equally to R, G and B, eq. 12 gives RGB_t + (1 - m) * (Yi - Yt) and ratio gives
  // f * RGB_t + (1 - m) * h, blended by alpha (BT.601), with the texture's chroma scaled into the
  // gamut. GRAY8: luma only. Samples with zero coverage are never written.
  // frameLuma (optional, borrowed): the frame's whole luma, when the caller has made it already,
  // so that ratio shading does not convert the box again.
  void composite(const UvMap& map, Texture& texture, const CompositeOptions& options,
                 FrameView& frame, const cv::Mat1b* frameLuma = nullptr);
  // shading=guo with bilinear sampling.
  void composite(const UvMap& map, Texture& texture, TextureWrap wrap, double shadingWeight,
                 FrameView& frame);

 private:
  cv::Mat sampled_;  // scratch: texture samples over the box
  cv::Mat2f chromaUv_;
  cv::Mat1b chromaCoverage_;
  cv::Mat3b chromaSampled_;
  cv::Mat1b lumaScratch_;
  ShadeField shade_;
  std::vector<StripScratch> scratch_;  // one per chunk of strips (ParallelRows)
};

}  // namespace retexture
