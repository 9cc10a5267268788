// SPDX-License-Identifier: GPL-3.0-or-later
// CoordinateTexture: building, writing and applying the coordinate textures.
#include "metrics/coordinate_texture.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace retexture::metrics {

CoordinateTexture::CoordinateTexture(int size) : size_(size) {
  coarse_.create(size, size);
  fine_.create(size, size);
  const double k = 255.0 / (size - 1);
  for (int v = 0; v < size; ++v) {
    for (int u = 0; u < size; ++u) {
      coarse_(v, u) = cv::Vec3b(0, cv::saturate_cast<uchar>(std::lround(v * k)),
                                cv::saturate_cast<uchar>(std::lround(u * k)));
      fine_(v, u) = cv::Vec3b(255, static_cast<uchar>((v % kFinePeriod) * kFineLevels + kFineBias),
                              static_cast<uchar>((u % kFinePeriod) * kFineLevels + kFineBias));
    }
  }
}

int CoordinateTexture::sizeFor(cv::Size frame) {
  return std::max(frame.width, frame.height) <= 800 ? 1024 : 2048;
}

Status CoordinateTexture::write(const std::string& coarsePath, const std::string& finePath) const {
  try {
    if (!cv::imwrite(coarsePath, coarse_)) return Status::error("cannot write " + coarsePath);
    if (!cv::imwrite(finePath, fine_)) return Status::error("cannot write " + finePath);
  } catch (const cv::Exception& e) {
    return Status::error(std::string("cannot write coordinate textures: ") + e.what());
  }
  return Status::success();
}

void CoordinateTexture::paint(const cv::Mat3b& texture, const cv::Mat2f& uv, const cv::Mat1f& alpha,
                              cv::Mat3b& frame) {
  cv::Mat3b sampled;
  cv::remap(texture, sampled, uv, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  for (int y = 0; y < frame.rows; ++y) {
    for (int x = 0; x < frame.cols; ++x) {
      const float a = alpha(y, x);
      if (a <= 0) continue;
      cv::Vec3b& p = frame(y, x);
      const cv::Vec3b& t = sampled(y, x);
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>(a * t[c] + (1 - a) * p[c]);
    }
  }
}

}  // namespace retexture::metrics
