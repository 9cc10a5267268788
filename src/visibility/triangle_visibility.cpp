// SPDX-License-Identifier: GPL-3.0-or-later
// TriangleVisibility: which triangles of the tracked mesh the visibility cut shows, with
// hysteresis.
#include "visibility/triangle_visibility.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <utility>

#include "mesh/mesh.hpp"
#include "render/parallel_rows.hpp"

namespace retexture {

void TriangleVisibility::reset(const std::vector<cv::Vec3i>& triangles) {
  state_.assign(triangles.size(), kFresh);
  drawn_ = triangles;
  hiddenNodes_.clear();
  hiddenNodeCount_ = 0;
}

void TriangleVisibility::remap(const std::vector<cv::Vec3i>& before,
                               const std::vector<cv::Vec3i>& after,
                               const std::vector<int>& source) {
  // A triangle the edit kept (same three nodes) keeps its state; the rest are judged afresh.
  auto key = [](int a, int b, int c) {
    if (a > b) std::swap(a, b);
    if (b > c) std::swap(b, c);
    if (a > b) std::swap(a, b);
    return (uint64_t(uint32_t(a)) << 42) ^ (uint64_t(uint32_t(b)) << 21) ^ uint64_t(uint32_t(c));
  };
  std::unordered_map<uint64_t, uint8_t> old;
  old.reserve(before.size());
  for (size_t t = 0; t < before.size() && t < state_.size(); ++t)
    old.emplace(key(before[t][0], before[t][1], before[t][2]), state_[t]);
  state_.assign(after.size(), kFresh);
  drawn_ = after;
  const int n = static_cast<int>(source.size());
  for (size_t t = 0; t < after.size(); ++t) {
    const cv::Vec3i& tri = after[t];
    if (tri[0] >= n || tri[1] >= n || tri[2] >= n) continue;
    const int a = source[tri[0]], b = source[tri[1]], c = source[tri[2]];
    if (a < 0 || b < 0 || c < 0) continue;
    const auto found = old.find(key(a, b, c));
    if (found != old.end()) state_[t] = found->second;
  }
}

double TriangleVisibility::coverage(const cv::Mat1b& region, cv::Point origin, cv::Point2f a,
                                    cv::Point2f b, cv::Point2f c) {
  const double area2 = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (!(std::abs(area2) > 1e-6)) return 0.0;
  const float s = area2 > 0 ? 1.f : -1.f;
  const int x0 = static_cast<int>(std::ceil(std::min({a.x, b.x, c.x})));
  const int x1 = static_cast<int>(std::floor(std::max({a.x, b.x, c.x})));
  const int y0 = static_cast<int>(std::ceil(std::min({a.y, b.y, c.y})));
  const int y1 = static_cast<int>(std::floor(std::max({a.y, b.y, c.y})));
  // Edge functions at pixel centres (integers); >= 0 on all three = inside.
  auto edge = [s](cv::Point2f p, cv::Point2f q, float x, float y) {
    return s * ((q.x - p.x) * (y - p.y) - (q.y - p.y) * (x - p.x));
  };
  int inside = 0, covered = 0;
  for (int y = y0; y <= y1; ++y) {
    const int ry = y - origin.y;
    const bool rowIn = ry >= 0 && ry < region.rows;
    const uint8_t* row = rowIn ? region[ry] : nullptr;
    for (int x = x0; x <= x1; ++x) {
      const float fx = static_cast<float>(x), fy = static_cast<float>(y);
      if (edge(a, b, fx, fy) < 0 || edge(b, c, fx, fy) < 0 || edge(c, a, fx, fy) < 0) continue;
      ++inside;
      const int rx = x - origin.x;
      covered += rowIn && rx >= 0 && rx < region.cols && row[rx] != 0;
    }
  }
  // A sliver with no pixel centre inside: judge it by the pixel under its centroid.
  if (inside == 0) {
    const int rx = static_cast<int>(std::lround((a.x + b.x + c.x) / 3)) - origin.x;
    const int ry = static_cast<int>(std::lround((a.y + b.y + c.y) / 3)) - origin.y;
    return rx >= 0 && ry >= 0 && rx < region.cols && ry < region.rows && region(ry, rx) ? 1.0 : 0.0;
  }
  return static_cast<double>(covered) / inside;
}

bool TriangleVisibility::outside(const cv::Mat1b& region, cv::Point origin, cv::Point2f p) {
  const int x = static_cast<int>(std::lround(p.x)) - origin.x;
  const int y = static_cast<int>(std::lround(p.y)) - origin.y;
  constexpr int r = 2;  // px: the outline's own wobble
  for (int dy = -r; dy <= r; dy += r)
    for (int dx = -r; dx <= r; dx += r) {
      const int u = x + dx, v = y + dy;
      if (u >= 0 && v >= 0 && u < region.cols && v < region.rows && region(v, u)) return false;
    }
  return true;
}

void TriangleVisibility::update(const cv::Mat1b& region, cv::Point origin,
                                const std::vector<cv::Point2f>& positions,
                                const std::vector<cv::Vec3i>& triangles,
                                const std::vector<double>& keyAreas) {
  if (state_.size() != triangles.size()) reset(triangles);
  drawn_.clear();
  hiddenNodes_.assign(positions.size(), 1);
  // Each triangle's coverage on its own (blocks of triangles spread over the threads, about the
  // region's pixels in all), then the hysteresis in order.
  covered_.resize(triangles.size());
  constexpr int kBlock = 64;
  const int blocks = static_cast<int>((triangles.size() + kBlock - 1) / kBlock);
  ParallelRows::forEach(blocks, ParallelRows::chunks(blocks, region.total()), [&](int b, int) {
    const size_t end = std::min(triangles.size(), static_cast<size_t>(b + 1) * kBlock);
    for (size_t t = static_cast<size_t>(b) * kBlock; t < end; ++t) {
      const cv::Vec3i& tri = triangles[t];
      const double area = Mesh::signedArea(positions, tri);
      const double key = t < keyAreas.size() ? keyAreas[t] : area;
      covered_[t] =
          area > options_.minAreaRatio * std::abs(key)
              ? coverage(region, origin, positions[tri[0]], positions[tri[1]], positions[tri[2]])
              : -1.0;
    }
  });
  for (size_t t = 0; t < triangles.size(); ++t) {
    const cv::Vec3i& tri = triangles[t];
    const double f = covered_[t];
    bool hide = f < 0.0;
    if (!hide) {
      const double limit = state_[t] == kFresh    ? 0.5 * (options_.hideBelow + options_.showAbove)
                           : state_[t] == kHidden ? options_.showAbove
                                                  : options_.hideBelow;
      hide = f < limit;
    }
    state_[t] = hide ? kHidden : kDrawn;
    if (hide) continue;
    drawn_.push_back(tri);
    for (int k = 0; k < 3; ++k) hiddenNodes_[tri[k]] = 0;
  }
  // A node of a drawn triangle that lies clearly outside the cut (the part of a triangle across a
  // silhouette or under an occluder's edge) sees no surface either: it cannot be tracked.
  for (size_t i = 0; i < positions.size(); ++i)
    if (!hiddenNodes_[i] && outside(region, origin, positions[i])) hiddenNodes_[i] = 1;
  hiddenNodeCount_ = static_cast<int>(std::count(hiddenNodes_.begin(), hiddenNodes_.end(), 1));
}

}  // namespace retexture
