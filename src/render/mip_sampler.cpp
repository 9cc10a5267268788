// SPDX-License-Identifier: GPL-3.0-or-later
// MipSampler: uv folding into one texture period, footprint levels and per-level remaps.
#include "render/mip_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

namespace retexture {

namespace {

constexpr float kLevelZeroMost = 1.41421356f;  // squared footprint: 2^(1/4) texels per pixel

inline float noNan(float x) {
  return x == x ? x : 0.f;
}

// x - floor(x / period) * period, NaN -> 0; the clamp keeps the int conversion defined.
inline float foldPeriodic(float x, float period, float inverse) {
  x = noNan(x);
  float q = x * inverse;
  q = std::min(std::max(q, -1e9f), 1e9f);
  int qi = static_cast<int>(q);
  qi -= static_cast<float>(qi) > q;
  return x - static_cast<float>(qi) * period;
}

// remap's fixed-point maps saturate beyond +-32767, so every uv is brought into one period first.
// Mirror and clamp go further, onto the texel centres [0, size - 1] (equivalent under their
// borders), so that remap takes its fast in-image path for nearly every pixel. `src` and `dst`
// hold n interleaved (u, v) pairs.
void foldRow(const float* src, float* dst, int n, TextureWrap wrap, cv::Size tex) {
  const float w = static_cast<float>(tex.width), h = static_cast<float>(tex.height);
  const bool mirror = wrap == TextureWrap::Mirror, clampOnly = wrap == TextureWrap::Clamp;
  const float pu = mirror ? 2.f * w : w, pv = mirror ? 2.f * h : h;
  int i = 0;
#if CV_SIMD128
  const cv::v_float32x4 period(pu, pv, pu, pv), inverse(1.f / pu, 1.f / pv, 1.f / pu, 1.f / pv);
  const cv::v_float32x4 size(w, h, w, h), last(w - 1.f, h - 1.f, w - 1.f, h - 1.f);
  const cv::v_float32x4 reflect(2.f * w - 1.f, 2.f * h - 1.f, 2.f * w - 1.f, 2.f * h - 1.f);
  const cv::v_float32x4 zero = cv::v_setzero_f32(), lo = cv::v_setall_f32(-1e9f),
                        hi = cv::v_setall_f32(1e9f);
  for (; i + 4 <= 2 * n; i += 4) {
    cv::v_float32x4 x = cv::v_load(src + i);
    x = x & (x == x);  // NaN -> 0
    if (clampOnly) {
      x = cv::v_min(cv::v_max(x, zero), last);
    } else {
      const cv::v_float32x4 q = cv::v_min(cv::v_max(x * inverse, lo), hi);
      x = x - cv::v_cvt_f32(cv::v_floor(q)) * period;
      if (mirror) x = cv::v_min(cv::v_max(cv::v_select(x < size, x, reflect - x), zero), last);
    }
    cv::v_store(dst + i, x);
  }
#endif
  for (; i < 2 * n; ++i) {
    const bool isU = (i & 1) == 0;
    const float sz = isU ? w : h, p = isU ? pu : pv;
    float x = noNan(src[i]);
    if (!clampOnly) x = foldPeriodic(x, p, 1.f / p);
    if (mirror) x = x < sz ? x : 2.f * sz - 1.f - x;
    if (mirror || clampOnly) x = std::min(std::max(x, 0.f), sz - 1.f);
    dst[i] = x;
  }
}

int borderFor(TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::Repeat:
      return cv::BORDER_WRAP;
    case TextureWrap::Mirror:
      return cv::BORDER_REFLECT;
    default:
      return cv::BORDER_REPLICATE;
  }
}

// log2(x) for x > 0: exponent plus a quadratic in the mantissa (exact at 1 and 2).
inline float fastLog2(float x) {
  int32_t bits;
  std::memcpy(&bits, &x, 4);
  const float e = static_cast<float>(((bits >> 23) & 255) - 127);
  bits = (bits & 0x007FFFFF) | 0x3F800000;
  float m;
  std::memcpy(&m, &bits, 4);
  const float t = m - 1.f;
  return e + t * (1.3465f - 0.3465f * t);
}

// Squared footprint per pixel of rows [r0, r1): max(|duv/dx|^2, |duv/dy|^2), forward
// differences (backward at the last column / row of the range). Returns the largest.
float footprints(const cv::Mat2f& uv, const cv::Mat1b& coverage, int r0, int r1, cv::Mat1f& rho2) {
  rho2.create(r1 - r0, uv.cols);
  float most = 0.f;
  for (int r = r0; r < r1; ++r) {
    const cv::Vec2f* a = uv[r];
    const cv::Vec2f* b = r + 1 < r1 ? uv[r + 1] : r > r0 ? uv[r - 1] : uv[r];
    float* out = rho2[r - r0];
    const uint8_t* c = coverage[r];
    for (int x = 0; x < uv.cols; ++x) {
      if (!c[x]) {  // never drawn: the extrapolated margin must not pull in more levels
        out[x] = 0.f;
        continue;
      }
      const int xn = x + 1 < uv.cols ? x + 1 : std::max(x - 1, 0);
      const float dxu = a[xn][0] - a[x][0], dxv = a[xn][1] - a[x][1];
      const float dyu = b[x][0] - a[x][0], dyv = b[x][1] - a[x][1];
      const float q = std::max(dxu * dxu + dxv * dxv, dyu * dyu + dyv * dyv);
      out[x] = q == q ? q : 0.f;  // NaN (no uv) samples level 0
      most = std::max(most, out[x]);
    }
  }
  return most;
}

// The largest squared footprint on a sparse grid of rows [r0, r1) (every 4th row, 8th column):
// uv maps are smooth, and a strip at 1:1 scale then costs no per-pixel pass.
float sparseMost(const cv::Mat2f& uv, const cv::Mat1b& coverage, int r0, int r1) {
  float most = 0.f;
  for (int r = r0; r < r1; r += 4) {
    const cv::Vec2f* a = uv[r];
    const cv::Vec2f* b = r + 1 < r1 ? uv[r + 1] : r > r0 ? uv[r - 1] : uv[r];
    const uint8_t* c = coverage[r];
    for (int x = 0; x + 1 < uv.cols; x += 8) {
      if (!c[x]) continue;
      const cv::Vec2f dx = a[x + 1] - a[x], dy = b[x] - a[x];
      const float q = std::max(dx.dot(dx), dy.dot(dy));
      if (q == q) most = std::max(most, q);
    }
  }
  return most;
}

// Folds uv rows [r0, r1), mapped onto pyramid level `lv`, and remaps that level into `dst`.
void remapLevel(const std::vector<cv::Mat>& levels, int lv, const cv::Mat2f& uv, int r0, int r1,
                TextureWrap wrap, cv::Mat2f& fold, cv::Mat& dst) {
  const cv::Mat& tex = levels[lv];
  fold.create(r1 - r0, uv.cols);
  if (lv == 0) {
    for (int r = r0; r < r1; ++r)
      foldRow(uv[r][0].val, fold[r - r0][0].val, uv.cols, wrap, tex.size());
  } else {
    // Texel centres: level-0 coordinate u sits at (u + 0.5) * w_lv / w_0 - 0.5 on level lv.
    const float su = static_cast<float>(tex.cols) / static_cast<float>(levels[0].cols);
    const float sv = static_cast<float>(tex.rows) / static_cast<float>(levels[0].rows);
    for (int r = r0; r < r1; ++r) {
      float* f = fold[r - r0][0].val;
      const float* s = uv[r][0].val;
      for (int i = 0; i < 2 * uv.cols; i += 2) {
        f[i] = (s[i] + 0.5f) * su - 0.5f;
        f[i + 1] = (s[i + 1] + 0.5f) * sv - 0.5f;
      }
      foldRow(f, f, uv.cols, wrap, tex.size());
    }
  }
  cv::remap(tex, dst, fold, cv::noArray(), cv::INTER_LINEAR, borderFor(wrap));
}

}  // namespace

