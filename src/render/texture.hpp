// SPDX-License-Identifier: GPL-3.0-or-later
// Texture: the replacement texture as BT.601 Y, Cb, Cr planes, ready for sampling.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "retexture/status.hpp"

namespace retexture {

class Texture {
 public:
  // Loads a PNG or JPEG (alpha ignored). A missing or unreadable file is an error naming it.
  Status load(const std::string& path);
  // From an 8-bit BGR image.
  Status fromBgr(const cv::Mat3b& bgr);

  bool empty() const { return ycrcb_.empty(); }
  int width() const { return ycrcb_.cols; }
  int height() const { return ycrcb_.rows; }
  // 3-channel 8-bit, channel order Y, Cr, Cb (OpenCV's COLOR_BGR2YCrCb), full range BT.601.
  const cv::Mat3b& ycrcb() const { return ycrcb_; }

 private:
  cv::Mat3b ycrcb_;
};

}  // namespace retexture
