// SPDX-License-Identifier: GPL-3.0-or-later
// Texture: loads the replacement image and keeps its BGR+luma and Y'CbCr forms.
#include "render/texture.hpp"

#include <fstream>

#include <cmath>
#include <opencv2/imgcodecs.hpp>

namespace retexture {

namespace {

uint8_t toByte(double v) {
  return cv::saturate_cast<uint8_t>(std::lround(v));
}

}  // namespace

Status Texture::load(const std::string& path) {
  // Checked first so a wrong path is our error alone, without OpenCV's log line.
  if (!std::ifstream(path)) return Status::error("cannot read texture '" + path + "'");
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty() || image.type() != CV_8UC3)
    return Status::error("cannot read texture '" + path + "'");
  if (image.cols < 2 || image.rows < 2)
    return Status::error("texture '" + path + "' is smaller than 2x2 pixels");
  return fromBgr(image);
}

Status Texture::fromBgr(const cv::Mat3b& bgr) {
  if (bgr.cols < 2 || bgr.rows < 2) return Status::error("texture is smaller than 2x2 pixels");
  bgr_ = bgr.clone();
  bgry_.create(bgr_.size());
  for (int y = 0; y < bgr_.rows; ++y) {
    const cv::Vec3b* src = bgr_[y];
    cv::Vec4b* dst = bgry_[y];
    for (int x = 0; x < bgr_.cols; ++x) {
      const cv::Vec3b& p = src[x];
      dst[x] = cv::Vec4b(p[0], p[1], p[2], toByte(0.299 * p[2] + 0.587 * p[1] + 0.114 * p[0]));
    }
  }
  yuv_.release();  // recomputed on demand for the frame's colorimetry
  return Status::success();
}

const cv::Mat3b& Texture::yuv(YuvMatrix matrix, bool limitedRange) {
  if (!yuv_.empty() && yuvMatrix_ == matrix && yuvLimited_ == limitedRange) return yuv_;
  const double kr = matrix == YuvMatrix::Bt709 ? 0.2126 : 0.299;
  const double kb = matrix == YuvMatrix::Bt709 ? 0.0722 : 0.114;
  const double kg = 1.0 - kr - kb;
  // Full range keeps Y in 0-255; limited squeezes Y into 16-235 and Cb/Cr into 16-240.
  const double ys = limitedRange ? 219.0 / 255.0 : 1.0, yo = limitedRange ? 16.0 : 0.0;
  const double cs = limitedRange ? 224.0 / 255.0 : 1.0;
  yuv_.create(bgr_.size());
  for (int y = 0; y < bgr_.rows; ++y) {
    const cv::Vec3b* src = bgr_[y];
    cv::Vec3b* dst = yuv_[y];
    for (int x = 0; x < bgr_.cols; ++x) {
      const double b = src[x][0], g = src[x][1], r = src[x][2];
      const double luma = kr * r + kg * g + kb * b;
      const double cb = (b - luma) / (2.0 * (1.0 - kb)), cr = (r - luma) / (2.0 * (1.0 - kr));
      dst[x] = cv::Vec3b(toByte(yo + ys * luma), toByte(128.0 + cs * cb), toByte(128.0 + cs * cr));
    }
  }
  yuvMatrix_ = matrix;
  yuvLimited_ = limitedRange;
  return yuv_;
}

}  // namespace retexture
