// SPDX-License-Identifier: GPL-3.0-or-later
// Compositor: samples the texture at each pixel's UV and blends it in YCbCr (eq. 10-12).
#include "render/compositor.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "render/frame_buffer.hpp"
#include "render/frame_luma.hpp"
#include "render/mip_sampler.hpp"
#include "render/parallel_rows.hpp"

namespace retexture {

namespace {

constexpr int kStripRows = 8;  // rows folded and sampled at a time (stays in cache)

inline uint8_t clampByte(int v) {
  return static_cast<uint8_t>(std::min(std::max(v, 0), 255));
}

// One chroma row: mean uv of each block's pixels inside the box, and mean coverage over the
// block's pixels inside the frame (those outside the box count as 0). Box-relative luma rows
// [ly0, ly1) of `rowsInFrame`; the first block starts at column bx0 (0, or -1 for an odd box x).
void blockMeans(const cv::Mat2f& uv, const cv::Mat1b& coverage, int ly0, int ly1, int rowsInFrame,
                int bx0, int sx, int frameRight, cv::Vec2f* outUv, uint8_t* outCov) {
  const int cw = static_cast<int>(uv.cols - bx0 + sx - 1) / sx;
  const cv::Vec2f* ua = uv[ly0];
  const cv::Vec2f* ub = uv[ly1 - 1];
  const uint8_t* ca = coverage[ly0];
  const uint8_t* cb = coverage[ly1 - 1];
  const bool twoRows = ly1 - ly0 == 2;
  auto log2 = [](int n) { return n == 4 ? 2 : n == 2 ? 1 : 0; };  // block sizes are 1, 2 or 4
  for (int x = 0; x < cw; ++x) {
    const int bx = bx0 + x * sx, lx0 = std::max(bx, 0), lx1 = std::min(bx + sx, uv.cols);
    const int inFrame = (std::min(bx + sx, frameRight) - bx) * rowsInFrame;
    cv::Vec2f sum;
    int covSum, inBox;
    if (lx1 - lx0 == 2) {  // the common case, unrolled
      sum = ua[lx0] + ua[lx0 + 1];
      covSum = ca[lx0] + ca[lx0 + 1];
      if (twoRows) sum += ub[lx0] + ub[lx0 + 1], covSum += cb[lx0] + cb[lx0 + 1];
      inBox = twoRows ? 4 : 2;
    } else {
      sum = ua[lx0];
      covSum = ca[lx0];
      if (twoRows) sum += ub[lx0], covSum += cb[lx0];
      inBox = twoRows ? 2 : 1;
    }
    outUv[x] = sum * (1.f / inBox);
    outCov[x] = static_cast<uint8_t>((covSum + inFrame / 2) >> log2(inFrame));
  }
}

// ---- Blending. Scalar and SIMD paths compute the same float expressions, rounded alike. ----

// base + round((target - base) * a)
inline uint8_t blendScalar(int base, int target, float a) {
  return static_cast<uint8_t>(
      cvRound(static_cast<float>(base) + static_cast<float>(target - base) * a));
}

inline int rgbLuma(int r, int g, int b) {  // BT.601, full range
  return cvRound(static_cast<float>(r) * 0.299f + static_cast<float>(g) * 0.587f +
                 static_cast<float>(b) * 0.114f);
}

// One RGB-family pixel: RGB_t + (1 - m) * (Yi - Yt), blended by a. Where that leaves the RGB
// gamut, the texture's chroma is scaled down instead of clipping the channels, so that the luma
// (and hence the shading) stays exact: the result is Y' + s * (RGB_t - Yt) with s <= 1.
// Shared by both shading models: target luma y (0-255) and the texture's chroma times f.
inline void blendRgbTarget(uint8_t* p, int offB, int offR, const uint8_t* t, float a, float y,
                           float f) {
  const float yt = static_cast<float>(t[3]);
  float scale = 1.f;
  float delta[3];
  for (int c = 0; c < 3; ++c) {
    delta[c] = (static_cast<float>(t[c]) - yt) * f;
    if (delta[c] > 0.f) scale = std::min(scale, (255.f - y) / delta[c]);
    if (delta[c] < 0.f) scale = std::min(scale, y / -delta[c]);
  }
  p[offB] = blendScalar(p[offB], clampByte(cvRound(y + scale * delta[0])), a);
  p[1] = blendScalar(p[1], clampByte(cvRound(y + scale * delta[1])), a);
  p[offR] = blendScalar(p[offR], clampByte(cvRound(y + scale * delta[2])), a);
}

inline void blendRgbPixel(uint8_t* p, int offB, int offR, const uint8_t* t, float a, float im) {
  const float yi = static_cast<float>(rgbLuma(p[offR], p[1], p[offB]));
  const float yt = static_cast<float>(t[3]);
  blendRgbTarget(p, offB, offR, t, a, std::min(255.f, std::max(0.f, yt + (yi - yt) * im)), 1.f);
}

#if CV_SIMD128
using cv::v_float32x4;
using cv::v_int32x4;
using cv::v_uint8x16;

struct F16 {  // 16 lanes as 4 float vectors
  v_float32x4 v[4];
};

inline F16 toFloat(const v_uint8x16& x) {
  cv::v_uint16x8 lo, hi;
  cv::v_expand(x, lo, hi);
  cv::v_uint32x4 a, b, c, d;
  cv::v_expand(lo, a, b);
  cv::v_expand(hi, c, d);
  return {{cv::v_cvt_f32(cv::v_reinterpret_as_s32(a)), cv::v_cvt_f32(cv::v_reinterpret_as_s32(b)),
           cv::v_cvt_f32(cv::v_reinterpret_as_s32(c)), cv::v_cvt_f32(cv::v_reinterpret_as_s32(d))}};
}

inline v_uint8x16 toBytes(const v_int32x4& a, const v_int32x4& b, const v_int32x4& c,
                          const v_int32x4& d) {
  return cv::v_pack_u(cv::v_pack(a, b), cv::v_pack(c, d));
}

// 16 blend weights coverage * k. Opaque: every coverage is 255 and k 1/255, so each blend is its
// target (base + round((target - base) * a) with a = 1, to the bit) and skips the float work:
// the region's inside, most of its pixels.
struct Alpha16 {
  F16 f;
  bool opaque = false;
};

inline Alpha16 alpha16(const v_uint8x16& coverage, float k) {
  Alpha16 a;
  a.opaque = k == 1.f / 255.f && cv::v_check_all(coverage == cv::v_setall_u8(255));
  if (a.opaque) return a;
  a.f = toFloat(coverage);
  for (v_float32x4& v : a.f.v) v = v * cv::v_setall_f32(k);
  return a;
}

// base + round((target - base) * coverage * k), 16 lanes.
inline v_uint8x16 blend16(const v_uint8x16& base, const v_uint8x16& target, const Alpha16& a) {
  if (a.opaque) return target;
  const F16 b = toFloat(base), t = toFloat(target);
  v_int32x4 r[4];
  for (int j = 0; j < 4; ++j) r[j] = cv::v_round(b.v[j] + (t.v[j] - b.v[j]) * a.f.v[j]);
  return toBytes(r[0], r[1], r[2], r[3]);
}

inline v_int32x4 clampInt(const v_int32x4& x) {
  return cv::v_min(cv::v_max(x, cv::v_setzero_s32()), cv::v_setall_s32(255));
}

// Ratio shading for 16 lanes: the texture's luma factors f and the shade's parameters (black
// is 0 for RGB).
struct Ratio16 {
  const float* factor;
  float m, knee;
};

// 16 RGB-family pixels at p (3 or 4 bytes each) from 16 BGRY texture samples; eq. 12, or ratio
// shading when `ratio` is set (as blendRgbRatioRow).
inline void blendRgb16(uint8_t* p, int bpp, bool rgbOrder, const uint8_t* t, const Alpha16& a,
                       float im, const Ratio16* ratio = nullptr) {
  v_uint8x16 c0, c1, c2, c3 = cv::v_setzero_u8(), tb, tg, tr, ty;
  if (bpp == 3)
    cv::v_load_deinterleave(p, c0, c1, c2);
  else
    cv::v_load_deinterleave(p, c0, c1, c2, c3);
  cv::v_load_deinterleave(t, tb, tg, tr, ty);
  const F16 B = toFloat(rgbOrder ? c2 : c0), G = toFloat(c1), R = toFloat(rgbOrder ? c0 : c2);
  const F16 TB = toFloat(tb), TG = toFloat(tg), TR = toFloat(tr), TY = toFloat(ty);
  v_int32x4 ob[4], og[4], orr[4];
  const v_float32x4 zero = cv::v_setzero_f32(), full = cv::v_setall_f32(255.f),
                    tiny = cv::v_setall_f32(1e-6f), one = cv::v_setall_f32(1.f);
  for (int j = 0; j < 4; ++j) {
    const v_float32x4 yi = cv::v_cvt_f32(cv::v_round(R.v[j] * cv::v_setall_f32(0.299f) +
                                                     G.v[j] * cv::v_setall_f32(0.587f) +
                                                     B.v[j] * cv::v_setall_f32(0.114f)));
    // Same as blendRgbPixel: target luma, then the largest chroma scale that stays in gamut.
    v_float32x4 y, f = one;
    if (ratio) {
      const v_float32x4 mm = cv::v_setall_f32(ratio->m);
      f = cv::v_load(ratio->factor + 4 * j);
      const v_float32x4 h = cv::v_max(zero, yi - cv::v_setall_f32(ratio->knee));
      y = cv::v_min(full, cv::v_max(zero, TY.v[j] * f + (one - mm) * h));
    } else {
      y = cv::v_min(full, cv::v_max(zero, TY.v[j] + (yi - TY.v[j]) * cv::v_setall_f32(im)));
    }
    const v_float32x4 db = (TB.v[j] - TY.v[j]) * f, dg = (TG.v[j] - TY.v[j]) * f,
                      dr = (TR.v[j] - TY.v[j]) * f;
    auto bound = [&](const v_float32x4& d) {
      return cv::v_select(d > zero, full - y, y) / (cv::v_abs(d) + tiny);
    };
    // Nearly every pixel stays in the gamut at full chroma: its scale is 1 without the three
    // divisions (they were a third of the blend's time).
    const v_float32x4 lo = cv::v_min(db, cv::v_min(dg, dr)), hi = cv::v_max(db, cv::v_max(dg, dr));
    const v_float32x4 sc =
        cv::v_check_all((y + hi <= full) & (y + lo >= zero))
            ? one
            : cv::v_min(one, cv::v_min(bound(db), cv::v_min(bound(dg), bound(dr))));
    auto blendOne = [&](const F16& I, const v_float32x4& d) {
      const v_int32x4 target = clampInt(cv::v_round(y + sc * d));
      if (a.opaque) return target;
      const v_float32x4 tf = cv::v_cvt_f32(target);
      return cv::v_round(I.v[j] + (tf - I.v[j]) * a.f.v[j]);
    };
    ob[j] = blendOne(B, db), og[j] = blendOne(G, dg), orr[j] = blendOne(R, dr);
  }
  const v_uint8x16 nb = toBytes(ob[0], ob[1], ob[2], ob[3]);
  const v_uint8x16 ng = toBytes(og[0], og[1], og[2], og[3]);
  const v_uint8x16 nr = toBytes(orr[0], orr[1], orr[2], orr[3]);
  if (bpp == 3)
    cv::v_store_interleave(p, rgbOrder ? nr : nb, ng, rgbOrder ? nb : nr);
  else
    cv::v_store_interleave(p, rgbOrder ? nr : nb, ng, rgbOrder ? nb : nr, c3);
}
#endif

// How the 16 coverage values at `cov` split: 0 = all zero, 1 = all non-zero, 2 = mixed.
#if CV_SIMD128
inline int coverageKind(const uint8_t* cov) {
  const v_uint8x16 zero = cv::v_setzero_u8(), isZero = cv::v_load(cov) == zero;
  return cv::v_check_all(isZero) ? 0 : cv::v_check_any(isZero) ? 2 : 1;
}
#endif

// The walk over one luma row shared by both shading models: pixel(i) blends pixel i alone,
// lanes(yi, yt, x) the 16 pixels from x (all covered) given their image and texture luma.
template <typename Pixel, typename Lanes>
void forLumaRow(uint8_t* y, int step, const uint8_t* t, const uint8_t* cov, int n, Pixel&& pixel,
                [[maybe_unused]] Lanes&& lanes) {
  int x = 0;
#if CV_SIMD128
  for (; x + 16 <= n; x += 16) {
    const int kind = coverageKind(cov + x);
    if (kind == 0) continue;
    if (kind == 2) {
      for (int i = x; i < x + 16; ++i)
        if (cov[i]) pixel(i);
      continue;
    }
    const v_uint8x16 tv = cv::v_load(t + x);
    if (step == 1) {
      cv::v_store(y + x, lanes(cv::v_load(y + x), tv, x));
    } else {  // YUY2: chroma bytes pass through unchanged
      v_uint8x16 yy, cc;
      cv::v_load_deinterleave(y + 2 * x, yy, cc);
      cv::v_store_interleave(y + 2 * x, lanes(yy, tv, x), cc);
    }
  }
#endif
  for (; x < n; ++x)
    if (cov[x]) pixel(x);
}

// Luma row: y[i * step] = Yi + alpha * m * (Yt - Yi); t holds the texture's luma.
void blendLumaRow(uint8_t* y, int step, const uint8_t* t, const uint8_t* cov, int n, float k) {
#if CV_SIMD128
  auto lanes = [&](const v_uint8x16& yi, const v_uint8x16& yt, int x) {
    return blend16(yi, yt, alpha16(cv::v_load(cov + x), k));
  };
#else
  auto lanes = nullptr;
#endif
  forLumaRow(
      y, step, t, cov, n, [&](int i) { y[i * step] = blendScalar(y[i * step], t[i], cov[i] * k); },
      lanes);
}

// RGB-family row of n pixels; t holds BGRY samples.
void blendRgbRow(uint8_t* p, int bpp, bool rgbOrder, const uint8_t* t, const uint8_t* cov, int n,
                 float im) {
  const int offB = rgbOrder ? 2 : 0, offR = rgbOrder ? 0 : 2;
  const float k = 1.f / 255.f;
  int x = 0;
#if CV_SIMD128
  for (; x + 16 <= n; x += 16) {
    const int kind = coverageKind(cov + x);
    if (kind == 0) continue;
    if (kind == 2) {
      for (int i = x; i < x + 16; ++i)
        if (cov[i]) blendRgbPixel(p + i * bpp, offB, offR, t + 4 * i, cov[i] * k, im);
      continue;
    }
    blendRgb16(p + x * bpp, bpp, rgbOrder, t + 4 * x, alpha16(cv::v_load(cov + x), k), im);
  }
#endif
  for (; x < n; ++x)
    if (cov[x]) blendRgbPixel(p + x * bpp, offB, offR, t + 4 * x, cov[x] * k, im);
}

#if CV_SIMD128
// clamp(round(128 + f (t - 128))) for 16 lanes, f at factor[0], factor[2], ... factor[30].
inline v_uint8x16 ratioChroma16(const v_uint8x16& t8, const float* factor) {
  const F16 t = toFloat(t8);
  const v_float32x4 mid = cv::v_setall_f32(128.f);
  v_int32x4 r[4];
  for (int j = 0; j < 4; ++j) {
    v_float32x4 even, odd;
    cv::v_load_deinterleave(factor + 8 * j, even, odd);
    r[j] = clampInt(cv::v_round(mid + even * (t.v[j] - mid)));
  }
  return toBytes(r[0], r[1], r[2], r[3]);
}

// 16 covered chroma samples, planar (step 1) or NV12's interleaved pairs (step 2, cr = cb + 1):
// the scalar rows' float expressions, rounded alike. factor: as ratioChroma16, null for eq. 10-11.
inline void chroma16(uint8_t* cb, uint8_t* cr, int step, const cv::Vec3b* t, const uint8_t* cov,
                     const float* factor) {
  v_uint8x16 ty, tb, tr, ib, ir;
  cv::v_load_deinterleave(t[0].val, ty, tb, tr);
  if (step == 1)
    ib = cv::v_load(cb), ir = cv::v_load(cr);
  else
    cv::v_load_deinterleave(cb, ib, ir);
  if (factor) tb = ratioChroma16(tb, factor), tr = ratioChroma16(tr, factor);
  const Alpha16 a = alpha16(cv::v_load(cov), 1.f / 255.f);
  const v_uint8x16 ob = blend16(ib, tb, a), orr = blend16(ir, tr, a);
  if (step == 1)
    cv::v_store(cb, ob), cv::v_store(cr, orr);
  else
    cv::v_store_interleave(cb, ob, orr);
}
#endif

// The walk over one chroma row shared by both shading models: sample(i) blends sample i alone,
// lanes(x) the 16 covered samples from x where it can (false: they go one by one). YUY2's
// samples (step 4) go one by one: its chroma was 7 % of the composite.
template <typename Sample, typename Lanes>
void forChromaRow(uint8_t* cb, uint8_t* cr, int step, const uint8_t* cov, int n, Sample&& sample,
                  [[maybe_unused]] Lanes&& lanes) {
  int x = 0;
#if CV_SIMD128
  if (step == 1 || (step == 2 && cr == cb + 1))
    for (; x + 16 <= n; x += 16) {
      const int kind = coverageKind(cov + x);
      if (kind == 0) continue;
      if (kind == 1 && lanes(x)) continue;
      for (int i = x; i < x + 16; ++i)
        if (cov[i]) sample(i);
    }
#endif
  for (; x < n; ++x)
    if (cov[x]) sample(x);
}

// Chroma row: Cb/Cr = Ci + alpha * (Ct - Ci), t holds Y'CbCr samples.
void blendChromaRow(uint8_t* cb, uint8_t* cr, int step, const cv::Vec3b* t, const uint8_t* cov,
                    int n) {
  const float k = 1.f / 255.f;
  forChromaRow(
      cb, cr, step, cov, n,
      [&](int x) {
        const float a = cov[x] * k;
        cb[x * step] = blendScalar(cb[x * step], t[x][1], a);
        cr[x * step] = blendScalar(cr[x * step], t[x][2], a);
      },
      [&]([[maybe_unused]] int x) {
#if CV_SIMD128
        chroma16(cb + x * step, cr + x * step, step, t + x, cov + x, nullptr);
#endif
        return true;
      });
}

// ---- Ratio shading: the texture times the shade, plus the highlight (see ShadeField). ----

// The rows of the texture's luma factor f = m + (1 - m) g come from ShadeField::gainRow scaled
// and offset, so that the blends load f and do not recompute it per pixel (at least 0.03 ms of
// the RGB blend per 720p frame).
struct RatioShade {
  const ShadeField& field;
  float m;      // shading weight: 1 = the texture's own colours
  float black;  // luma code of black
  // Target luma for texture luma yt, image luma yi and factor f.
  float luma(float yt, float yi, float f) const {
    return black + (yt - black) * f + (1.f - m) * field.highlight(yi - black);
  }
};

#if CV_SIMD128
// 16 lanes of blendLumaRatioRow's expression, evaluated in the same order.
inline v_uint8x16 ratioLuma16(const v_uint8x16& yi8, const v_uint8x16& yt8, const float* factor,
                              const Alpha16& a, const RatioShade& rs) {
  const F16 YI = toFloat(yi8), YT = toFloat(yt8);
  const v_float32x4 im = cv::v_setall_f32(1.f - rs.m), black = cv::v_setall_f32(rs.black),
                    knee = cv::v_setall_f32(rs.field.knee()), zero = cv::v_setzero_f32();
  v_int32x4 r[4];
  for (int j = 0; j < 4; ++j) {
    const v_float32x4 f = cv::v_load(factor + 4 * j);
    const v_float32x4 h = cv::v_max(zero, (YI.v[j] - black) - knee);
    const v_float32x4 target = black + (YT.v[j] - black) * f + im * h;
    const v_int32x4 t = clampInt(cv::v_round(target));
    r[j] = a.opaque ? t : cv::v_round(YI.v[j] + (cv::v_cvt_f32(t) - YI.v[j]) * a.f.v[j]);
  }
  return toBytes(r[0], r[1], r[2], r[3]);
}
#endif

inline void ratioLumaPixel(uint8_t* y, const uint8_t* t, uint8_t cov, float factor,
                           const RatioShade& rs) {
  const int yi = *y;
  const float target = rs.luma(static_cast<float>(*t), static_cast<float>(yi), factor);
  *y = blendScalar(yi, clampByte(cvRound(target)), cov * (1.f / 255.f));
}

// Luma row: Y = Yi + alpha * (target - Yi); t holds the texture's luma.
void blendLumaRatioRow(uint8_t* y, int step, const uint8_t* t, const uint8_t* cov,
                       const float* factor, int n, const RatioShade& rs) {
#if CV_SIMD128
  auto lanes = [&](const v_uint8x16& yi, const v_uint8x16& yt, int x) {
    return ratioLuma16(yi, yt, factor + x, alpha16(cv::v_load(cov + x), 1.f / 255.f), rs);
  };
#else
  auto lanes = nullptr;
#endif
  forLumaRow(
      y, step, t, cov, n,
      [&](int i) { ratioLumaPixel(y + i * step, t + i, cov[i], factor[i], rs); }, lanes);
}

// One RGB-family pixel: RGB_t times the factor plus the highlight, blended by a; the texture's
// chroma is scaled into the gamut as in blendRgbPixel, so that the luma stays exact.
inline void blendRgbRatioPixel(uint8_t* p, int offB, int offR, const uint8_t* t, float a,
                               float factor, const RatioShade& rs) {
  const float yi = static_cast<float>(rgbLuma(p[offR], p[1], p[offB]));
  const float y = std::min(255.f, std::max(0.f, rs.luma(static_cast<float>(t[3]), yi, factor)));
  blendRgbTarget(p, offB, offR, t, a, y, factor);
}

// RGB-family row of n pixels with ratio shading; t holds BGRY samples.
void blendRgbRatioRow(uint8_t* p, int bpp, bool rgbOrder, const uint8_t* t, const uint8_t* cov,
                      const float* factor, int n, const RatioShade& rs) {
  const int offB = rgbOrder ? 2 : 0, offR = rgbOrder ? 0 : 2;
  const float k = 1.f / 255.f;
  int x = 0;
#if CV_SIMD128
  for (; x + 16 <= n; x += 16) {
    const int kind = coverageKind(cov + x);
    if (kind == 0) continue;
    if (kind == 2) {
      for (int i = x; i < x + 16; ++i)
        if (cov[i])
          blendRgbRatioPixel(p + i * bpp, offB, offR, t + 4 * i, cov[i] * k, factor[i], rs);
      continue;
    }
    const Ratio16 r16{factor + x, rs.m, rs.field.knee()};
    blendRgb16(p + x * bpp, bpp, rgbOrder, t + 4 * x, alpha16(cv::v_load(cov + x), k), 0.f, &r16);
  }
#endif
  for (; x < n; ++x)
    if (cov[x]) blendRgbRatioPixel(p + x * bpp, offB, offR, t + 4 * x, cov[x] * k, factor[x], rs);
}

// Chroma row: C = Ci + alpha * (128 + f * (Ct - 128) - Ci), f the factor at each block's
// first luma pixel (box column bx0 + x * sx, clamped into the box).
void blendChromaRatioRow(uint8_t* cb, uint8_t* cr, int step, const cv::Vec3b* t, const uint8_t* cov,
                         const float* factor, int bx0, int sx, int boxCols, int n) {
  const float k = 1.f / 255.f;
  forChromaRow(
      cb, cr, step, cov, n,
      [&](int x) {
        const float a = cov[x] * k;
        const float f = factor[std::min(std::max(bx0 + x * sx, 0), boxCols - 1)];
        const float tb = 128.f + f * (static_cast<float>(t[x][1]) - 128.f);
        const float tr = 128.f + f * (static_cast<float>(t[x][2]) - 128.f);
        cb[x * step] = blendScalar(cb[x * step], clampByte(cvRound(tb)), a);
        cr[x * step] = blendScalar(cr[x * step], clampByte(cvRound(tr)), a);
      },
      [&]([[maybe_unused]] int x) {
        // The 16 samples' factors are every other one from their first block's pixel.
        const int f0 = bx0 + x * sx;
        if (sx != 2 || f0 < 0 || f0 + 32 > boxCols) return false;
#if CV_SIMD128
        chroma16(cb + x * step, cr + x * step, step, t + x, cov + x, factor + f0);
#endif
        return true;
      });
}

// The frame's luma over roi: a view for planar luma, else converted into `scratch`.
cv::Mat1b roiLuma(const FrameView& frame, cv::Rect roi, cv::Mat1b& scratch) {
  const cv::Mat p0 = FrameLuma::plane(frame, 0);
  if (p0.empty()) return {};
  const cv::Mat box = p0(roi);
  // A view of a kept buffer: the conversions' create() then allocates nothing as the box moves.
  const PixelFormat f = frame.format;
  if (f != PixelFormat::I420 && f != PixelFormat::NV12 && f != PixelFormat::GRAY8)
    FrameBuffer::reuseAs(scratch, roi.size(), {frame.width, frame.height}, CV_8UC1);
  switch (frame.format) {
    case PixelFormat::I420:
    case PixelFormat::NV12:
    case PixelFormat::GRAY8:
      return box;
    case PixelFormat::YUY2:
      cv::extractChannel(box, scratch, 0);
      return scratch;
    case PixelFormat::BGR:
      cv::cvtColor(box, scratch, cv::COLOR_BGR2GRAY);
      return scratch;
    case PixelFormat::RGB:
      cv::cvtColor(box, scratch, cv::COLOR_RGB2GRAY);
      return scratch;
    case PixelFormat::BGRx:
    case PixelFormat::BGRA:
      cv::cvtColor(box, scratch, cv::COLOR_BGRA2GRAY);
      return scratch;
    default:
      cv::cvtColor(box, scratch, cv::COLOR_RGBA2GRAY);
      return scratch;
  }
}

struct ChromaLayout {
  int sx = 2, sy = 2;  // subsampling
  uint8_t* cb = nullptr;
  uint8_t* cr = nullptr;
  int stride = 0, step = 1;  // bytes between chroma rows / between samples of one row
};

ChromaLayout chromaLayout(const FrameView& f) {
  ChromaLayout c;
  switch (f.format) {
    case PixelFormat::I420:
      c.cb = f.data[1], c.cr = f.data[2], c.stride = f.stride[1];  // V's stride: stride[2]
      break;
    case PixelFormat::NV12:
      c.cb = f.data[1], c.cr = f.data[1] + 1, c.stride = f.stride[1], c.step = 2;
      break;
    default:
      c.sx = 2, c.sy = 1, c.cb = f.data[0] + 1, c.cr = f.data[0] + 3, c.stride = f.stride[0],
      c.step = 4;
  }
  return c;
}

// Everything one composite call needs, shared by its strips.
struct Pass {
  FrameView* frame = nullptr;
  cv::Rect roi;
  cv::Mat2f uv;
  cv::Mat1b coverage;
  const std::vector<cv::Mat>* levels = nullptr;        // sampled for the luma plane / RGB
  const std::vector<cv::Mat>* chromaLevels = nullptr;  // Y'CbCr, for the chroma planes
  CompositeOptions options;
  bool yuv = false, gray = false, rgbOrder = false;
  int bpp = 0, lumaStep = 1;
  float m = 1.f;
  ChromaLayout cl;
  int crStride = 0, cx0 = 0, cy0 = 0, cw = 0;
  const RatioShade* ratio = nullptr;  // null: eq. 10-12
};

// Luma rows [r0, r1); factor holds their texture luma factor (ratio shading), row r at
// factor[r - r0].
void lumaStrip(const Pass& p, const cv::Mat& sampled, int r0, int r1, const cv::Mat1f& factor) {
  const FrameView& f = *p.frame;
  const float lumaK = p.m / 255.f, im = 1.f - p.m;
  for (int r = r0; r < r1; ++r) {
    uint8_t* px = f.data[0] + static_cast<size_t>(p.roi.y + r) * f.stride[0] +
                  p.roi.x * (p.yuv ? p.lumaStep : p.bpp);
    const uint8_t* t = sampled.ptr<uint8_t>(r);
    const uint8_t* cov = p.coverage[r];
    const int n = p.roi.width;
    if (p.ratio && (p.yuv || p.gray))
      blendLumaRatioRow(px, p.lumaStep, t, cov, factor[r - r0], n, *p.ratio);
    else if (p.ratio)
      blendRgbRatioRow(px, p.bpp, p.rgbOrder, t, cov, factor[r - r0], n, *p.ratio);
    else if (p.yuv || p.gray)  // Y = Yi + alpha * m * (Yt - Yi): eq. 12 blended by coverage
      blendLumaRow(px, p.lumaStep, t, cov, n, lumaK);
    else
      blendRgbRow(px, p.bpp, p.rgbOrder, t, cov, n, im);
  }
}

// Chroma rows [c0, c1) at their own resolution: mean uv and mean coverage of each block.
void chromaStrip(const Pass& p, cv::Mat2f& chromaUv, cv::Mat1b& chromaCoverage,
                 cv::Mat3b& chromaSampled, int c0, int c1, int r0, MipSampler::Scratch& scratch,
                 const cv::Mat1f& factor) {
  const FrameView& f = *p.frame;
  const ChromaLayout& cl = p.cl;
  const int bx0 = p.cx0 * cl.sx - p.roi.x;
  for (int c = c0; c < c1; ++c) {
    const int fy0 = (p.cy0 + c) * cl.sy, fy1 = std::min(fy0 + cl.sy, f.height);
    const int ly0 = std::max(fy0, p.roi.y) - p.roi.y;
    const int ly1 = std::min(fy1, p.roi.y + p.roi.height) - p.roi.y;
    blockMeans(p.uv, p.coverage, ly0, ly1, fy1 - fy0, bx0, cl.sx, f.width - p.roi.x, chromaUv[c],
               chromaCoverage[c]);
  }
  cv::Mat sampled = chromaSampled;
  MipSampler::sampleRows(*p.chromaLevels, chromaUv, chromaCoverage, c0, c1, p.options.wrap,
                         p.options.filter == TextureFilter::Trilinear, sampled, &scratch);
  for (int c = c0; c < c1; ++c) {
    uint8_t* cb = cl.cb + static_cast<size_t>(p.cy0 + c) * cl.stride + p.cx0 * cl.step;
    uint8_t* cr = cl.cr + static_cast<size_t>(p.cy0 + c) * p.crStride + p.cx0 * cl.step;
    if (p.ratio) {
      const int ly = std::max((p.cy0 + c) * cl.sy, p.roi.y) - p.roi.y;
      blendChromaRatioRow(cb, cr, cl.step, chromaSampled[c], chromaCoverage[c], factor[ly - r0],
                          bx0, cl.sx, p.roi.width, p.cw);
    } else {
      blendChromaRow(cb, cr, cl.step, chromaSampled[c], chromaCoverage[c], p.cw);
    }
  }
}

// The strips of chroma rows [0, ch) (and their luma rows), spread over the threads, each chunk
// of strips with its own sampler scratch.
void compositeStrips(const Pass& p, int ch, cv::Mat& sampled, cv::Mat2f& chromaUv,
                     cv::Mat1b& chromaCoverage, cv::Mat3b& chromaSampled,
                     std::vector<Compositor::StripScratch>& scratch) {
  const bool trilinear = p.options.filter == TextureFilter::Trilinear;
  const int stripRows = kStripRows / p.cl.sy, strips = (ch + stripRows - 1) / stripRows;
  const int chunks = ParallelRows::chunks(strips, p.roi.area());
  if (scratch.size() < static_cast<size_t>(chunks)) scratch.resize(chunks);
  ParallelRows::forEach(strips, chunks, [&](int strip, int chunk) {
    const int c0 = strip * stripRows, c1 = std::min(ch, c0 + stripRows);
    const int r0 = std::max((p.cy0 + c0) * p.cl.sy - p.roi.y, 0);
    const int r1 = std::min((p.cy0 + c1) * p.cl.sy - p.roi.y, p.roi.height);
    try {
      Compositor::StripScratch& s = scratch[chunk];
      MipSampler::sampleRows(*p.levels, p.uv, p.coverage, r0, r1, p.options.wrap, trilinear,
                             sampled, &s.sampler);
      if (p.ratio) {  // once per strip: its luma rows and its chroma rows' first luma rows
        FrameBuffer::reuseAs(s.factor, {p.roi.width, r1 - r0}, {p.frame->width, p.frame->height},
                             CV_32FC1);
        const float m = p.ratio->m;
        for (int r = r0; r < r1; ++r)
          p.ratio->field.gainRow(r, s.factor[r - r0], s.gainScratch, 1.f - m, m);
      }
      lumaStrip(p, sampled, r0, r1, s.factor);
      if (p.yuv)
        chromaStrip(p, chromaUv, chromaCoverage, chromaSampled, c0, c1, r0, s.sampler, s.factor);
    } catch (const cv::Exception&) {
      // Leaves this strip as it was: the frame path must not throw.
    }
  });
}

}  // namespace

void Compositor::composite(const UvMap& map, Texture& texture, TextureWrap wrap,
                           double shadingWeight, FrameView& frame) {
  CompositeOptions o;
  o.wrap = wrap;
  o.shadingWeight = shadingWeight;
  o.shading = ShadingModel::Guo;
  o.filter = TextureFilter::Bilinear;
  composite(map, texture, o, frame);
}

void Compositor::composite(const UvMap& map, Texture& texture, const CompositeOptions& options,
                           FrameView& frame, const cv::Mat1b* frameLuma) {
  if (map.empty() || texture.empty() || !frame.valid()) return;
  if (map.uv.size() != map.box.size() || map.coverage.size() != map.box.size()) return;
  const cv::Rect roi = map.box & cv::Rect(0, 0, frame.width, frame.height);
  if (roi.empty()) return;
  try {
    Pass p;
    p.frame = &frame, p.roi = roi;
    p.uv = map.uv(roi - map.box.tl()), p.coverage = map.coverage(roi - map.box.tl());
    p.options = options;
    p.m = static_cast<float>(std::min(std::max(options.shadingWeight, 0.0), 1.0));
    const PixelFormat format = frame.format;
    p.yuv = isYuv(format), p.gray = format == PixelFormat::GRAY8;
    p.rgbOrder =
        format == PixelFormat::RGB || format == PixelFormat::RGBx || format == PixelFormat::RGBA;
    p.bpp = bytesPerPixel(format), p.lumaStep = format == PixelFormat::YUY2 ? 2 : 1;
    // YUV frames take the texture in their own colorimetry, RGB BGR + BT.601 Y, and GRAY8 that
    // Y; luma planes sample a one-channel pyramid, chroma planes the Y'CbCr one.
    if (p.yuv) {
      p.levels = &texture.yuvLumaLevels(frame.matrix, frame.limitedRange);
      p.chromaLevels = &texture.yuvLevels(frame.matrix, frame.limitedRange);
    } else {
      p.levels = p.gray ? &texture.grayLevels() : &texture.bgryLevels();
    }
    const cv::Mat& tex = p.levels->front();
    // Ratio shading reads the frame's luma over the box before anything is written.
    RatioShade ratio{shade_, p.m, 0.f};
    if (options.shading == ShadingModel::Ratio && p.m < 1.f) {
      const int black = p.yuv && frame.limitedRange ? 16 : 0;
      const bool given =
          frameLuma && frameLuma->cols == frame.width && frameLuma->rows == frame.height;
      shade_.estimate(given ? (*frameLuma)(roi) : roiLuma(frame, roi, lumaScratch_), p.coverage,
                      black);
      ratio.black = static_cast<float>(black);
      if (shade_.valid()) p.ratio = &ratio;
    }

    // Work goes in strips of whole chroma rows, so that each strip's uv rows are read from
    // memory once and are still in cache for the chroma block means.
    p.cl = p.yuv ? chromaLayout(frame) : ChromaLayout{1, 1};
    p.crStride = format == PixelFormat::I420 ? frame.stride[2] : p.cl.stride;
    p.cx0 = roi.x / p.cl.sx, p.cy0 = roi.y / p.cl.sy;
    const int cx1 = (roi.x + roi.width - 1) / p.cl.sx + 1;
    const int cy1 = (roi.y + roi.height - 1) / p.cl.sy + 1;
    p.cw = cx1 - p.cx0;
    const int ch = cy1 - p.cy0;
    const cv::Size frameSize(frame.width, frame.height);
    const cv::Size chromaSize((frame.width + p.cl.sx - 1) / p.cl.sx,
                              (frame.height + p.cl.sy - 1) / p.cl.sy);
    FrameBuffer::reuseAs(sampled_, roi.size(), frameSize, tex.type());
    if (p.yuv) {
      FrameBuffer::reuseAs(chromaUv_, {p.cw, ch}, chromaSize, CV_32FC2);
      FrameBuffer::reuseAs(chromaCoverage_, {p.cw, ch}, chromaSize, CV_8UC1);
      FrameBuffer::reuseAs(chromaSampled_, {p.cw, ch}, chromaSize, CV_8UC3);
    }
    compositeStrips(p, ch, sampled_, chromaUv_, chromaCoverage_, chromaSampled_, scratch_);
  } catch (const cv::Exception&) {
    // The frame path must not throw; a failed composite leaves the frame (partly) unchanged.
  }
}

}  // namespace retexture
