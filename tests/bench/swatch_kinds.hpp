// SPDX-License-Identifier: GPL-3.0-or-later
// SwatchKinds: generated swatches for the synthesis tests and bench (regular, stochastic, natural).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

namespace retexture {

class SwatchKinds {
 public:
  // Staggered bricks with mortar, exactly periodic (16 x 16 px): matches must find the period.
  static cv::Mat3b bricks(int side);
  // Blurred coloured noise (Gaussian, sigma `grain` px): stationary, no structure to align.
  static cv::Mat3b noise(int side, uint64_t seed, double grain = 1.5);
  // Pebbles: Voronoi cells of varied colour, shaded darker towards their borders, with grain.
  static cv::Mat3b pebbles(int side, uint64_t seed);
  // Vertical weave-like stripes whose phase wanders: anisotropic structure a seam can break.
  static cv::Mat3b grain(int side, uint64_t seed);
  // By name: bricks, noise, pebbles or grain; empty for another name.
  static cv::Mat3b byName(const std::string& name, int side, uint64_t seed);
};

}  // namespace retexture
