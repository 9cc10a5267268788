// SPDX-License-Identifier: GPL-3.0-or-later
// ShadeField: half-resolution normalised low-pass of the region's luma and its robust level.
#include "render/shade_field.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "render/frame_buffer.hpp"

namespace retexture {

namespace {

constexpr double kHalfSigma = 1.0;  // half-resolution px: about 2 px of the frame
constexpr int kInside = 128;        // coverage counted as region for the level statistics
constexpr double kKneeQuantile = 0.97;
const cv::Size kNoCap(1 << 20, 1 << 20);  // the buffers follow the box, with 25 % slack

// The luma (0-255 bins) at quantiles q of a histogram with `total` counts.
float quantile(const int* hist, int total, double q) {
  const int want = static_cast<int>(q * total);
  int seen = 0;
  for (int v = 0; v < 256; ++v) {
    seen += hist[v];
    if (seen > want) return static_cast<float>(v);
  }
  return 255.f;
}

}  // namespace

void ShadeField::estimate(const cv::Mat1b& luma, const cv::Mat1b& coverage, int black) {
  albedo_ = 0.f;
  if (luma.empty() || luma.size() != coverage.size()) return;
  // Exactly half of the box's even part: OpenCV's 2x area and 2x linear resizes take their
  // fast paths only at an integer scale (an odd box's generic path cost 4x the whole estimate).
  // An odd last row or column takes the gain of its neighbour.
  const cv::Size half(luma.cols / 2, luma.rows / 2);
  if (half.width < 1 || half.height < 1) return;
  const cv::Rect even(0, 0, 2 * half.width, 2 * half.height);
  // The box changes size nearly every frame: views of kept buffers, so that nothing is allocated.
  FrameBuffer::reuseAs(halfLuma_, half, kNoCap, CV_8UC1);
  FrameBuffer::reuseAs(halfCoverage_, half, kNoCap, CV_8UC1);
  FrameBuffer::reuseAs(num_, half, kNoCap, CV_32FC1);
  FrameBuffer::reuseAs(den_, half, kNoCap, CV_32FC1);
  FrameBuffer::reuseAs(smooth_, half, kNoCap, CV_32FC1);
  FrameBuffer::reuseAs(gain_, luma.size(), kNoCap, CV_32FC1);
  cv::resize(luma(even), halfLuma_, half, 0, 0, cv::INTER_AREA);
  cv::resize(coverage(even), halfCoverage_, half, 0, 0, cv::INTER_AREA);
  // Normalised convolution: blur(luma * c) / blur(c), so that the background never counts.
  halfCoverage_.convertTo(den_, CV_32F, 1.0 / 255.0);
  halfLuma_.convertTo(num_, CV_32F, 1.0, -black);
  cv::multiply(num_, den_, num_);
  // ISOLATED: the views' buffers hold stale pixels beyond them, which the blur must not read
  // (without it the gain at the box's edges depended on what an earlier frame left there).
  const int border = cv::BORDER_REPLICATE | cv::BORDER_ISOLATED;
  cv::GaussianBlur(num_, num_, cv::Size(5, 5), kHalfSigma, kHalfSigma, border);
  cv::GaussianBlur(den_, den_, cv::Size(5, 5), kHalfSigma, kHalfSigma, border);
  int hist[256] = {};
  int total = 0;
  for (int r = 0; r < half.height; ++r) {
    const float* n = num_[r];
    const float* d = den_[r];
    const uint8_t* c = halfCoverage_[r];
    float* s = smooth_[r];
    for (int x = 0; x < half.width; ++x) {
      s[x] = d[x] > 1e-3f ? n[x] / d[x] : 0.f;
      if (c[x] >= kInside) {
        ++hist[std::min(std::max(cvRound(s[x]), 0), 255)];
        ++total;
      }
    }
  }
  if (total == 0) return;
  const float level = quantile(hist, total, 0.5);
  if (!(level >= 1.f)) return;  // a black region carries no shading to transfer
  knee_ = std::max(quantile(hist, total, kKneeQuantile), level);
  // gain = min(smooth, knee) / albedo, brought back to the box's full resolution.
  cv::min(smooth_, knee_, smooth_);
  smooth_ *= 1.f / level;
  cv::Mat1f evenGain = gain_(even);
  cv::resize(smooth_, evenGain, even.size(), 0, 0, cv::INTER_LINEAR);
  if (luma.cols > even.width) gain_.col(even.width - 1).copyTo(gain_.col(even.width));
  if (luma.rows > even.height) gain_.row(even.height - 1).copyTo(gain_.row(even.height));
  albedo_ = level;
}

}  // namespace retexture
