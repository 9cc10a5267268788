// SPDX-License-Identifier: GPL-3.0-or-later
// ShadeField: half-resolution normalised low-pass of the region's luma and its robust level.
#include "render/shade_field.hpp"

#include <algorithm>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "render/frame_buffer.hpp"
#include "render/parallel_rows.hpp"

namespace retexture {

namespace {

constexpr double kHalfSigma = 1.0;  // half-resolution px: about 2 px of the frame
constexpr float kInside = 0.5f;     // mean coverage counted as region for the level statistics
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

// Sigma-1 5-tap Gaussian weights, as cv::getGaussianKernel(5, 1.0) gives them.
struct Taps {
  float outer, inner, centre;
};

Taps gaussianTaps() {
  const cv::Mat k = cv::getGaussianKernel(5, kHalfSigma, CV_32F);
  return {k.at<float>(0), k.at<float>(1), k.at<float>(2)};
}

// Half-size row j: den the 2x2 mean of the coverage (0-1) and num (2x2 mean luma - black) * den,
// from box rows 2j and 2j + 1, half columns [0, hw).
void halfRow(const cv::Mat1b& luma, const cv::Mat1b& coverage, int j, int hw, float black,
             float* num, float* den) {
  const uint8_t *l0 = luma[2 * j], *l1 = luma[2 * j + 1];
  const uint8_t *c0 = coverage[2 * j], *c1 = coverage[2 * j + 1];
  int x = 0;
#if CV_SIMD128
  const cv::v_float32x4 kl = cv::v_setall_f32(0.25f), kc = cv::v_setall_f32(0.25f / 255.f),
                        b = cv::v_setall_f32(black);
  const cv::v_uint32x4 low = cv::v_setall_u32(0xFFFF);
  // The 2x2 sums of 8 half pixels (16 bytes of two rows), as floats: 4 from each 16-bit half.
  auto sums = [&](const uint8_t* r0, const uint8_t* r1, cv::v_float32x4& a, cv::v_float32x4& c) {
    cv::v_uint16x8 a0, a1, b0, b1;
    cv::v_expand(cv::v_load(r0 + 2 * x), a0, a1);
    cv::v_expand(cv::v_load(r1 + 2 * x), b0, b1);
    const cv::v_uint32x4 s0 = cv::v_reinterpret_as_u32(a0 + b0);
    const cv::v_uint32x4 s1 = cv::v_reinterpret_as_u32(a1 + b1);
    a = cv::v_cvt_f32(cv::v_reinterpret_as_s32((s0 & low) + (s0 >> 16)));
    c = cv::v_cvt_f32(cv::v_reinterpret_as_s32((s1 & low) + (s1 >> 16)));
  };
  for (; x + 8 <= hw; x += 8) {
    cv::v_float32x4 la, lb, ca, cb;
    sums(l0, l1, la, lb);
    sums(c0, c1, ca, cb);
    const cv::v_float32x4 da = ca * kc, db = cb * kc;
    cv::v_store(den + x, da);
    cv::v_store(den + x + 4, db);
    cv::v_store(num + x, (la * kl - b) * da);
    cv::v_store(num + x + 4, (lb * kl - b) * db);
  }
#endif
  for (; x < hw; ++x) {
    const int c = c0[2 * x] + c0[2 * x + 1] + c1[2 * x] + c1[2 * x + 1];
    const int l = l0[2 * x] + l0[2 * x + 1] + l1[2 * x] + l1[2 * x + 1];
    den[x] = static_cast<float>(c) * (0.25f / 255.f);
    num[x] = (static_cast<float>(l) * 0.25f - black) * den[x];
  }
}

// out = the 5-tap blur of in along the row (n values, replicated border).
void blurRow(const float* in, int n, const Taps& k, float* out) {
  auto at = [&](int x) { return in[std::min(std::max(x, 0), n - 1)]; };
  auto one = [&](int x) {
    out[x] =
        k.outer * (at(x - 2) + at(x + 2)) + k.inner * (at(x - 1) + at(x + 1)) + k.centre * in[x];
  };
  int x = 0;
  for (; x < std::min(2, n); ++x) one(x);
#if CV_SIMD128
  const cv::v_float32x4 ko = cv::v_setall_f32(k.outer), ki = cv::v_setall_f32(k.inner),
                        kc = cv::v_setall_f32(k.centre);
  for (; x + 6 <= n; x += 4)
    cv::v_store(out + x, ko * (cv::v_load(in + x - 2) + cv::v_load(in + x + 2)) +
                             ki * (cv::v_load(in + x - 1) + cv::v_load(in + x + 1)) +
                             kc * cv::v_load(in + x));
#endif
  for (; x < n; ++x) one(x);
}

// s = blur(num) / blur(den) down the five rows r[0..4] (centre r[2]) where blur(den) > 1e-3,
// else 0: normalised convolution's vertical pass and division in one.
void normaliseRow(const float* const* num, const float* const* den, int n, const Taps& k,
                  float* s) {
  auto v = [&](const float* const* r, int x) {
    return k.outer * (r[0][x] + r[4][x]) + k.inner * (r[1][x] + r[3][x]) + k.centre * r[2][x];
  };
  int x = 0;
#if CV_SIMD128
  const cv::v_float32x4 ko = cv::v_setall_f32(k.outer), ki = cv::v_setall_f32(k.inner),
                        kc = cv::v_setall_f32(k.centre);
  auto vv = [&](const float* const* r) {
    return ko * (cv::v_load(r[0] + x) + cv::v_load(r[4] + x)) +
           ki * (cv::v_load(r[1] + x) + cv::v_load(r[3] + x)) + kc * cv::v_load(r[2] + x);
  };
  const cv::v_float32x4 eps = cv::v_setall_f32(1e-3f), zero = cv::v_setzero_f32();
  for (; x + 4 <= n; x += 4) {
    const cv::v_float32x4 d = vv(den), ok = d > eps;
    cv::v_store(s + x, cv::v_select(ok, vv(num) / cv::v_select(ok, d, eps), zero));
  }
#endif
  for (; x < n; ++x) {
    const float d = v(den, x);
    s[x] = d > 1e-3f ? v(num, x) / d : 0.f;
  }
}

// s = min(s, cap) * scale over n values.
void capRow(float* s, int n, float cap, float scale) {
  int x = 0;
#if CV_SIMD128
  const cv::v_float32x4 c = cv::v_setall_f32(cap), k = cv::v_setall_f32(scale);
  for (; x + 4 <= n; x += 4) cv::v_store(s + x, cv::v_min(cv::v_load(s + x), c) * k);
#endif
  for (; x < n; ++x) s[x] = std::min(s[x], cap) * scale;
}

// Adds the values of s at even columns [0, n) whose coverage c is at least kInside to the four
// histograms in turn (a smooth field hits one bin over and over, and each increment would wait
// on the previous one's store); returns how many were added.
int addToHistograms(const float* s, const float* c, int n, int (*hist)[256]) {
  int added = 0;
  int x = 0;
#if CV_SIMD128
  const cv::v_float32x4 inside = cv::v_setall_f32(kInside);
  const cv::v_int32x4 lo = cv::v_setzero_s32(), hi = cv::v_setall_s32(255),
                      none = cv::v_setall_s32(-1);
  int bins[4];
  for (; x + 8 <= n; x += 8) {  // the even columns of 8
    cv::v_float32x4 se, so, ce, co;
    cv::v_load_deinterleave(s + x, se, so);
    cv::v_load_deinterleave(c + x, ce, co);
    const cv::v_int32x4 bin = cv::v_min(cv::v_max(cv::v_round(se), lo), hi);
    cv::v_store(bins, cv::v_select(cv::v_reinterpret_as_s32(ce >= inside), bin, none));
    for (int i = 0; i < 4; ++i)
      if (bins[i] >= 0) ++hist[i][bins[i]], ++added;
  }
#endif
  for (; x < n; x += 2)
    if (c[x] >= kInside) ++hist[added & 3][std::min(std::max(cvRound(s[x]), 0), 255)], ++added;
  return added;
}

}  // namespace

// The half-size area means, the separable blur of num and den and the division run in one pass
// over five kept rows: against OpenCV's two INTER_AREA resizes, two conversions, a multiply and
// two GaussianBlur calls on separate images, the estimate fell from 0.175 to 0.131 ms on a
// 540x600 box (the blurs of the small half-size images had cost 0.04 ms each).
void ShadeField::estimateBand(const cv::Mat1b& luma, const cv::Mat1b& coverage, float black, int j0,
                              int j1, Band& band) {
  const int hw = smooth_.cols, hh = smooth_.rows;
  if (band.rows.size() < static_cast<size_t>(16 * hw)) band.rows.resize(16 * hw);
  // Ring slot r % 5 holds half row r: the horizontally blurred num and den, and the raw den;
  // the last row is the raw num's scratch.
  auto slot = [&](int r, int part) { return band.rows.data() + ((r % 5) * 3 + part) * hw; };
  float* rawNum = band.rows.data() + 15 * hw;
  static const Taps taps = gaussianTaps();
  std::fill(&band.hist[0][0], &band.hist[0][0] + 4 * 256, 0);
  band.total = 0;
  int made = std::max(j0 - 2, 0);  // half rows [j0 - 2, made) are in the ring
  for (int j = j0; j < j1; ++j) {
    for (; made < std::min(j + 3, hh); ++made) {
      float* rawDen = slot(made, 2);
      halfRow(luma, coverage, made, hw, black, rawNum, rawDen);
      blurRow(rawNum, hw, taps, slot(made, 0));
      blurRow(rawDen, hw, taps, slot(made, 1));
    }
    const float* num[5];
    const float* den[5];
    for (int k = 0; k < 5; ++k) {
      const int r = std::min(std::max(j + k - 2, 0), hh - 1);
      num[k] = slot(r, 0), den[k] = slot(r, 1);
    }
    float* s = smooth_[j];
    normaliseRow(num, den, hw, taps, s);
    // The level statistics from every other half-size row and column (a sixteenth of the box's
    // pixels): the median and the knee of a smooth field need no more.
    if (!(j & 1)) band.total += addToHistograms(s, slot(j, 2), hw, band.hist);
  }
}

void ShadeField::estimate(const cv::Mat1b& luma, const cv::Mat1b& coverage, int black) {
  albedo_ = 0.f;
  box_ = luma.size();
  if (luma.empty() || luma.size() != coverage.size()) return;
  // Exactly half of the box's even part; an odd last row or column takes its neighbour's gain.
  const int hw = luma.cols / 2, hh = luma.rows / 2;
  if (hw < 1 || hh < 1) return;
  // The box changes size nearly every frame: views of kept buffers, so that nothing is allocated.
  FrameBuffer::reuseAs(smooth_, {hw, hh}, kNoCap, CV_32FC1);
  // Bands of half rows, one per chunk, each with its own ring (two rows of halo computed twice)
  // and histograms: the estimate ran alone on one core while the compositor's strips used both.
  const int bands = ParallelRows::chunks(std::min(hh / 8, cv::getNumThreads()), luma.size().area());
  if (bands_.size() < static_cast<size_t>(bands)) bands_.resize(bands);
  ParallelRows::forEach(bands, bands, [&](int b, int) {
    estimateBand(luma, coverage, static_cast<float>(black), hh * b / bands, hh * (b + 1) / bands,
                 bands_[b]);
  });
  int hist[256] = {};
  int total = 0;
  for (int b = 0; b < bands; ++b) {
    for (int v = 0; v < 256; ++v)
      hist[v] +=
          bands_[b].hist[0][v] + bands_[b].hist[1][v] + bands_[b].hist[2][v] + bands_[b].hist[3][v];
    total += bands_[b].total;
  }
  if (total == 0) return;
  const float level = quantile(hist, total, 0.5);
  if (!(level >= 1.f)) return;  // a black region carries no shading to transfer
  knee_ = std::max(quantile(hist, total, kKneeQuantile), level);
  // gain = min(smooth, knee) / albedo, at half size: gainRow() brings it up where it is used.
  // (cv::min with a scalar and a scaling MatExpr on this view took 0.045 ms; this loop 0.01.)
  for (int j = 0; j < hh; ++j) capRow(smooth_[j], hw, knee_, 1.f / level);
  albedo_ = level;
}

void ShadeField::gainRow(int y, float* out, std::vector<float>& scratch, float scale,
                         float offset) const {
  const int hw = smooth_.cols, hh = smooth_.rows, cols = box_.width;
  if (!valid()) {
    std::fill(out, out + cols, offset);
    return;
  }
  // Source row (y + 0.5) / 2 - 0.5 of the half-size field: 3/4 of row y / 2 and 1/4 of the row
  // above (y even) or below (y odd), clamped at the edges, as cv::resize does.
  y = std::min(std::max(y, 0), 2 * hh - 1);
  const int j = y / 2, k = (y & 1) ? std::min(j + 1, hh - 1) : std::max(j - 1, 0);
  const float* a = smooth_[j];
  const float* b = smooth_[k];
  scratch.resize(hw);
  float* v = scratch.data();  // the vertical blend, scaled and offset (the weights sum to 1)
  const float wa = 0.75f * scale, wb = 0.25f * scale;
  for (int x = 0; x < hw; ++x) v[x] = offset + wa * a[x] + wb * b[x];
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
