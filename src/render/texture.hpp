// SPDX-License-Identifier: GPL-3.0-or-later
// Texture: the replacement texture, kept as BGR+luma and as Y'CbCr for the frame's colorimetry.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "retexture/frame_view.hpp"
#include "retexture/status.hpp"

namespace retexture {

class Texture {
 public:
  // Loads a PNG or JPEG (alpha ignored). A missing or unreadable file is an error naming it.
  Status load(const std::string& path);
  // From an 8-bit BGR image.
  Status fromBgr(const cv::Mat3b& bgr);

  bool empty() const { return bgry_.empty(); }
  int width() const { return bgry_.cols; }
  int height() const { return bgry_.rows; }

  // B, G, R and BT.601 full-range luma Y, per texel: for RGB-family frames.
  const cv::Mat4b& bgry() const { return bgry_; }
  // Y, Cb, Cr per texel in the given matrix and range (cached; recomputed only when they change).
  const cv::Mat3b& yuv(YuvMatrix matrix, bool limitedRange);

 private:
  cv::Mat3b bgr_;
  cv::Mat4b bgry_;
  cv::Mat3b yuv_;
  YuvMatrix yuvMatrix_ = YuvMatrix::Bt601;
  bool yuvLimited_ = true;
};

}  // namespace retexture
