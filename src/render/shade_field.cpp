// SPDX-License-Identifier: GPL-3.0-or-later
// ShadeField: half-resolution normalised low-pass of the region's luma and its robust level.
#include "render/shade_field.hpp"

#include <algorithm>
#include <opencv2/core/hal/intrin.hpp>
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

// s = n / d where d > 1e-3, else 0 (n pixels): normalised convolution's division.
void normalise(const float* num, const float* den, int n, float* s) {
  int x = 0;
#if CV_SIMD128
  const cv::v_float32x4 eps = cv::v_setall_f32(1e-3f), zero = cv::v_setzero_f32();
  for (; x + 4 <= n; x += 4) {
    const cv::v_float32x4 d = cv::v_load(den + x);
    const cv::v_float32x4 ok = d > eps;
    cv::v_store(s + x, cv::v_select(ok, cv::v_load(num + x) / cv::v_select(ok, d, eps), zero));
  }
#endif
  for (; x < n; ++x) s[x] = den[x] > 1e-3f ? num[x] / den[x] : 0.f;
}

}  // namespace

void ShadeField::estimate(const cv::Mat1b& luma, const cv::Mat1b& coverage, int black) {
  albedo_ = 0.f;
  box_ = luma.size();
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
    normalise(num_[r], den_[r], half.width, smooth_[r]);
    // The level statistics from every other half-size row and column (a sixteenth of the box's
    // pixels): the median and the knee of a smooth field need no more.
    if (r & 1) continue;
    const float* s = smooth_[r];
    const uint8_t* c = halfCoverage_[r];
    for (int x = 0; x < half.width; x += 2)
      if (c[x] >= kInside) {
        ++hist[std::min(std::max(cvRound(s[x]), 0), 255)];
        ++total;
      }
  }
  if (total == 0) return;
  const float level = quantile(hist, total, 0.5);
  if (!(level >= 1.f)) return;  // a black region carries no shading to transfer
  knee_ = std::max(quantile(hist, total, kKneeQuantile), level);
  // gain = min(smooth, knee) / albedo, at half size: gainRow() brings it up where it is used.
  cv::min(smooth_, knee_, smooth_);
  smooth_ *= 1.f / level;
  albedo_ = level;
}

void ShadeField::gainRow(int y, float* out, std::vector<float>& scratch) const {
  const int hw = smooth_.cols, hh = smooth_.rows, cols = box_.width;
  if (!valid()) {
    std::fill(out, out + cols, 0.f);
    return;
  }
  // Source row (y + 0.5) / 2 - 0.5 of the half-size field: 3/4 of row y / 2 and 1/4 of the row
  // above (y even) or below (y odd), clamped at the edges, as cv::resize does.
  y = std::min(std::max(y, 0), 2 * hh - 1);
  const int j = y / 2, k = (y & 1) ? std::min(j + 1, hh - 1) : std::max(j - 1, 0);
  const float* a = smooth_[j];
  const float* b = smooth_[k];
  scratch.resize(hw);
  float* v = scratch.data();  // the vertical blend
  for (int x = 0; x < hw; ++x) v[x] = 0.75f * a[x] + 0.25f * b[x];
  // Output columns 2x and 2x + 1: 3/4 of v[x] and 1/4 of its left and right neighbour.
  auto pair = [&](int x) {
    out[2 * x] = 0.25f * v[std::max(x - 1, 0)] + 0.75f * v[x];
    out[2 * x + 1] = 0.75f * v[x] + 0.25f * v[std::min(x + 1, hw - 1)];
  };
  pair(0);
  int x = 1;
#if CV_SIMD128
  const cv::v_float32x4 q = cv::v_setall_f32(0.25f), t = cv::v_setall_f32(0.75f);
  for (; x + 5 <= hw; x += 4) {
    const cv::v_float32x4 c = cv::v_load(v + x);
    cv::v_store_interleave(out + 2 * x, q * cv::v_load(v + x - 1) + t * c,
                           t * c + q * cv::v_load(v + x + 1));
  }
#endif
  for (; x < hw; ++x) pair(x);
  if (cols > 2 * hw) out[2 * hw] = out[2 * hw - 1];
}

cv::Mat1f ShadeField::gain() const {
  cv::Mat1f g(box_, 0.f);
  std::vector<float> scratch;
  for (int y = 0; y < box_.height; ++y) gainRow(y, g[y], scratch);
  return g;
}

}  // namespace retexture
