// SPDX-License-Identifier: GPL-3.0-or-later
// maskedHighPass: a high-pass of the region only, by normalised convolution.
#include "tracking/band_pass.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "render/frame_buffer.hpp"

namespace retexture {

void maskedHighPass(const cv::Mat1b& image, const cv::Mat1b& mask, double sigma, cv::Mat1b& out,
                    HighPassBuffers& buffers) {
  CV_Assert(image.size() == mask.size());
  const cv::Size size = image.size();
  cv::Mat1f weight = FrameBuffer::viewOf(buffers.weight, size),
            weighted = FrameBuffer::viewOf(buffers.weighted, size);
  cv::Mat1f low = FrameBuffer::viewOf(buffers.low, size),
            norm = FrameBuffer::viewOf(buffers.norm, size);
  mask.convertTo(weight, CV_32F, 1.0 / 255.0);
  image.convertTo(weighted, CV_32F);
  cv::multiply(weighted, weight, weighted);
  // The images are views into larger buffers: the blur must not read the stale pixels beyond.
  const int border = cv::BORDER_REFLECT_101 | cv::BORDER_ISOLATED;
  cv::GaussianBlur(weighted, low, cv::Size(0, 0), sigma, 0.0, border);
  cv::GaussianBlur(weight, norm, cv::Size(0, 0), sigma, 0.0, border);
  out.create(image.size());
  const float gain = static_cast<float>(kBandPassGain);
  for (int y = 0; y < image.rows; ++y) {
    const uint8_t* i = image[y];
    const float *w = weight[y], *l = low[y], *n = norm[y];
    uint8_t* o = out[y];
    for (int x = 0; x < image.cols; ++x) {
      const float detail = n[x] > 1e-3f ? i[x] - l[x] / n[x] : 0.f;
      // Within about sigma of the outline the one-sided mean is biased by the shading's slope
      // (steep at a limb): that detail fades out instead of leaving a dark rim.
      const float fade = w[x] * std::min(1.f, std::max(0.f, 2.f * n[x] - 1.f));
      o[x] = cv::saturate_cast<uint8_t>(128.f + fade * gain * detail);
    }
  }
}

}  // namespace retexture
