// SPDX-License-Identifier: GPL-3.0-or-later
// Texture: loads the replacement image and keeps its BGR+luma and Y'CbCr forms.
#include "render/texture.hpp"

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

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
  yuvLevels_.clear();
  try {
    buildPyramid(bgry_, bgryLevels_);
  } catch (const cv::Exception&) {
    return Status::error("texture: cannot build its mip pyramid");
  }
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
  buildPyramid(yuv_, yuvLevels_);
  return yuv_;
}

const std::vector<cv::Mat>& Texture::yuvLevels(YuvMatrix matrix, bool limitedRange) {
  yuv(matrix, limitedRange);
  return yuvLevels_;
}

void Texture::buildPyramid(const cv::Mat& base, std::vector<cv::Mat>& levels) {
  levels.assign(1, base);
  while (std::min(levels.back().cols, levels.back().rows) > 2) {
    const cv::Mat& prev = levels.back();
    cv::Mat next;
    // INTER_AREA at a factor of (almost) 2 is the 2x2 box filter: the standard mip prefilter.
    cv::resize(prev, next, cv::Size((prev.cols + 1) / 2, (prev.rows + 1) / 2), 0, 0,
               cv::INTER_AREA);
    levels.push_back(next);
  }
}

}  // namespace retexture
