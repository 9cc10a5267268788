// SPDX-License-Identifier: GPL-3.0-or-later
// CoordinateTexture: a pair of textures whose colours encode their own texture coordinates.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "retexture/status.hpp"

namespace retexture::metrics {

// The same frame is retextured twice (at shading weight 1, where the output shows the texture's
// colour exactly):
//   coarse: R = u * 255 / (N - 1), G = v * 255 / (N - 1), B = 0     (about 4 px per level at N =
//   1024) fine:   R = (u mod 64) * 4 + 2, G = (v mod 64) * 4 + 2, B = 255  (1/4 px per level)
// The fine code is unwrapped with the coarse one; B gives the compositing alpha exactly, since
// out_fine.B - out_coarse.B = alpha * 255 whatever the input pixel was.
class CoordinateTexture {
 public:
  static constexpr int kFinePeriod = 64;
  static constexpr int kFineLevels = 4;  // levels per texture px
  static constexpr int kFineBias = 2;    // keeps codes off 0 and 255

  explicit CoordinateTexture(int size);
  // 1024 up to 800 px frames, else 2048: the region's coordinates must never reach the edge.
  static int sizeFor(cv::Size frame);

  int size() const { return size_; }
  const cv::Mat3b& coarse() const { return coarse_; }
  const cv::Mat3b& fine() const { return fine_; }
  Status write(const std::string& coarsePath, const std::string& finePath) const;

  // Reference compositor: frame = alpha * texture(uv) + (1 - alpha) * frame, bilinear, clamped.
  static void paint(const cv::Mat3b& texture, const cv::Mat2f& uv, const cv::Mat1f& alpha,
                    cv::Mat3b& frame);

 private:
  int size_;
  cv::Mat3b coarse_, fine_;
};

}  // namespace retexture::metrics
