// SPDX-License-Identifier: GPL-3.0-or-later
// MipSampler: uv folding into one texture period, footprint levels and per-level remaps.
#include "render/mip_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "render/frame_buffer.hpp"

namespace retexture {

namespace {

constexpr float kLevelZeroMost = 1.41421356f;  // squared footprint: 2^(1/4) texels per pixel
const cv::Size kNoCap(1 << 20, 1 << 20);       // scratch grows with the strips, 25 % slack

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

// Squared footprint of pixel x of row a (next column and row b): max(|duv/dx|^2, |duv/dy|^2),
// 0 where it is not drawn (the extrapolated margin must not pull in more levels) or has no uv.
inline float footprint(const cv::Vec2f* a, const cv::Vec2f* b, const uint8_t* c, int x, int cols) {
  if (!c[x]) return 0.f;
  const int xn = x + 1 < cols ? x + 1 : std::max(x - 1, 0);
  const float dxu = a[xn][0] - a[x][0], dxv = a[xn][1] - a[x][1];
  const float dyu = b[x][0] - a[x][0], dyv = b[x][1] - a[x][1];
  const float q = std::max(dxu * dxu + dxv * dxv, dyu * dyu + dyv * dyv);
  return q == q ? q : 0.f;
}

#if CV_SIMD128
// footprint() for pixels x..x+3 (x + 4 < cols), as the same float expression.
inline cv::v_float32x4 footprint4(const cv::Vec2f* a, const cv::Vec2f* b, const uint8_t* c, int x) {
  cv::v_float32x4 u0, v0, u1, v1, ub, vb;
  cv::v_load_deinterleave(a[x].val, u0, v0);
  cv::v_load_deinterleave(a[x + 1].val, u1, v1);
  cv::v_load_deinterleave(b[x].val, ub, vb);
  const cv::v_float32x4 dxu = u1 - u0, dxv = v1 - v0, dyu = ub - u0, dyv = vb - v0;
  const cv::v_float32x4 q = cv::v_max(dxu * dxu + dxv * dxv, dyu * dyu + dyv * dyv);
  const cv::v_uint32x4 drawn(c[x] != 0, c[x + 1] != 0, c[x + 2] != 0, c[x + 3] != 0);
  const cv::v_float32x4 keep = cv::v_reinterpret_as_f32(cv::v_setzero_u32() - drawn);
  return q & (q == q) & keep;  // NaN -> 0, undrawn -> 0
}
#endif

// Squared footprints of rows [r0, r1) into rho2 (forward differences, backward at the last
// column / row of the range). Returns the largest, and in `least` the smallest over drawn pixels.
float footprints(const cv::Mat2f& uv, const cv::Mat1b& coverage, int r0, int r1, cv::Mat1f& rho2,
                 float& least) {
  FrameBuffer::reuseAs(rho2, {uv.cols, r1 - r0}, kNoCap, CV_32FC1);
  const float none = std::numeric_limits<float>::max();
  float most = 0.f;
  least = none;
#if CV_SIMD128
  cv::v_float32x4 vMost = cv::v_setzero_f32(), vLeast = cv::v_setall_f32(none);
#endif
  for (int r = r0; r < r1; ++r) {
    const cv::Vec2f* a = uv[r];
    const cv::Vec2f* b = r + 1 < r1 ? uv[r + 1] : r > r0 ? uv[r - 1] : uv[r];
    float* out = rho2[r - r0];
    const uint8_t* c = coverage[r];
    int x = 0;
#if CV_SIMD128
    for (; x + 4 < uv.cols; x += 4) {
      const cv::v_float32x4 q = footprint4(a, b, c, x);
      cv::v_store(out + x, q);
      vMost = cv::v_max(vMost, q);
      vLeast = cv::v_min(vLeast, cv::v_select(q > cv::v_setzero_f32(), q, cv::v_setall_f32(none)));
    }
#endif
    for (; x < uv.cols; ++x) {
      out[x] = footprint(a, b, c, x, uv.cols);
      most = std::max(most, out[x]);
      if (out[x] > 0.f) least = std::min(least, out[x]);  // > 0: drawn, with a footprint
    }
  }
#if CV_SIMD128
  most = std::max(most, cv::v_reduce_max(vMost));
  least = std::min(least, cv::v_reduce_min(vLeast));
#endif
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

// Folds uv rows [r0, r1) and columns [x0, x1), mapped onto pyramid level `lv`, and remaps that
// level into the same columns of `dst` (r1 - r0 rows, uv's width, already allocated).
void remapLevel(const std::vector<cv::Mat>& levels, int lv, const cv::Mat2f& uv, int r0, int r1,
                int x0, int x1, TextureWrap wrap, cv::Mat2f& fold, cv::Mat& dst) {
  const cv::Mat& tex = levels[lv];
  const int n = x1 - x0;
  FrameBuffer::reuseAs(fold, {n, r1 - r0}, kNoCap, CV_32FC2);
  if (lv == 0) {
    for (int r = r0; r < r1; ++r) foldRow(uv[r][x0].val, fold[r - r0][0].val, n, wrap, tex.size());
  } else {
    // Texel centres: level-0 coordinate u sits at (u + 0.5) * w_lv / w_0 - 0.5 on level lv.
    const float su = static_cast<float>(tex.cols) / static_cast<float>(levels[0].cols);
    const float sv = static_cast<float>(tex.rows) / static_cast<float>(levels[0].rows);
    for (int r = r0; r < r1; ++r) {
      float* f = fold[r - r0][0].val;
      const float* s = uv[r][x0].val;
      for (int i = 0; i < 2 * n; i += 2) {
        f[i] = (s[i] + 0.5f) * su - 0.5f;
        f[i + 1] = (s[i + 1] + 0.5f) * sv - 0.5f;
      }
      foldRow(f, f, n, wrap, tex.size());
    }
  }
  cv::Mat cols = dst.colRange(x0, x1);
  cv::remap(tex, cols, fold, cv::noArray(), cv::INTER_LINEAR, borderFor(wrap));
}

// The level lambda of squared footprint q (0 below one texel per pixel), its lower level a in
// [lo, hi] and the blend fraction towards a + 1.
inline void levelOf(float q, int lo, int hi, int top, int& a, float& f) {
  const float lambda = q > 1.f ? std::min(0.5f * fastLog2(q), static_cast<float>(top)) : 0.f;
  a = std::max(std::min(static_cast<int>(lambda), hi), lo);
  f = std::min(std::max(lambda - static_cast<float>(a), 0.f), 1.f);
}

constexpr uint8_t kNotDrawn = 255;

#if CV_SIMD128
// fastLog2 of 4 lanes, the same float expression.
inline cv::v_float32x4 fastLog2x4(const cv::v_float32x4& x) {
  const cv::v_int32x4 bits = cv::v_reinterpret_as_s32(x);
  const cv::v_float32x4 e =
      cv::v_cvt_f32(((bits >> 23) & cv::v_setall_s32(255)) - cv::v_setall_s32(127));
  const cv::v_float32x4 m = cv::v_reinterpret_as_f32((bits & cv::v_setall_s32(0x007FFFFF)) |
                                                     cv::v_setall_s32(0x3F800000));
  const cv::v_float32x4 t = m - cv::v_setall_f32(1.f);
  return e + t * (cv::v_setall_f32(1.3465f) - cv::v_setall_f32(0.3465f) * t);
}

// levelOf() for 4 lanes: lower levels into a, fractions into f.
inline void levelOf4(const float* q, int lo, int hi, int top, int* a, float* f) {
  const cv::v_float32x4 v = cv::v_load(q), one = cv::v_setall_f32(1.f);
  const cv::v_float32x4 lambda = cv::v_select(
      v > one, cv::v_min(cv::v_setall_f32(0.5f) * fastLog2x4(v), cv::v_setall_f32(float(top))),
      cv::v_setzero_f32());
  const cv::v_int32x4 ai =
      cv::v_max(cv::v_min(cv::v_trunc(lambda), cv::v_setall_s32(hi)), cv::v_setall_s32(lo));
  cv::v_store(a, ai);
  cv::v_store(f, cv::v_min(cv::v_max(lambda - cv::v_cvt_f32(ai), cv::v_setzero_f32()), one));
}
#endif

// One row of planLevels: lower levels and fractions.
void planRow(const float* q, const uint8_t* c, int n, int lo, int hi, int top, uint8_t* lower,
             float* frac) {
  int x = 0;
#if CV_SIMD128
  for (; x + 4 <= n; x += 4) {
    int a[4];
    levelOf4(q + x, lo, hi, top, a, frac + x);
    for (int i = 0; i < 4; ++i) {
      lower[x + i] = c[x + i] ? static_cast<uint8_t>(a[i]) : kNotDrawn;
      if (!c[x + i]) frac[x + i] = 0.f;
    }
  }
#endif
  for (; x < n; ++x) {
    int a = 0;
    frac[x] = 0.f;
    if (c[x]) levelOf(q[x], lo, hi, top, a, frac[x]);
    lower[x] = c[x] ? static_cast<uint8_t>(a) : kNotDrawn;
  }
}

// Each drawn pixel's lower level (kNotDrawn where coverage is 0) and blend fraction, and for each
// level of [lo, hi] the column span [first, last] of the pixels that read it (a and a + 1).
void planLevels(const cv::Mat1f& rho2, const cv::Mat1b& coverage, int r0, int lo, int hi, int top,
                cv::Mat1b& lower, cv::Mat1f& frac, std::vector<cv::Vec2i>& spans) {
  FrameBuffer::reuseAs(lower, rho2.size(), kNoCap, CV_8UC1);
  FrameBuffer::reuseAs(frac, rho2.size(), kNoCap, CV_32FC1);
  spans.assign(hi - lo + 1, cv::Vec2i(rho2.cols, -1));
  for (int r = 0; r < rho2.rows; ++r) {
    const uint8_t* a = lower[r];
    planRow(rho2[r], coverage[r0 + r], rho2.cols, lo, hi, top, lower[r], frac[r]);
    for (int lv = lo; lv <= hi; ++lv) {
      // Level lv is read by pixels whose lower level is lv - 1 or lv (kNotDrawn is neither).
      auto reads = [&](int x) { return a[x] == lv || a[x] + 1 == lv; };
      cv::Vec2i& span = spans[lv - lo];
      for (int x = 0; x < span[0]; ++x)
        if (reads(x)) span[0] = x;
      for (int x = rho2.cols - 1; x > span[1]; --x)
        if (reads(x)) span[1] = x;
    }
  }
}

void blendPixel(const std::vector<cv::Mat>& byLevel, int a, float f, int lo, int hi, int r, int x,
                int cn, uint8_t* out) {
  const int b = std::min(a + 1, hi);
  const uint8_t* pa = byLevel[a - lo].ptr<uint8_t>(r) + x * cn;
  const uint8_t* pb = byLevel[b - lo].ptr<uint8_t>(r) + x * cn;
  for (int c = 0; c < cn; ++c)
    out[x * cn + c] = static_cast<uint8_t>(cvRound(pa[c] + (pb[c] - pa[c]) * f));
}

#if CV_SIMD128
// Channel planes of 16 pixels of cn (3 or 4) interleaved channels.
inline void loadPlanes(const uint8_t* p, int cn, cv::v_uint8x16* planes) {
  if (cn == 3)
    cv::v_load_deinterleave(p, planes[0], planes[1], planes[2]);
  else
    cv::v_load_deinterleave(p, planes[0], planes[1], planes[2], planes[3]);
}

// round(a + (b - a) * f) for 16 lanes.
inline cv::v_uint8x16 lerp16(const cv::v_uint8x16& a, const cv::v_uint8x16& b,
                             const cv::v_float32x4* f) {
  cv::v_uint16x8 a16[2], b16[2];
  cv::v_expand(a, a16[0], a16[1]);
  cv::v_expand(b, b16[0], b16[1]);
  cv::v_int32x4 res[4];
  for (int h = 0; h < 2; ++h) {
    cv::v_uint32x4 a32[2], b32[2];
    cv::v_expand(a16[h], a32[0], a32[1]);
    cv::v_expand(b16[h], b32[0], b32[1]);
    for (int k = 0; k < 2; ++k) {
      const cv::v_int32x4 ai = cv::v_reinterpret_as_s32(a32[k]);
      const cv::v_float32x4 diff = cv::v_cvt_f32(cv::v_reinterpret_as_s32(b32[k]) - ai);
      res[2 * h + k] = cv::v_round(cv::v_cvt_f32(ai) + diff * f[2 * h + k]);
    }
  }
  return cv::v_pack_u(cv::v_pack(res[0], res[1]), cv::v_pack(res[2], res[3]));
}

// 16 pixels of one row whose lower levels are k or k + 1 (`up` marks the latter, 0xFF): each
// lane blends its own pair of l0 = level k, l1 = k + 1, l2 = k + 2 (the top level repeats).
void blend16(const uint8_t* l0, const uint8_t* l1, const uint8_t* l2, const uint8_t* up,
             const float* fr, int cn, uint8_t* out) {
  cv::v_uint8x16 P0[4], P1[4], P2[4], O[4];
  loadPlanes(l0, cn, P0);
  loadPlanes(l1, cn, P1);
  loadPlanes(l2, cn, P2);
  const cv::v_uint8x16 m = cv::v_load(up);
  const cv::v_float32x4 f[4] = {cv::v_load(fr), cv::v_load(fr + 4), cv::v_load(fr + 8),
                                cv::v_load(fr + 12)};
  for (int c = 0; c < cn; ++c)
    O[c] = lerp16(cv::v_select(m, P1[c], P0[c]), cv::v_select(m, P2[c], P1[c]), f);
  if (cn == 3)
    cv::v_store_interleave(out, O[0], O[1], O[2]);
  else
    cv::v_store_interleave(out, O[0], O[1], O[2], O[3]);
}
#endif

// Blends each drawn pixel between the two levels around its footprint's lambda (scalar and SIMD
// compute the same float expression: pa + (pb - pa) * f, rounded to nearest).
void blendLevels(const std::vector<cv::Mat>& byLevel, const cv::Mat1b& lower, const cv::Mat1f& frac,
                 int lo, int hi, cv::Mat& dst) {
  const int cn = dst.channels();
  for (int r = 0; r < dst.rows; ++r) {
    uint8_t* out = dst.ptr<uint8_t>(r);
    const uint8_t* a = lower[r];
    const float* f = frac[r];
    int x = 0;
#if CV_SIMD128
    if (cn == 3 || cn == 4)
      for (; x + 16 <= dst.cols; x += 16) {
        int least = 255, most = -1;
        for (int i = x; i < x + 16; ++i)
          if (a[i] != kNotDrawn)
            least = std::min<int>(least, a[i]), most = std::max<int>(most, a[i]);
        if (most < 0) continue;  // nothing drawn in these 16
        if (most > least + 1) {  // three lower levels in 16 pixels: rare, per pixel
          for (int i = x; i < x + 16; ++i)
            if (a[i] != kNotDrawn) blendPixel(byLevel, a[i], f[i], lo, hi, r, i, cn, out);
          continue;
        }
        // Undrawn lanes follow the group's lower level (their result is never used).
        uint8_t up[16];
        for (int i = 0; i < 16; ++i) up[i] = a[x + i] != kNotDrawn && a[x + i] > least ? 0xFF : 0;
        const int k1 = std::min(least + 1, hi), k2 = std::min(least + 2, hi);
        blend16(byLevel[least - lo].ptr<uint8_t>(r) + x * cn,
                byLevel[k1 - lo].ptr<uint8_t>(r) + x * cn,
                byLevel[k2 - lo].ptr<uint8_t>(r) + x * cn, up, f + x, cn, out + x * cn);
      }
#endif
    for (; x < dst.cols; ++x)
      if (a[x] != kNotDrawn) blendPixel(byLevel, a[x], f[x], lo, hi, r, x, cn, out);
  }
}

}  // namespace

float MipSampler::level(cv::Vec2f ddx, cv::Vec2f ddy) {
  const float q = std::max(ddx.dot(ddx), ddy.dot(ddy));
  return q > 0.f ? 0.5f * fastLog2(q) : -100.f;
}

void MipSampler::sampleRows(const std::vector<cv::Mat>& levels, const cv::Mat2f& uv,
                            const cv::Mat1b& coverage, int r0, int r1, TextureWrap wrap,
                            bool trilinear, cv::Mat& sampled, Scratch* scratch) {
  if (levels.empty() || r0 >= r1) return;
  Scratch local;
  Scratch& s = scratch ? *scratch : local;
  cv::Mat dst = sampled.rowRange(r0, r1);
  const bool filtered = trilinear && levels.size() > 1 && coverage.size() == uv.size();
  float most = filtered ? sparseMost(uv, coverage, r0, r1) : 0.f;
  float least = 0.f;
  if (most > 0.9f * kLevelZeroMost) most = footprints(uv, coverage, r0, r1, s.rho2, least);
  // Bilinear on level 0 where the strip is magnified, or minified by at most 2^(1/4) (aliasing
  // is negligible there, and the Poisson map's ~1:1 scale would otherwise pay for two levels).
  if (!(most > kLevelZeroMost)) {
    remapLevel(levels, 0, uv, r0, r1, 0, uv.cols, wrap, s.fold, dst);
    return;
  }
  // The levels the drawn pixels' footprints reach; each is sampled once over the whole strip.
  const int top = static_cast<int>(levels.size()) - 1;
  const int lo =
      least > 1.f && least <= most ? std::min(static_cast<int>(0.5f * fastLog2(least)), top) : 0;
  const int hi = std::min(static_cast<int>(0.5f * fastLog2(most)) + 1, top);
  planLevels(s.rho2, coverage, r0, lo, hi, top, s.lower, s.frac, s.spans);
  // Each level is sampled once, over the columns whose pixels read it.
  if (s.byLevel.size() < static_cast<size_t>(hi - lo + 1)) s.byLevel.resize(hi - lo + 1);
  for (int lv = lo; lv <= hi; ++lv) {
    cv::Mat& level = s.byLevel[lv - lo];
    FrameBuffer::reuseAs(level, {uv.cols, r1 - r0}, kNoCap, dst.type());
    const cv::Vec2i span = s.spans[lv - lo];
    if (span[1] >= span[0])
      remapLevel(levels, lv, uv, r0, r1, span[0], span[1] + 1, wrap, s.fold, level);
  }
  blendLevels(s.byLevel, s.lower, s.frac, lo, hi, dst);
}

}  // namespace retexture
