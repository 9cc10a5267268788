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
  // Past this many pixels on a side a texture holds more detail than any frame can show: it is
  // downscaled on load, with a warning, and texelScale() says by how much.
  static constexpr int kSoftMaxSide = 4096;
  // Past these it is refused before decoding (a 20000x20000 PNG took 23 s and 4 GB to decode).
  static constexpr int kHardMaxSide = 16384;
  static constexpr double kHardMaxPixels = 64.0 * 1024 * 1024;

  // Loads a PNG or JPEG (alpha ignored). A missing file is NotFound, an unreadable or too large
  // one Invalid, each naming the file.
  Status load(const std::string& path);
  // From an 8-bit BGR image.
  Status fromBgr(const cv::Mat3b& bgr);

  bool empty() const { return bgry_.empty(); }
  int width() const { return bgry_.cols; }
  int height() const { return bgry_.rows; }
  // Loaded texels per texel of the file (1, or < 1 after a downscale): texture coordinates in
  // file pixels are multiplied by it, so that the texture looks the same.
  double texelScale() const { return texelScale_; }
  // Non-empty after a downscale: what was done, for the user.
  const std::string& warning() const { return warning_; }

  // B, G, R and BT.601 full-range luma Y, per texel: for RGB-family frames.
  const cv::Mat4b& bgry() const { return bgry_; }
  // Y, Cb, Cr per texel in the given matrix and range (cached; recomputed only when they change).
  const cv::Mat3b& yuv(YuvMatrix matrix, bool limitedRange);

  // Mip pyramids: level 0 is bgry() / yuv(); level k+1 is level k box-filtered 2x2 down (odd
  // sizes round up), down to a level whose shorter side is at most 2 px. Built once per texture
  // (per colorimetry for Y'CbCr), so that minified sampling costs no filtering per frame.
  const std::vector<cv::Mat>& bgryLevels() const { return bgryLevels_; }
  const std::vector<cv::Mat>& yuvLevels(YuvMatrix matrix, bool limitedRange);
  // The luma channel alone of those pyramids (one channel per level), for the frames' luma
  // planes: a one-channel remap costs about 70 % of a three-channel one (OpenCV 4.6, measured).
  const std::vector<cv::Mat>& grayLevels() const { return grayLevels_; }
  const std::vector<cv::Mat>& yuvLumaLevels(YuvMatrix matrix, bool limitedRange);

  // The pyramid of `base` as described above (level 0 shares base's data).
  static void buildPyramid(const cv::Mat& base, std::vector<cv::Mat>& levels);
  // Channel `channel` of every level of `levels`.
  static void channelPyramid(const std::vector<cv::Mat>& levels, int channel,
                             std::vector<cv::Mat>& out);

 private:
  cv::Mat3b bgr_;
  cv::Mat4b bgry_;
  cv::Mat3b yuv_;
  std::vector<cv::Mat> bgryLevels_, yuvLevels_;
  std::vector<cv::Mat> grayLevels_, yuvLumaLevels_;  // their luma channels
  YuvMatrix yuvMatrix_ = YuvMatrix::Bt601;
  bool yuvLimited_ = true;
  double texelScale_ = 1.0;
  std::string warning_;
};

}  // namespace retexture
