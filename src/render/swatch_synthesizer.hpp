// SPDX-License-Identifier: GPL-3.0-or-later
// SwatchSynthesizer: a large, seamless texture quilted from a small swatch with graph-cut seams.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "render/patch_placer.hpp"
#include "render/quilt_canvas.hpp"
#include "render/seam_blender.hpp"
#include "retexture/status.hpp"

namespace retexture {

struct SwatchOptions {
  // Patch side in px; 0 = half the swatch's shorter side, 8 to 64: large enough to carry the
  // texture's elements, small enough to leave many places in the swatch to take it from.
  int patchSize = 0;
  // Share of the patch side laid over texture already placed (where the seam is cut), 0.1-0.5.
  double overlap = 0.25;
  // Candidates: swatch places whose overlap SSD is within (1 + tolerance) of the best; one is
  // drawn at random, so that the result does not repeat the same patch (Efros-Freeman: 0.1).
  double tolerance = 0.1;
  // Gaussian sigma (px) of a smooth colour correction of each patch that cancels its mismatch
  // with the texture along the seam, as it is placed: the cheap stand-in for gradient-domain
  // blending used before `blend` (noise-128: seam ratio 2.1 -> 1.0, coarse noise 1.9), off by
  // default since the blend does better alone and 40 ms sooner (docs/swatch.md). 0 = off, to 16.
  double reconcile = 0.0;
  // Blend the whole quilt's seams in the gradient domain at the end (SeamBlender): the steps
  // across seams become the patches' own (coarse noise, 64 px swatch: seam ratio 1.91 -> 0.95).
  bool blend = true;
  // The canvas wraps around: the result tiles without a seam (for TextureWrap::Repeat).
  bool tileable = true;
  uint64_t seed = 1;  // same seed, swatch and size: the same texture, bit for bit

  Status check() const;
};

class SwatchSynthesizer {
 public:
  static constexpr int kMinSwatchSide = 16;
  // A larger image is a texture of its own; the search cost grows with the swatch's area.
  static constexpr int kMaxSwatchSide = 256;
  static constexpr int kMaxOutputSide = 4096;

  explicit SwatchSynthesizer(const SwatchOptions& options = {});

  // Empty, smaller than kMinSwatchSide or larger than kMaxSwatchSide on a side: refused.
  static Status checkSwatch(const cv::Mat3b& swatch);
  // A PNG or JPEG swatch (alpha ignored), checked; a missing file is NotFound.
  static Status load(const std::string& path, cv::Mat3b& swatch);

  // Patches in raster order (Kwatra et al. 2003, entire-patch matching): each one is taken from
  // the swatch place whose pixels best match (SSD, cv::matchTemplate over the overlap mask) the
  // texture it overlaps, drawn among the near-best with a generator seeded by options.seed (never
  // cv::theRNG(): see PinnedRng), and joined to it along the minimum-error seam (SeamCut).
  // Sides of size: 2 patches (tileable) or 1 px, to kMaxOutputSide. patches (optional): per
  // texel, the index of the patch it came from (SeamEnergy measures across their borders).
  Status synthesize(const cv::Mat3b& swatch, cv::Size size, cv::Mat3b& out,
                    cv::Mat1i* patches = nullptr);

  // The patch side used for a swatch of this size.
  int patchSide(cv::Size swatch) const;
  const SwatchOptions& options() const { return options_; }

 private:
  // Patch indices (row * columns + column) by wave; a wave's patches are placed at once.
  static std::vector<std::vector<int>> wavePlan(const std::vector<int>& xs,
                                                const std::vector<int>& ys, int side,
                                                cv::Size canvas, bool wrap);
  // One wave, shared out between the placers.
  Status placeWave(const std::vector<int>& wave, const std::vector<int>& xs,
                   const std::vector<int>& ys, QuiltCanvas& canvas);

  SwatchOptions options_;
  std::array<std::unique_ptr<PatchPlacer>, 2> placers_;
  SeamBlender blender_;
  std::vector<PatchPlacement> placements_;  // by patch index
};

}  // namespace retexture
