// SPDX-License-Identifier: GPL-3.0-or-later
// Texture: loads the replacement image and keeps its BGR+luma and Y'CbCr forms.
#include "render/texture.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace retexture {

namespace {

uint8_t toByte(double v) {
  return cv::saturate_cast<uint8_t>(std::lround(v));
}

unsigned be16(const unsigned char* p) {
  return (unsigned(p[0]) << 8) | p[1];
}

unsigned be32(const unsigned char* p) {
  return (be16(p) << 16) | be16(p + 2);
}

// The image size from a PNG's IHDR or a JPEG's SOF header, without decoding; false for other
// formats or a truncated header (the decoder then judges the file).
bool headerSize(std::ifstream& in, cv::Size2d* size) {
  unsigned char h[24];
  if (!in.read(reinterpret_cast<char*>(h), sizeof h)) return false;
  if (h[0] == 0x89 && h[1] == 'P' && h[2] == 'N' && h[3] == 'G') {
    *size = cv::Size2d(be32(h + 16), be32(h + 20));
    return true;
  }
  if (h[0] != 0xFF || h[1] != 0xD8) return false;
  in.seekg(2);
  unsigned char m[9];
  // Walk the JPEG segments to the first start-of-frame (C0-CF except DHT C4, JPG C8, DAC CC).
  for (int segments = 0; segments < 1000 && in.read(reinterpret_cast<char*>(m), 4); ++segments) {
    if (m[0] != 0xFF) return false;
    const unsigned marker = m[1], length = be16(m + 2);
    if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
      if (!in.read(reinterpret_cast<char*>(m), 5)) return false;
      *size = cv::Size2d(be16(m + 3), be16(m + 1));
      return true;
    }
    if (length < 2) return false;
    in.seekg(length - 2, std::ios::cur);
  }
  return false;
}

std::string sizeText(cv::Size2d s) {
  return std::to_string(static_cast<long long>(s.width)) + "x" +
         std::to_string(static_cast<long long>(s.height));
}

Status tooLarge(const std::string& path, cv::Size2d size) {
  return Status::error("texture '" + path + "' is " + sizeText(size) + " pixels: more than " +
                       std::to_string(Texture::kHardMaxSide) + " on a side or " +
                       std::to_string(static_cast<long long>(Texture::kHardMaxPixels / 1e6)) +
                       " Mpx in all; scale it down (at most " +
                       std::to_string(Texture::kSoftMaxSide) + " px on a side is ever used)");
}

bool overHardLimit(cv::Size2d s) {
  return s.width > Texture::kHardMaxSide || s.height > Texture::kHardMaxSide ||
         s.width * s.height > Texture::kHardMaxPixels;
}

}  // namespace

Status Texture::load(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  // Checked first so a wrong path is our error alone, without OpenCV's log line.
  if (!file) return Status::error("cannot read texture '" + path + "'", StatusCode::NotFound);
  cv::Size2d declared;
  if (headerSize(file, &declared) && overHardLimit(declared)) return tooLarge(path, declared);
  file.close();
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
  if (overHardLimit(image.size())) return tooLarge(path, image.size());
  const int longSide = std::max(image.cols, image.rows);
  if (longSide <= kSoftMaxSide) {
    Status st = fromBgr(image);
    texelScale_ = 1.0;
    warning_.clear();
    return st;
  }
  const double f = static_cast<double>(kSoftMaxSide) / longSide;
  cv::Mat3b small;
  cv::resize(image, small,
             cv::Size(std::max(2, static_cast<int>(std::lround(image.cols * f))),
                      std::max(2, static_cast<int>(std::lround(image.rows * f)))),
             0, 0, cv::INTER_AREA);
  Status st = fromBgr(small);
  texelScale_ = static_cast<double>(small.cols) / image.cols;
  warning_ = "texture '" + path + "' is " + sizeText(image.size()) + " pixels: downscaled to " +
             sizeText(small.size()) + " (more detail than a frame can show)";
  return st;
}

Status Texture::fromBgr(const cv::Mat3b& bgr) {
  if (bgr.cols < 2 || bgr.rows < 2) return Status::error("texture is smaller than 2x2 pixels");
  texelScale_ = 1.0;
  warning_.clear();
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
  yuvLumaLevels_.clear();
  try {
    buildPyramid(bgry_, bgryLevels_);
    channelPyramid(bgryLevels_, 3, grayLevels_);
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
  channelPyramid(yuvLevels_, 0, yuvLumaLevels_);
  return yuv_;
}

const std::vector<cv::Mat>& Texture::yuvLevels(YuvMatrix matrix, bool limitedRange) {
  yuv(matrix, limitedRange);
  return yuvLevels_;
}

const std::vector<cv::Mat>& Texture::yuvLumaLevels(YuvMatrix matrix, bool limitedRange) {
  yuv(matrix, limitedRange);
  return yuvLumaLevels_;
}

void Texture::channelPyramid(const std::vector<cv::Mat>& levels, int channel,
                             std::vector<cv::Mat>& out) {
  out.resize(levels.size());
  for (size_t k = 0; k < levels.size(); ++k) cv::extractChannel(levels[k], out[k], channel);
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
