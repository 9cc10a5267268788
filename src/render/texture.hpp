// SPDX-License-Identifier: GPL-3.0-or-later
// Texture: the replacement texture as BGR+luma and Y'CbCr, each with its mip pyramid.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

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

  // Mip pyramids: level 0 is bgry() / yuv(); level k+1 is level k box-filtered 2x2 down (odd
  // sizes round up), down to a level whose shorter side is at most 2 px. Built once per texture
  // (per colorimetry for Y'CbCr), so that minified sampling costs no filtering per frame.
  const std::vector<cv::Mat>& bgryLevels() const { return bgryLevels_; }
  const std::vector<cv::Mat>& yuvLevels(YuvMatrix matrix, bool limitedRange);

  // The pyramid of `base` as described above (level 0 shares base's data).
  static void buildPyramid(const cv::Mat& base, std::vector<cv::Mat>& levels);

 private:
  cv::Mat3b bgr_;
  cv::Mat4b bgry_;
  cv::Mat3b yuv_;
  std::vector<cv::Mat> bgryLevels_, yuvLevels_;
  YuvMatrix yuvMatrix_ = YuvMatrix::Bt601;
  bool yuvLimited_ = true;
};

}  // namespace retexture