float MipSampler::level(cv::Vec2f ddx, cv::Vec2f ddy) {
  const float q = std::max(ddx.dot(ddx), ddy.dot(ddy));
  return q > 0.f ? 0.5f * fastLog2(q) : -100.f;
}

void MipSampler::sampleRows(const std::vector<cv::Mat>& levels, const cv::Mat2f& uv,
                            const cv::Mat1b& coverage, int r0, int r1, TextureWrap wrap,
                            bool trilinear, cv::Mat& sampled) {
  if (levels.empty() || r0 >= r1) return;
  cv::Mat2f fold;
  cv::Mat dst = sampled.rowRange(r0, r1);
  cv::Mat1f rho2;
  const bool filtered = trilinear && levels.size() > 1 && coverage.size() == uv.size();
  float most = filtered ? sparseMost(uv, coverage, r0, r1) : 0.f;
  if (most > 0.9f * kLevelZeroMost) most = footprints(uv, coverage, r0, r1, rho2);
  // Bilinear on level 0 where the strip is magnified, or minified by at most 2^(1/4) (aliasing
  // is negligible there, and the Poisson map's ~1:1 scale would otherwise pay for two levels).
  if (!(most > kLevelZeroMost)) {
    remapLevel(levels, 0, uv, r0, r1, wrap, fold, dst);
    return;
  }
  // The levels this strip's footprints reach; each is sampled once over the whole strip.
  const int top = static_cast<int>(levels.size()) - 1;
  float least = most;
  for (int r = 0; r < rho2.rows; ++r)
    for (int x = 0; x < rho2.cols; ++x) least = std::min(least, rho2(r, x));
  const int lo = least > 1.f ? std::min(static_cast<int>(0.5f * fastLog2(least)), top) : 0;
  const int hi = std::min(static_cast<int>(0.5f * fastLog2(most)) + 1, top);
  std::vector<cv::Mat> byLevel(hi - lo + 1);
  for (int lv = lo; lv <= hi; ++lv)
    remapLevel(levels, lv, uv, r0, r1, wrap, fold, byLevel[lv - lo]);
  const int cn = dst.channels();
  for (int r = 0; r < dst.rows; ++r) {
    uint8_t* out = dst.ptr<uint8_t>(r);
    for (int x = 0; x < dst.cols; ++x) {
      const float q = rho2(r, x);
      const float lambda = q > 1.f ? std::min(0.5f * fastLog2(q), static_cast<float>(top)) : 0.f;
      const int a = std::max(std::min(static_cast<int>(lambda), hi), lo);
      const int b = std::min(a + 1, hi);
      const float f = std::min(std::max(lambda - static_cast<float>(a), 0.f), 1.f);
      const uint8_t* pa = byLevel[a - lo].ptr<uint8_t>(r) + x * cn;
      const uint8_t* pb = byLevel[b - lo].ptr<uint8_t>(r) + x * cn;
      for (int c = 0; c < cn; ++c)
        out[x * cn + c] = static_cast<uint8_t>(cvRound(pa[c] + (pb[c] - pa[c]) * f));
    }
  }
}

}  // namespace retexture
