// SPDX-License-Identifier: GPL-3.0-or-later
// SeamEnergy: how visible a synthesized texture's patch seams are, against its swatch's own
// texture.
#pragma once

#include <opencv2/core.hpp>

namespace retexture {

struct SeamEnergyReport {
  double seam = 0.0;    // mean |I(p) - I(q)|^2 (RGB) over neighbour pairs from different patches
  double swatch = 0.0;  // the same over every neighbour pair of the swatch
  double ratio = 0.0;   // seam / swatch: about 1 where seams look like the texture itself
  int seamPairs = 0;
  // Mean over every neighbour pair within `band` px of a seam, / the swatch's: a seam smoothed
  // over a few pixels scores lower here, one only moved off the patch border does not.
  double bandRatio = 0.0;
};

class SeamEnergy {
 public:
  // texture, patches: as SwatchSynthesizer returns them. wrap: also the pairs across the
  // texture's opposite edges (a tileable texture must hide those seams too).
  static SeamEnergyReport measure(const cv::Mat3b& texture, const cv::Mat1i& patches,
                                  const cv::Mat3b& swatch, bool wrap, int band = 2);
  // Mean squared RGB difference of 4-neighbours (pairs across the edges too if wrap).
  static double meanGradientEnergy(const cv::Mat3b& image, bool wrap);
};

}  // namespace retexture
