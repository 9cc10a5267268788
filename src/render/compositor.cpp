// SPDX-License-Identifier: GPL-3.0-or-later
// Compositor: samples the texture at each pixel's UV and blends it in YCbCr (eq. 10-12).
#include "render/compositor.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "render/frame_buffer.hpp"

namespace retexture {

namespace {

constexpr int kStripRows = 8;           // rows folded and sampled at a time (stays in cache)
constexpr int kParallelPixels = 32768;  // below this, threads cost more than they save

inline uint8_t clampByte(int v) {
  return static_cast<uint8_t>(std::min(std::max(v, 0), 255));
}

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

// Folds uv rows [r0, r1) into `fold` and samples the texture there into sampled rows [r0, r1).
void sampleRows(const cv::Mat& tex, const cv::Mat2f& uv, int r0, int r1, TextureWrap wrap,
                cv::Mat2f& fold, cv::Mat& sampled) {
  fold.create(r1 - r0, uv.cols);
  for (int r = r0; r < r1; ++r)
    foldRow(uv[r][0].val, fold[r - r0][0].val, uv.cols, wrap, tex.size());
  cv::Mat dst = sampled.rowRange(r0, r1);
  cv::remap(tex, dst, fold, cv::noArray(), cv::INTER_LINEAR, borderFor(wrap));
}

// Runs f(r0, r1) over strips of `stripRows` rows, on several threads when the area pays.
template <typename F>
void forStrips(int rows, int stripRows, long pixels, F&& f) {
  const int strips = (rows + stripRows - 1) / stripRows;
  auto body = [&](const cv::Range& range) {
    try {
      for (int s = range.start; s < range.end; ++s)
        f(s * stripRows, std::min(rows, (s + 1) * stripRows));
    } catch (const cv::Exception&) {
      // Leaves this strip as it was: the frame path must not throw.
    }
  };
  if (pixels < kParallelPixels)
    body(cv::Range(0, strips));
  else
    cv::parallel_for_(cv::Range(0, strips), body);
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
inline void blendRgbPixel(uint8_t* p, int offB, int offR, const uint8_t* t, float a, float im) {
  const int b = p[offB], g = p[1], r = p[offR];
  const float yt = static_cast<float>(t[3]);
  const float y =
      std::min(255.f, std::max(0.f, yt + static_cast<float>(rgbLuma(r, g, b) - t[3]) * im));
  float scale = 1.f;
  float delta[3];
  for (int c = 0; c < 3; ++c) {
    delta[c] = static_cast<float>(t[c]) - yt;
    if (delta[c] > 0.f) scale = std::min(scale, (255.f - y) / delta[c]);
    if (delta[c] < 0.f) scale = std::min(scale, y / -delta[c]);
  }
  p[offB] = blendScalar(b, clampByte(cvRound(y + scale * delta[0])), a);
  p[1] = blendScalar(g, clampByte(cvRound(y + scale * delta[1])), a);
  p[offR] = blendScalar(r, clampByte(cvRound(y + scale * delta[2])), a);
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

// base + round((target - base) * coverage * k), 16 lanes.
inline v_uint8x16 blend16(const v_uint8x16& base, const v_uint8x16& target, const F16& a) {
  const F16 b = toFloat(base), t = toFloat(target);
  v_int32x4 r[4];
  for (int j = 0; j < 4; ++j) r[j] = cv::v_round(b.v[j] + (t.v[j] - b.v[j]) * a.v[j]);
  return toBytes(r[0], r[1], r[2], r[3]);
}

inline F16 alpha16(const v_uint8x16& coverage, float k) {
  F16 a = toFloat(coverage);
  for (v_float32x4& v : a.v) v = v * cv::v_setall_f32(k);
  return a;
}

inline v_int32x4 clampInt(const v_int32x4& x) {
  return cv::v_min(cv::v_max(x, cv::v_setzero_s32()), cv::v_setall_s32(255));
}

// Channel `c` of 16 pixels of `cn` interleaved channels (3 or 4).
inline v_uint8x16 loadChannel(const uint8_t* p, int cn, int c) {
  v_uint8x16 v[4] = {};
  if (cn == 3)
    cv::v_load_deinterleave(p, v[0], v[1], v[2]);
  else
    cv::v_load_deinterleave(p, v[0], v[1], v[2], v[3]);
  return v[c];
}

// 16 RGB-family pixels at p (3 or 4 bytes each) from 16 BGRY texture samples.
inline void blendRgb16(uint8_t* p, int bpp, bool rgbOrder, const uint8_t* t, const F16& a,
                       float im) {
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
    const v_float32x4 y =
        cv::v_min(full, cv::v_max(zero, TY.v[j] + (yi - TY.v[j]) * cv::v_setall_f32(im)));
    const v_float32x4 db = TB.v[j] - TY.v[j], dg = TG.v[j] - TY.v[j], dr = TR.v[j] - TY.v[j];
    auto bound = [&](const v_float32x4& d) {
      return cv::v_select(d > zero, full - y, y) / (cv::v_abs(d) + tiny);
    };
    const v_float32x4 sc = cv::v_min(one, cv::v_min(bound(db), cv::v_min(bound(dg), bound(dr))));
    auto blendOne = [&](const F16& I, const v_float32x4& d) {
      const v_float32x4 target = cv::v_cvt_f32(clampInt(cv::v_round(y + sc * d)));
      return cv::v_round(I.v[j] + (target - I.v[j]) * a.v[j]);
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

// Luma row: y[i * step] = Yi + alpha * m * (Yt - Yi); Yt is channel `tc` of `tcn`-channel t.
void blendLumaRow(uint8_t* y, int step, const uint8_t* t, int tcn, int tc, const uint8_t* cov,
                  int n, float k) {
  int x = 0;
#if CV_SIMD128
  for (; x + 16 <= n; x += 16) {
    const int kind = coverageKind(cov + x);
    if (kind == 0) continue;
    if (kind == 2) {
      for (int i = x; i < x + 16; ++i)
        if (cov[i]) y[i * step] = blendScalar(y[i * step], t[i * tcn + tc], cov[i] * k);
      continue;
    }
    const F16 a = alpha16(cv::v_load(cov + x), k);
    const v_uint8x16 tv = loadChannel(t + x * tcn, tcn, tc);
    if (step == 1) {
      cv::v_store(y + x, blend16(cv::v_load(y + x), tv, a));
    } else {  // YUY2: chroma bytes pass through unchanged
      v_uint8x16 yy, cc;
      cv::v_load_deinterleave(y + 2 * x, yy, cc);
      cv::v_store_interleave(y + 2 * x, blend16(yy, tv, a), cc);
    }
  }
#endif
  for (; x < n; ++x)
    if (cov[x]) y[x * step] = blendScalar(y[x * step], t[x * tcn + tc], cov[x] * k);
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

// Chroma row: Cb/Cr = Ci + alpha * (Ct - Ci), t holds Y'CbCr samples.
void blendChromaRow(uint8_t* cb, uint8_t* cr, int step, const cv::Vec3b* t, const uint8_t* cov,
                    int n) {
  const float k = 1.f / 255.f;
  for (int x = 0; x < n; ++x) {
    if (!cov[x]) continue;
    const float a = cov[x] * k;
    cb[x * step] = blendScalar(cb[x * step], t[x][1], a);
    cr[x * step] = blendScalar(cr[x * step], t[x][2], a);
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

}  // namespace

void Compositor::composite(const UvMap& map, Texture& texture, TextureWrap wrap,
                           double shadingWeight, FrameView& frame) {
  if (map.empty() || texture.empty() || !frame.valid()) return;
  if (map.uv.size() != map.box.size() || map.coverage.size() != map.box.size()) return;
  const cv::Rect roi = map.box & cv::Rect(0, 0, frame.width, frame.height);
  if (roi.empty()) return;
  try {
    const cv::Mat2f uv = map.uv(roi - map.box.tl());
    const cv::Mat1b coverage = map.coverage(roi - map.box.tl());
    const double m = std::min(std::max(shadingWeight, 0.0), 1.0);
    const PixelFormat format = frame.format;
    const bool yuv = isYuv(format), gray = format == PixelFormat::GRAY8;
    const bool rgbOrder =
        format == PixelFormat::RGB || format == PixelFormat::RGBx || format == PixelFormat::RGBA;
    const int bpp = bytesPerPixel(format), lumaStep = format == PixelFormat::YUY2 ? 2 : 1;
    // YUV frames take the texture in their own colorimetry; RGB and GRAY8 take BGR + BT.601 Y.
    const cv::Mat tex =
        yuv ? cv::Mat(texture.yuv(frame.matrix, frame.limitedRange)) : cv::Mat(texture.bgry());
    const int lumaChannel = yuv ? 0 : 3;
    const float lumaK = static_cast<float>(m / 255.0), im = static_cast<float>(1.0 - m);

    // Work goes in strips of whole chroma rows, so that each strip's uv rows are read from
    // memory once and are still in cache for the chroma block means.
    const ChromaLayout cl = yuv ? chromaLayout(frame) : ChromaLayout{1, 1};
    const int crStride = format == PixelFormat::I420 ? frame.stride[2] : cl.stride;
    const int cx0 = roi.x / cl.sx, cx1 = (roi.x + roi.width - 1) / cl.sx + 1;
    const int cy0 = roi.y / cl.sy, cy1 = (roi.y + roi.height - 1) / cl.sy + 1;
    const int cw = cx1 - cx0, ch = cy1 - cy0;
    const cv::Size frameSize(frame.width, frame.height);
    const cv::Size chromaSize((frame.width + cl.sx - 1) / cl.sx,
                              (frame.height + cl.sy - 1) / cl.sy);
    FrameBuffer::reuseAs(sampled_, roi.size(), frameSize, tex.type());
    if (yuv) {
      FrameBuffer::reuseAs(chromaUv_, {cw, ch}, chromaSize, CV_32FC2);
      FrameBuffer::reuseAs(chromaCoverage_, {cw, ch}, chromaSize, CV_8UC1);
      FrameBuffer::reuseAs(chromaSampled_, {cw, ch}, chromaSize, CV_8UC3);
    }
    forStrips(ch, kStripRows / cl.sy, roi.area(), [&](int c0, int c1) {
      const int r0 = std::max((cy0 + c0) * cl.sy - roi.y, 0);
      const int r1 = std::min((cy0 + c1) * cl.sy - roi.y, roi.height);
      cv::Mat2f fold;
      sampleRows(tex, uv, r0, r1, wrap, fold, sampled_);
      for (int r = r0; r < r1; ++r) {
        uint8_t* p = frame.data[0] + static_cast<size_t>(roi.y + r) * frame.stride[0] +
                     roi.x * (yuv ? lumaStep : bpp);
        const uint8_t* t = sampled_.ptr<uint8_t>(r);
        if (yuv || gray)  // Y = Yi + alpha * m * (Yt - Yi): eq. 12 blended by coverage
          blendLumaRow(p, lumaStep, t, tex.channels(), lumaChannel, coverage[r], roi.width, lumaK);
        else
          blendRgbRow(p, bpp, rgbOrder, t, coverage[r], roi.width, im);
      }
      if (!yuv) return;

      // Chroma at its own resolution: mean uv and mean coverage of each block (eq. 10-11).
      for (int c = c0; c < c1; ++c) {
        const int fy0 = (cy0 + c) * cl.sy, fy1 = std::min(fy0 + cl.sy, frame.height);
        const int ly0 = std::max(fy0, roi.y) - roi.y;
        const int ly1 = std::min(fy1, roi.y + roi.height) - roi.y;
        blockMeans(uv, coverage, ly0, ly1, fy1 - fy0, cx0 * cl.sx - roi.x, cl.sx,
                   frame.width - roi.x, chromaUv_[c], chromaCoverage_[c]);
      }
      sampleRows(tex, chromaUv_, c0, c1, wrap, fold, chromaSampled_);
      for (int c = c0; c < c1; ++c) {
        uint8_t* cb = cl.cb + static_cast<size_t>(cy0 + c) * cl.stride + cx0 * cl.step;
        uint8_t* cr = cl.cr + static_cast<size_t>(cy0 + c) * crStride + cx0 * cl.step;
        blendChromaRow(cb, cr, cl.step, chromaSampled_[c], chromaCoverage_[c], cw);
      }
    });
  } catch (const cv::Exception&) {
    // The frame path must not throw; a failed composite leaves the frame (partly) unchanged.
  }
}

}  // namespace retexture
