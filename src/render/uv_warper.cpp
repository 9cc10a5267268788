// SPDX-License-Identifier: GPL-3.0-or-later
// UvWarper: moves the key frame's UV map onto the current frame through the mesh's triangles.
#include "render/uv_warper.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/core/hal/intrin.hpp>

#include "mesh/triangle_raster.hpp"
#include "render/frame_buffer.hpp"
#include "render/parallel_rows.hpp"

namespace retexture {

namespace {

constexpr float kFarCoord = 1.0e6f;  // keeps far-off nodes inside int range
constexpr double kMinArea = 0.5;     // px^2; smaller or flipped current triangles are skipped
constexpr int kBandRows = 16;        // rows rasterized and warped together
constexpr int kSliver = 3;           // px beyond a triangle, along a row, that keep coverage

using Affine = UvWarper::Affine;
using Triangle = UvWarper::Triangle;

bool finite(const cv::Point2f& p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

// The affine map taking current triangle p onto key triangle q, in double then rounded.
Affine affineBetween(const cv::Point2f* p, const cv::Point2f* q) {
  const double ux = p[1].x - p[0].x, uy = p[1].y - p[0].y;
  const double vx = p[2].x - p[0].x, vy = p[2].y - p[0].y;
  const double det = ux * vy - uy * vx;
  const double i00 = vy / det, i01 = -vx / det, i10 = -uy / det, i11 = ux / det;  // [u v]^-1
  const double sx = q[1].x - q[0].x, sy = q[1].y - q[0].y;
  const double tx = q[2].x - q[0].x, ty = q[2].y - q[0].y;
  const double a = sx * i00 + tx * i10, b = sx * i01 + tx * i11;
  const double d = sy * i00 + ty * i10, e = sy * i01 + ty * i11;
  return {static_cast<float>(a),
          static_cast<float>(b),
          static_cast<float>(q[0].x - a * p[0].x - b * p[0].y),
          static_cast<float>(d),
          static_cast<float>(e),
          static_cast<float>(q[0].y - d * p[0].x - e * p[0].y)};
}

// Output box: bounding box of the finite current positions, grown 1 px, clipped to the frame.
cv::Rect outputBox(const std::vector<cv::Point2f>& positions, cv::Size frameSize) {
  float x0 = kFarCoord, y0 = kFarCoord, x1 = -kFarCoord, y1 = -kFarCoord;
  for (const cv::Point2f& p : positions) {
    if (!finite(p)) continue;
    x0 = std::min(x0, p.x), y0 = std::min(y0, p.y), x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
  }
  if (x0 > x1 || y0 > y1) return {};
  const cv::Point tl(cvFloor(std::max(x0, -kFarCoord)) - 1, cvFloor(std::max(y0, -kFarCoord)) - 1);
  const cv::Point br(cvCeil(std::min(x1, kFarCoord)) + 2, cvCeil(std::min(y1, kFarCoord)) + 2);
  return cv::Rect(tl, br) & cv::Rect(cv::Point(0, 0), frameSize);
}

// Bilinear lookups in the key map: uv with replicated borders, coverage with a zero border, i.e.
// cv::remap's INTER_LINEAR with BORDER_REPLICATE / BORDER_CONSTANT, but in float and fused: remap
// has no SIMD path for 2-channel float maps, quantizes positions to 1/32 px, and would need a
// position map plus a second pass for the coverage.
struct KeySampler {
  const uint8_t* uv;
  const uint8_t* cov;
  size_t uvStep, covStep;
  int w, h;  // at least 2 x 2

  // (x, y) in key-map coordinates.
  void sample(float x, float y, float* outUv, uint8_t* outCov) const {
    const float cx = std::min(std::max(x, 0.f), static_cast<float>(w - 1));
    const float cy = std::min(std::max(y, 0.f), static_cast<float>(h - 1));
    const int ix = std::min(static_cast<int>(cx), w - 2),
              iy = std::min(static_cast<int>(cy), h - 2);
    const float fx = cx - static_cast<float>(ix), fy = cy - static_cast<float>(iy);
    const float w00 = (1.f - fx) * (1.f - fy), w01 = fx * (1.f - fy);
    const float w10 = (1.f - fx) * fy, w11 = fx * fy;
    const float* u0 = reinterpret_cast<const float*>(uv + iy * uvStep) + 2 * ix;
    const float* u1 = reinterpret_cast<const float*>(uv + (iy + 1) * uvStep) + 2 * ix;
    outUv[0] = u0[0] * w00 + u0[2] * w01 + u1[0] * w10 + u1[2] * w11;
    outUv[1] = u0[1] * w00 + u0[3] * w01 + u1[1] * w10 + u1[3] * w11;
    if (cx == x && cy == y) {  // all four texels inside: the same weights
      const uint8_t* c0 = cov + iy * covStep + ix;
      const uint8_t* c1 = c0 + covStep;
      *outCov =
          static_cast<uint8_t>(cvRound(c0[0] * w00 + c0[1] * w01 + c1[0] * w10 + c1[1] * w11));
    } else {
      *outCov = borderCoverage(x, y);
      // Beyond the box, continue the map along its border cell's gradient rather than repeating
      // the border: nodes added for newly visible surface may have key positions out there.
      const float ex = x - cx, ey = y - cy;
      if (std::isfinite(ex) && std::isfinite(ey)) {
        for (int c = 0; c < 2; ++c) {
          const float gx = (u0[2 + c] - u0[c]) * (1.f - fy) + (u1[2 + c] - u1[c]) * fy;
          const float gy = (u1[c] - u0[c]) * (1.f - fx) + (u1[2 + c] - u0[2 + c]) * fx;
          outUv[c] += gx * ex + gy * ey;
        }
      }
    }
  }

  // Bilinear coverage where some of the four texels lie outside the map (and count as 0).
  uint8_t borderCoverage(float x, float y) const {
    if (!(x > -1.f && y > -1.f && x < static_cast<float>(w) && y < static_cast<float>(h))) return 0;
    const int ix = cvFloor(x), iy = cvFloor(y);
    const float fx = x - static_cast<float>(ix), fy = y - static_cast<float>(iy);
    auto at = [&](int xx, int yy) {
      return xx >= 0 && yy >= 0 && xx < w && yy < h ? static_cast<float>(cov[yy * covStep + xx])
                                                    : 0.f;
    };
    const float v = (at(ix, iy) * (1.f - fx) + at(ix + 1, iy) * fx) * (1.f - fy) +
                    (at(ix, iy + 1) * (1.f - fx) + at(ix + 1, iy + 1) * fx) * fy;
    return static_cast<uint8_t>(cvRound(v));
  }
};

#if CV_SIMD128
// Four consecutive pixels of one run, all of whose lookups fall inside the key map: the scalar
// sample() arithmetic, four lanes at a time.
inline bool sample4(const KeySampler& s, const cv::v_float32x4& x, const cv::v_float32x4& y,
                    float* outUv, uint8_t* outCov) {
  using cv::v_float32x4;
  const v_float32x4 zero = cv::v_setzero_f32(), one = cv::v_setall_f32(1.f);
  const v_float32x4 wm = cv::v_setall_f32(static_cast<float>(s.w - 1));
  const v_float32x4 hm = cv::v_setall_f32(static_cast<float>(s.h - 1));
  if (!cv::v_check_all((x >= zero) & (x <= wm) & (y >= zero) & (y <= hm))) return false;
  const cv::v_int32x4 ix = cv::v_min(cv::v_trunc(x), cv::v_setall_s32(s.w - 2));
  const cv::v_int32x4 iy = cv::v_min(cv::v_trunc(y), cv::v_setall_s32(s.h - 2));
  const v_float32x4 fx = x - cv::v_cvt_f32(ix), fy = y - cv::v_cvt_f32(iy);
  const v_float32x4 w00 = (one - fx) * (one - fy), w01 = fx * (one - fy);
  const v_float32x4 w10 = (one - fx) * fy, w11 = fx * fy;
  int ixs[4], iys[4];
  cv::v_store(ixs, ix);
  cv::v_store(iys, iy);
  v_float32x4 top[4], bottom[4];
  int ct[4], cb[4];  // the two coverage texels of each row, as lo | hi << 8
  for (int i = 0; i < 4; ++i) {
    const uint8_t* u0 = s.uv + iys[i] * s.uvStep + 8 * ixs[i];
    top[i] = cv::v_load(reinterpret_cast<const float*>(u0));
    bottom[i] = cv::v_load(reinterpret_cast<const float*>(u0 + s.uvStep));
    const uint8_t* c0 = s.cov + iys[i] * s.covStep + ixs[i];
    uint16_t pair[2];
    std::memcpy(&pair[0], c0, 2);
    std::memcpy(&pair[1], c0 + s.covStep, 2);
    ct[i] = pair[0], cb[i] = pair[1];
  }
  v_float32x4 u00, v00, u01, v01, u10, v10, u11, v11;
  cv::v_transpose4x4(top[0], top[1], top[2], top[3], u00, v00, u01, v01);
  cv::v_transpose4x4(bottom[0], bottom[1], bottom[2], bottom[3], u10, v10, u11, v11);
  const v_float32x4 u = u00 * w00 + u01 * w01 + u10 * w10 + u11 * w11;
  const v_float32x4 v = v00 * w00 + v01 * w01 + v10 * w10 + v11 * w11;
  cv::v_store_interleave(outUv, u, v);
  const cv::v_int32x4 lo = cv::v_setall_s32(0xff);
  const cv::v_int32x4 t(ct[0], ct[1], ct[2], ct[3]), b(cb[0], cb[1], cb[2], cb[3]);
  const v_float32x4 c = cv::v_cvt_f32(t & lo) * w00 + cv::v_cvt_f32(t >> 8) * w01 +
                        cv::v_cvt_f32(b & lo) * w10 + cv::v_cvt_f32(b >> 8) * w11;
  const cv::v_int16x8 c16 = cv::v_pack(cv::v_round(c), cv::v_round(c));
  const unsigned bytes = cv::v_reinterpret_as_u32(cv::v_pack_u(c16, c16)).get0();
  std::memcpy(outCov, &bytes, 4);
  return true;
}
#endif

// One output row. idx: triangle index + 1 per pixel, 0 = none; a pixel without one borrows the
// triangle to its left (or `first`, the row's first one) for an extrapolated uv, with coverage
// sampled through it within kSliver px of a triangle along the row, else
// 0, as does every pixel when `borrowed` (a row without triangles using another row's idx).
void warpRow(const KeySampler sampler, const std::vector<Affine>& affines, const int* idx,
             int first, bool borrowed, cv::Point origin, int width, float* uv, uint8_t* cov) {
  const float y = static_cast<float>(origin.y);
  int last = first;
  for (int x = 0; x < width;) {
    const int id = idx[x], start = x;
    int end = x + 1;
    while (end < width && idx[end] == id) ++end;
    if (id) last = id;
    const Affine A = affines[last - 1];  // constant along the run
    const float ux = A.b * y + A.c, vy = A.e * y + A.f;
#if CV_SIMD128
    const cv::v_float32x4 ramp(0.f, 1.f, 2.f, 3.f);
    for (; x + 4 <= end; x += 4) {
      const cv::v_float32x4 fx = cv::v_setall_f32(static_cast<float>(origin.x + x)) + ramp;
      const cv::v_float32x4 kx = fx * cv::v_setall_f32(A.a) + cv::v_setall_f32(ux);
      const cv::v_float32x4 ky = fx * cv::v_setall_f32(A.d) + cv::v_setall_f32(vy);
      if (!sample4(sampler, kx, ky, uv + 2 * x, cov + x)) break;
    }
#endif
    for (; x < end; ++x) {
      const float fx = static_cast<float>(origin.x + x);
      sampler.sample(A.a * fx + ux, A.d * fx + vy, uv + 2 * x, cov + x);
    }
    if (borrowed) {
      std::fill(cov + start, cov + end, uint8_t{0});
    } else if (!id) {
      // The mesh's outline is a chord polygon inside the region's curved outline: pixels next to
      // a triangle keep the key coverage (the outline's sliver and its anti-aliased ramp); gaps
      // farther out (folds, flipped triangles) draw nothing.
      const int from = start > 0 ? start + kSliver : start;
      const int to = end < width ? end - kSliver : end;
      if (from < to) std::fill(cov + from, cov + to, uint8_t{0});
    }
  }
}

}  // namespace

void UvWarper::collectTriangles(const std::vector<cv::Point2f>& keyPositions,
                                const std::vector<cv::Point2f>& currentPositions,
                                const std::vector<cv::Vec3i>& triangles, cv::Point keyTl,
                                cv::Point boxTl) {
  // The usable current triangles, with their affine maps folded with the key map's origin
  // so that they give key-map coordinates directly.
  const int n = static_cast<int>(std::min(keyPositions.size(), currentPositions.size()));
  const cv::Point2f keyOrigin(static_cast<float>(keyTl.x), static_cast<float>(keyTl.y));
  const cv::Point2f boxOrigin(static_cast<float>(boxTl.x), static_cast<float>(boxTl.y));
  affines_.clear();
  tris_.clear();
  for (const cv::Vec3i& t : triangles) {
    if (t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] >= n || t[1] >= n || t[2] >= n) continue;
    cv::Point2f cur[3], key[3];
    Triangle tri;
    bool ok = true;
    for (int i = 0; i < 3; ++i) {
      cur[i] = currentPositions[t[i]], key[i] = keyPositions[t[i]] - keyOrigin;
      ok = ok && finite(cur[i]) && finite(key[i]);
      tri.p[i].x = std::min(std::max(cur[i].x - boxOrigin.x, -kFarCoord), kFarCoord);
      tri.p[i].y = std::min(std::max(cur[i].y - boxOrigin.y, -kFarCoord), kFarCoord);
    }
    const double area = 0.5 * ((cur[1].x - cur[0].x) * static_cast<double>(cur[2].y - cur[0].y) -
                               (cur[1].y - cur[0].y) * static_cast<double>(cur[2].x - cur[0].x));
    if (!ok || !(area > kMinArea)) continue;
    tri.ymin = std::min({tri.p[0].y, tri.p[1].y, tri.p[2].y});
    tri.ymax = std::max({tri.p[0].y, tri.p[1].y, tri.p[2].y});
    affines_.push_back(affineBetween(cur, key));
    tris_.push_back(tri);
  }
}

void UvWarper::warp(const UvMap& keyMapIn, const std::vector<cv::Point2f>& keyPositions,
                    const std::vector<cv::Point2f>& currentPositions,
                    const std::vector<cv::Vec3i>& triangles, cv::Size frameSize, UvMap& out,
                    cv::Rect extend) {
  const UvMap keyCopy = &keyMapIn == &out ? keyMapIn : UvMap();  // headers; out is rewritten
  const UvMap& keyMap = &keyMapIn == &out ? keyCopy : keyMapIn;
  cv::Rect box = keyMap.empty() ? cv::Rect() : outputBox(currentPositions, frameSize);
  if (!box.empty() && !extend.empty()) box = (box | extend) & cv::Rect(cv::Point(0, 0), frameSize);
  out.box = cv::Rect();
  if (box.empty() || keyMap.uv.size() != keyMap.box.size() ||
      keyMap.coverage.size() != keyMap.box.size() || keyMap.box.width < 2 || keyMap.box.height < 2)
    return;

  try {
    collectTriangles(keyPositions, currentPositions, triangles, keyMap.box.tl(), box.tl());
    const std::vector<Affine>& affines = affines_;
    const std::vector<Triangle>& tris = tris_;
    if (affines.empty()) return;

    // Bands of rows, each rasterized (index + 1 per pixel, later triangles win ties) and then
    // warped while its part of triIndex_ is still in cache.
    FrameBuffer::reuseAs(triIndex_, box.size(), frameSize, CV_32SC1);
    FrameBuffer::reuseAs(out.uv, box.size(), frameSize, CV_32FC2);
    FrameBuffer::reuseAs(out.coverage, box.size(), frameSize, CV_8UC1);
    const KeySampler sampler{keyMap.uv.data,          keyMap.coverage.data, keyMap.uv.step[0],
                             keyMap.coverage.step[0], keyMap.uv.cols,       keyMap.uv.rows};
    std::vector<int>& firstId = firstId_;
    firstId.assign(box.height, 0);
    const int bands = (box.height + kBandRows - 1) / kBandRows;
    ParallelRows::forEach(bands, ParallelRows::chunks(bands, box.area()), [&](int band, int) {
      const int b0 = band * kBandRows, b1 = std::min(b0 + kBandRows, box.height);
      triIndex_.rowRange(b0, b1).setTo(0);
      for (size_t t = 0; t < tris.size(); ++t)
        if (tris[t].ymax + 0.5f >= b0 && tris[t].ymin - 0.5f <= b1 - 1)
          TriangleRaster::fill(triIndex_, tris[t].p, static_cast<int>(t + 1), b0, b1);
      for (int r = b0; r < b1; ++r) {
        const int* idx = triIndex_[r];
        int first = 0;
        for (int x = 0; x < box.width && !first; ++x) first = idx[x];
        firstId[r] = first;
        if (first)
          warpRow(sampler, affines, idx, first, false, box.tl() + cv::Point(0, r), box.width,
                  out.uv[r][0].val, out.coverage[r]);
      }
    });
    // Rows crossing no triangle (the grown margin) extrapolate with the nearest row's triangles.
    for (int r = 0; r < box.height; ++r) {
      if (firstId[r]) continue;
      int src = -1;
      for (int d = 1; src < 0 && d < box.height; ++d) {
        if (r - d >= 0 && firstId[r - d])
          src = r - d;
        else if (r + d < box.height && firstId[r + d])
          src = r + d;
      }
      warpRow(sampler, affines, triIndex_[src], firstId[src], true, box.tl() + cv::Point(0, r),
              box.width, out.uv[r][0].val, out.coverage[r]);
    }
    out.box = box;
  } catch (const cv::Exception&) {
    out.box = cv::Rect();  // the frame path must not throw; an empty map draws nothing
  }
}

}  // namespace retexture
