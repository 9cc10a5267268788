// SPDX-License-Identifier: GPL-3.0-or-later
// LookMeter: shading accuracy, outline coverage, shimmer and render cost against the rendered
// truth.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "generator/clip_frame.hpp"
#include "generator/scene_config.hpp"
#include "retexture/engine_config.hpp"
#include "retexture/status.hpp"

namespace retexture::bench {

struct ShadingResult {
  double medianError = -1;  // median |(Yout / Ytex) / gain / shade - 1| over frames and pixels
  double gain = 0;          // the one scale fitted at the key frame (the albedo's level is unknown)
  long pixels = 0;
};

struct OutlineResult {
  double keyMae = -1;      // key frame: mean |coverage - true fractional coverage| on the outline
  double trackedMae = -1;  // frames 1..N-1, mean of the per-frame values
  // The same output's coverage thresholded at 1/2: what a binary outline would score.
  double keyBinaryMae = -1, trackedBinaryMae = -1;
};

struct ShimmerResult {
  double inputStd = -1, outputStd = -1;  // mean temporal std of luma inside the region, levels
};

struct CostResult {
  // Mean warp + composite per frame, frames 1..N-1: before (guo, bilinear), each change alone
  // (ratio shading, trilinear filtering), and both (the defaults).
  double beforeMs = -1, ratioMs = -1, trilinearMs = -1, afterMs = -1;
  // The same with visibility=false, before (guo, bilinear, no outline matte) and after (defaults:
  // ratio, trilinear and the outline matte, which runs only without a visibility cut).
  double noCutBeforeMs = -1, noCutAfterMs = -1;
  // Median over frames 1..N-1 of each frame's after minus before, with and without visibility.
  double addedMs = -1, noCutAddedMs = -1;
};

class LookMeter {
 public:
  using Tweak = std::function<void(EngineConfig&)>;

  // Renders `config`'s clip (all frames, with ground truth).
  static Status render(const synth::SceneConfig& config, std::vector<synth::ClipFrame>& frames);

  // Shading at weight 0: the output luma over the texture's own luma (an engine at weight 1 on the
  // same frames gives it) against the true shade, on full-coverage pixels 3 px inside the region.
  // A single gain is fitted (median at the key frame): only relative shading is observable.
  static ShadingResult shading(const std::vector<synth::ClipFrame>& frames, ShadingModel model);
  // Coverage read back from a constant-colour texture at weight 1 (alpha = (O - I) . (T - I) /
  // |T - I|^2) against the rendered fractional coverage, on the outline: pixels whose true
  // coverage is fractional and their 8-neighbours.
  static OutlineResult outline(const std::vector<synth::ClipFrame>& frames, bool visibility,
                               const Tweak& tweak = {});
  // A still clip: temporal std of the output luma (default look, fine checker) and of the input.
  static ShimmerResult shimmer(const std::vector<synth::ClipFrame>& frames, TextureFilter filter,
                               double textureScale);
  // Warp + composite time of today's render (guo, bilinear) and the new one (ratio, trilinear),
  // two engines fed the same frames alternately so that machine load hits both alike.
  // i420: the frames as I420 (planar YUV, as webcams give), else BGR.
  static CostResult cost(const std::vector<synth::ClipFrame>& frames, bool i420 = false);

  // Test textures: smooth colourful blobs, and a checker of `cell`-texel squares.
  static cv::Mat3b blobTexture(int size);
  static cv::Mat3b checkerTexture(int size, int cell);
};

}  // namespace retexture::bench
