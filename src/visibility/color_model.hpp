// SPDX-License-Identifier: GPL-3.0-or-later
// ColorModel: foreground/background GMMs learnt once at the key frame, tabulated per colour bin.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "retexture/status.hpp"

namespace retexture {

struct ColorModelOptions {
  int components = 5;           // per mixture
  int bandWidth = 48;           // px: background samples come from the region dilated by this
  int maxSamples = 20000;       // per mixture, taken on a regular stride
  double regularisation = 4.0;  // added to every covariance diagonal (squared 8-bit units)
  double maxCost = 40.0;        // -log likelihood clamp, nats
};

// Works on any 3-channel 8-bit colour space (BGR or Y'CbCr) as long as learning and cutting use
// the same one. Full covariances make the mixtures indifferent to a linear change of space.
class ColorModel {
 public:
  static constexpr int kBinBits = 5;  // 32 levels per channel, 32^3 bins
  static constexpr int kBins = 1 << (3 * kBinBits);

  static int binOf(const uint8_t* c) {
    constexpr int s = 8 - kBinBits;
    return ((c[0] >> s) << (2 * kBinBits)) | ((c[1] >> s) << kBinBits) | (c[2] >> s);
  }

  // image: the key frame; region: 8-bit, non-zero = foreground, same size. The background is the
  // band region-dilated-by-bandWidth minus the region; beta comes from the band's contrast.
  Status learn(const cv::Mat3b& image, const cv::Mat1b& region, const ColorModelOptions& options);

  bool empty() const { return fg_.empty(); }
  // -log p(colour | foreground or background) at the colour's bin centre, clamped to maxCost.
  float foregroundCost(int bin) const { return fg_[bin]; }
  float backgroundCost(int bin) const { return bg_[bin]; }
  // GrabCut's contrast constant 1 / (2 <|I_p - I_q|^2>) over 8-neighbours near the outline.
  double beta() const { return beta_; }

 private:
  std::vector<float> fg_, bg_;
  double beta_ = 0.0;
};

}  // namespace retexture
