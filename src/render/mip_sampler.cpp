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

const cv::Size kNoCap(1 << 20, 1 << 20);  // scratch grows with the strips, 25 % slack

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
// hold n interleaved (u, v) pairs, taken as level-0 coordinates and first mapped onto a level
// `scale` times level 0's size: texel centres, so u goes to (u + 0.5) * scale - 0.5.
void foldRow(const float* src, float* dst, int n, TextureWrap wrap, cv::Size tex, cv::Vec2f scale) {
  const float w = static_cast<float>(tex.width), h = static_cast<float>(tex.height);
  const bool mirror = wrap == TextureWrap::Mirror, clampOnly = wrap == TextureWrap::Clamp;
  const float pu = mirror ? 2.f * w : w, pv = mirror ? 2.f * h : h;
  const float su = scale[0], sv = scale[1], ou = 0.5f * su - 0.5f, ov = 0.5f * sv - 0.5f;
  int i = 0;
#if CV_SIMD128
  const cv::v_float32x4 period(pu, pv, pu, pv), inverse(1.f / pu, 1.f / pv, 1.f / pu, 1.f / pv);
  const cv::v_float32x4 mul(su, sv, su, sv), add(ou, ov, ou, ov);
  const cv::v_float32x4 size(w, h, w, h), last(w - 1.f, h - 1.f, w - 1.f, h - 1.f);
  const cv::v_float32x4 reflect(2.f * w - 1.f, 2.f * h - 1.f, 2.f * w - 1.f, 2.f * h - 1.f);
  const cv::v_float32x4 zero = cv::v_setzero_f32(), lo = cv::v_setall_f32(-1e9f),
                        hi = cv::v_setall_f32(1e9f);
  for (; i + 4 <= 2 * n; i += 4) {
    cv::v_float32x4 x = cv::v_load(src + i);
    x = (x & (x == x)) * mul + add;  // NaN -> 0, onto the level (exact at level 0)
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
    float x = noNan(src[i]) * (isU ? su : sv) + (isU ? ou : ov);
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

// Folds uv rows [r0, r1) and columns [x0, x1), mapped onto pyramid level `lv`, and remaps that
// level into the same columns of `dst` (r1 - r0 rows, uv's width, already allocated).
void remapLevel(const std::vector<cv::Mat>& levels, int lv, const cv::Mat2f& uv, int r0, int r1,
                int x0, int x1, TextureWrap wrap, cv::Mat2f& fold, cv::Mat& dst) {
  const cv::Mat& tex = levels[lv];
  const int n = x1 - x0;
  FrameBuffer::reuseAs(fold, {n, r1 - r0}, kNoCap, CV_32FC2);
  const cv::Vec2f scale(static_cast<float>(tex.cols) / static_cast<float>(levels[0].cols),
                        static_cast<float>(tex.rows) / static_cast<float>(levels[0].rows));
  for (int r = r0; r < r1; ++r)
    foldRow(uv[r][x0].val, fold[r - r0][0].val, n, wrap, tex.size(), scale);
  cv::Mat cols = dst.colRange(x0, x1);
  cv::remap(tex, cols, fold, cv::noArray(), cv::INTER_LINEAR, borderFor(wrap));
}

constexpr float kPureBand = MipSampler::kPureBand;  // continuous in lambda (see the header)

// The level lambda of squared footprint q (0 below one texel per pixel), its lower level a in
// [0, top] and the blend fraction towards a + 1; a block that reads a + 1 alone gets a + 1, 0.
inline void levelOf(float q, int top, int& a, float& f) {
  const float lambda = q > 1.f ? std::min(0.5f * fastLog2(q), static_cast<float>(top)) : 0.f;
  a = std::min(static_cast<int>(lambda), top);
  f = std::min(std::max(lambda - static_cast<float>(a), 0.f), 1.f);
  f = std::min(std::max((f - kPureBand) * (1.f / (1.f - 2.f * kPureBand)), 0.f), 1.f);
  if (a == top) f = 0.f;
  if (f >= 1.f) ++a, f = 0.f;
}

constexpr int kBlock = MipSampler::kBlockColumns;
// The footprint grid within a block: every 8th column of every 4th row (4 of a 16x8 block's
// pixels). A 4 x 4 grid evaluated twice as many footprints, for no change the look gate sees
// (shimmer on the still 60-degree panel 0.084 -> 0.073 levels, input 0.74).
constexpr int kStepX = 8, kStepY = 4;

// Whether any coverage byte in rows [r0, r1), columns [x0, x1) is non-zero, 8 bytes at a time:
// the blocks outside the region (the box's corners) would otherwise be scanned pixel by pixel.
bool anyDrawn(const cv::Mat1b& coverage, int r0, int r1, int x0, int x1) {
  for (int r = r0; r < r1; ++r) {
    const uint8_t* c = coverage[r];
    int x = x0;
    for (; x + 8 <= x1; x += 8) {
      uint64_t word;
      std::memcpy(&word, c + x, 8);
      if (word) return true;
    }
    for (; x < x1; ++x)
      if (c[x]) return true;
  }
  return false;
}

// The largest squared footprint of the block's drawn pixels on its grid (columns x0, x0 + 8 of
// rows r0, r0 + 4), or of all its drawn pixels where none on the grid is; -1 where the
// block draws nothing. The uv map is smooth within a block, and the largest footprint is the one
// that must not alias (a GPU takes one level per 2x2 quad in the same spirit).
float blockFootprint(const cv::Mat2f& uv, const cv::Mat1b& coverage, int r0, int r1, int x0,
                     int x1) {
  auto largest = [&](int stepX, int stepY) {
    float most = -1.f;
    for (int r = r0; r < r1; r += stepY) {
      const cv::Vec2f* a = uv[r];
      const cv::Vec2f* b = r + 1 < r1 ? uv[r + 1] : r > r0 ? uv[r - 1] : uv[r];
      const uint8_t* c = coverage[r];
      for (int x = x0; x < x1; x += stepX)
        if (c[x]) most = std::max(most, footprint(a, b, c, x, uv.cols));
    }
    return most;
  };
  const float onGrid = largest(kStepX, kStepY);
  return onGrid >= 0.f ? onGrid : anyDrawn(coverage, r0, r1, x0, x1) ? largest(1, 1) : -1.f;
}

// Each block's levels. Blocks that draw nothing take their left (else right) neighbour's lower
// level and no blend, so that they do not split the runs that are remapped together.
void planBlocks(const cv::Mat2f& uv, const cv::Mat1b& coverage, int r0, int r1, int top,
                std::vector<MipSampler::BlockLevel>& blocks) {
  const int n = (uv.cols + kBlock - 1) / kBlock;
  blocks.assign(n, MipSampler::BlockLevel{});
  int firstDrawn = -1;
  for (int k = 0; k < n; ++k) {
    MipSampler::BlockLevel& b = blocks[k];
    const float q =
        blockFootprint(uv, coverage, r0, r1, k * kBlock, std::min((k + 1) * kBlock, uv.cols));
    const bool drawn = q >= 0.f;
    if (drawn) levelOf(q, top, b.level, b.blend);
    if (drawn && firstDrawn < 0) firstDrawn = k;
    if (!drawn && k > 0) b.level = blocks[k - 1].level;
  }
  for (int k = 0; k < firstDrawn; ++k) blocks[k].level = blocks[firstDrawn].level;
}

// Calls f(level, x0, x1) for each run of consecutive blocks with the same key(block) >= 0.
template <typename Key, typename F>
void forEachRun(const std::vector<MipSampler::BlockLevel>& blocks, int cols, Key key, F&& f) {
  const int n = static_cast<int>(blocks.size());
  for (int k = 0; k < n;) {
    const int lv = key(blocks[k]);
    int end = k + 1;
    while (end < n && key(blocks[end]) == lv) ++end;
    if (lv >= 0) f(lv, k * kBlock, std::min(end * kBlock, cols));
    k = end;
  }
}

// The blend weight in 1/128 steps: (b - a) * w stays within int16 (|b - a| <= 255), and the
// result is within 1.5 levels of the exact blend.
constexpr int kWeightBits = 7;

// a + ((b - a) * w + 64) >> 7, per byte (arithmetic shift: rounds half up).
inline uint8_t lerpFixed(int a, int b, int w) {
  return static_cast<uint8_t>(a + (((b - a) * w + (1 << (kWeightBits - 1))) >> kWeightBits));
}

#if CV_SIMD128
// lerpFixed() for 16 lanes, the same integer expression.
inline cv::v_uint8x16 lerpFixed16(const cv::v_uint8x16& a, const cv::v_uint8x16& b,
                                  const cv::v_int16x8& w) {
  cv::v_uint16x8 a16[2], b16[2];
  cv::v_expand(a, a16[0], a16[1]);
  cv::v_expand(b, b16[0], b16[1]);
  const cv::v_int16x8 half = cv::v_setall_s16(1 << (kWeightBits - 1));
  cv::v_int16x8 r[2];
  for (int h = 0; h < 2; ++h) {
    const cv::v_int16x8 ai = cv::v_reinterpret_as_s16(a16[h]);
    const cv::v_int16x8 d = cv::v_reinterpret_as_s16(b16[h]) - ai;
    r[h] = ai + ((cv::v_mul_wrap(d, w) + half) >> kWeightBits);
  }
  return cv::v_pack_u(r[0], r[1]);
}
#endif

// dst blended towards upper by f over columns [x0, x1) of every row, in fixed point (lerpFixed;
// 8-bit bytes, SIMD and scalar alike): the blend's share of sampling fell from 0.11 to 0.07 ms
// per 720p frame against a float blend.
void blendColumns(cv::Mat& dst, const cv::Mat& upper, int x0, int x1, float f) {
  const int cn = dst.channels(), n = (x1 - x0) * cn;
  const int w = cvRound(f * (1 << kWeightBits));
  for (int r = 0; r < dst.rows; ++r) {
    uint8_t* o = dst.ptr<uint8_t>(r) + x0 * cn;
    const uint8_t* u = upper.ptr<uint8_t>(r) + x0 * cn;
    int i = 0;
#if CV_SIMD128
    const cv::v_int16x8 wv = cv::v_setall_s16(static_cast<int16_t>(w));
    for (; i + 16 <= n; i += 16)
      cv::v_store(o + i, lerpFixed16(cv::v_load(o + i), cv::v_load(u + i), wv));
#endif
    for (; i < n; ++i) o[i] = lerpFixed(o[i], u[i], w);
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
  if (!trilinear || levels.size() < 2 || coverage.size() != uv.size()) {
    remapLevel(levels, 0, uv, r0, r1, 0, uv.cols, wrap, s.fold, dst);
    return;
  }
  planBlocks(uv, coverage, r0, r1, static_cast<int>(levels.size()) - 1, s.blocks);
  // Each run of blocks with one lower level is sampled from it straight into dst (a strip at
  // about 1:1 is one run of level 0: exactly bilinear); the blocks that blend sample the level
  // above into `upper`, run by run, and blend it in.
  forEachRun(
      s.blocks, uv.cols, [](const BlockLevel& b) { return b.level; },
      [&](int lv, int x0, int x1) {
        remapLevel(levels, lv, uv, r0, r1, x0, x1, wrap, s.fold, dst);
      });
  FrameBuffer::reuseAs(s.upper, dst.size(), kNoCap, dst.type());
  forEachRun(
      s.blocks, uv.cols, [](const BlockLevel& b) { return b.blend > 0.f ? b.level + 1 : -1; },
      [&](int lv, int x0, int x1) {
        remapLevel(levels, lv, uv, r0, r1, x0, x1, wrap, s.fold, s.upper);
      });
  for (size_t k = 0; k < s.blocks.size(); ++k)
    if (s.blocks[k].blend > 0.f)
      blendColumns(dst, s.upper, static_cast<int>(k) * kBlock,
                   std::min(static_cast<int>(k + 1) * kBlock, uv.cols), s.blocks[k].blend);
}

}  // namespace retexture
