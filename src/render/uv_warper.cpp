// SPDX-License-Identifier: GPL-3.0-or-later
// UvWarper: moves the key frame's UV map onto the current frame through the mesh's triangles.
#include "render/uv_warper.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

namespace retexture {

namespace {

constexpr int kSubpixelBits = 8;     // fillConvexPoly vertex precision
constexpr float kFarCoord = 1.0e6f;  // keeps far-off nodes inside fixed-point range
constexpr double kMinArea = 0.5;     // px^2; smaller or flipped current triangles are skipped

struct Affine {
  float a, b, c, d, e, f;  // key = (a x + b y + c, d x + e y + f)
};

bool finite(const cv::Point2f& p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

// The affine map taking current triangle (p0, p1, p2) onto key triangle (q0, q1, q2).
Affine affineBetween(const cv::Point2f* p, const cv::Point2f* q) {
  const double ux = p[1].x - p[0].x, uy = p[1].y - p[0].y, vx = p[2].x - p[0].x,
               vy = p[2].y - p[0].y;
  const double det = ux * vy - uy * vx;
  // Inverse of [u v] times [q1-q0 q2-q0].
  const double i00 = vy / det, i01 = -vx / det, i10 = -uy / det, i11 = ux / det;
  const double sx = q[1].x - q[0].x, sy = q[1].y - q[0].y, tx = q[2].x - q[0].x,
               ty = q[2].y - q[0].y;
  const double a = sx * i00 + tx * i10, b = sx * i01 + tx * i11;
  const double d = sy * i00 + ty * i10, e = sy * i01 + ty * i11;
  return {static_cast<float>(a),
          static_cast<float>(b),
          static_cast<float>(q[0].x - a * p[0].x - b * p[0].y),
          static_cast<float>(d),
          static_cast<float>(e),
          static_cast<float>(q[0].y - d * p[0].x - e * p[0].y)};
}

cv::Point toFixed(const cv::Point2f& p, cv::Point origin) {
  const float s = 1 << kSubpixelBits;
  auto fix = [&](float v, int o) {
    return static_cast<int>(std::lround(std::min(std::max(v - o, -kFarCoord), kFarCoord) * s));
  };
  return {fix(p.x, origin.x), fix(p.y, origin.y)};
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

}  // namespace

void UvWarper::warp(const UvMap& keyMapIn, const std::vector<cv::Point2f>& keyPositions,
                    const std::vector<cv::Point2f>& currentPositions,
                    const std::vector<cv::Vec3i>& triangles, cv::Size frameSize, UvMap& out) {
  const UvMap keyCopy = &keyMapIn == &out ? keyMapIn : UvMap();  // headers; out is rewritten
  const UvMap& keyMap = &keyMapIn == &out ? keyCopy : keyMapIn;
  const cv::Rect box = keyMap.empty() ? cv::Rect() : outputBox(currentPositions, frameSize);
  out.box = cv::Rect();
  if (box.empty() || keyMap.uv.size() != keyMap.box.size() ||
      keyMap.coverage.size() != keyMap.box.size())
    return;

  try {
    // Rasterize the usable current triangles; index + 1 per pixel, later triangles win ties.
    const int n = static_cast<int>(std::min(keyPositions.size(), currentPositions.size()));
    std::vector<Affine> affines;
    affines.reserve(triangles.size());
    triIndex_.create(box.size());
    triIndex_.setTo(0);
    for (const cv::Vec3i& t : triangles) {
      if (t[0] < 0 || t[1] < 0 || t[2] < 0 || t[0] >= n || t[1] >= n || t[2] >= n) continue;
      const cv::Point2f cur[3] = {currentPositions[t[0]], currentPositions[t[1]],
                                  currentPositions[t[2]]};
      const cv::Point2f key[3] = {keyPositions[t[0]], keyPositions[t[1]], keyPositions[t[2]]};
      if (!finite(cur[0]) || !finite(cur[1]) || !finite(cur[2])) continue;
      if (!finite(key[0]) || !finite(key[1]) || !finite(key[2])) continue;
      const double area = 0.5 * ((cur[1].x - cur[0].x) * static_cast<double>(cur[2].y - cur[0].y) -
                                 (cur[1].y - cur[0].y) * static_cast<double>(cur[2].x - cur[0].x));
      if (!(area > kMinArea)) continue;
      affines.push_back(affineBetween(cur, key));
      const cv::Point poly[3] = {toFixed(cur[0], box.tl()), toFixed(cur[1], box.tl()),
                                 toFixed(cur[2], box.tl())};
      cv::fillConvexPoly(triIndex_, poly, 3, cv::Scalar(static_cast<double>(affines.size())),
                         cv::LINE_8, kSubpixelBits);
    }
    if (affines.empty()) return;

    // Key-frame position of every box pixel. Pixels outside every triangle borrow the nearest
    // triangle of their row (or of the nearest row that has one) so that uv stays extrapolated;
    // they are marked negative and get coverage 0.
    keyPos_.create(box.size());
    std::vector<uint8_t> rowHas(box.height, 0);
    const float ox = static_cast<float>(keyMap.box.x), oy = static_cast<float>(keyMap.box.y);
    auto fillRow = [&](int r) {
      const int* idx = triIndex_[r];
      cv::Vec2f* kp = keyPos_[r];
      const float y = static_cast<float>(box.y + r);
      for (int x = 0; x < box.width; ++x) {
        const Affine& A = affines[std::abs(idx[x]) - 1];
        const float fx = static_cast<float>(box.x + x);
        kp[x] = cv::Vec2f(A.a * fx + A.b * y + A.c - ox, A.d * fx + A.e * y + A.f - oy);
      }
    };
    cv::parallel_for_(cv::Range(0, box.height), [&](const cv::Range& range) {
      for (int r = range.start; r < range.end; ++r) {
        int* idx = triIndex_[r];
        int first = 0;
        for (int x = 0; x < box.width && !first; ++x) first = idx[x];
        if (!first) continue;
        rowHas[r] = 1;
        for (int x = 0, last = -first; x < box.width; ++x) {
          if (idx[x] > 0)
            last = -idx[x];
          else
            idx[x] = last;
        }
        fillRow(r);
      }
    });
    for (int r = 0; r < box.height; ++r) {
      if (rowHas[r]) continue;
      int src = -1;
      for (int d = 1; src < 0 && d < box.height; ++d) {
        if (r - d >= 0 && rowHas[r - d])
          src = r - d;
        else if (r + d < box.height && rowHas[r + d])
          src = r + d;
      }
      const int* from = triIndex_[src];
      int* to = triIndex_[r];
      for (int x = 0; x < box.width; ++x) to[x] = -std::abs(from[x]);
      fillRow(r);
    }

    cv::remap(keyMap.uv, out.uv, keyPos_, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    cv::remap(keyMap.coverage, out.coverage, keyPos_, cv::noArray(), cv::INTER_LINEAR,
              cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::parallel_for_(cv::Range(0, box.height), [&](const cv::Range& range) {
      for (int r = range.start; r < range.end; ++r) {
        const int* idx = triIndex_[r];
        uint8_t* cov = out.coverage[r];
        for (int x = 0; x < box.width; ++x)
          if (idx[x] <= 0) cov[x] = 0;
      }
    });
    out.box = box;
  } catch (const cv::Exception&) {
    out.box = cv::Rect();  // the frame path must not throw; an empty map draws nothing
  }
}

}  // namespace retexture
