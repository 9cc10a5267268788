// SPDX-License-Identifier: GPL-3.0-or-later
// Trimap: boundary edges by counting, mirrors by reflection, labels by convex-polygon fills.
#include "visibility/trimap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace retexture {
namespace {

using Polygon = std::array<cv::Point2f, 3>;

cv::Point2f reflect(cv::Point2f c, cv::Point2f a, cv::Point2f b) {
  const cv::Point2f d = b - a;
  const float len2 = d.dot(d);
  const float t = (c - a).dot(d) / len2;
  const cv::Point2f foot = a + t * d;
  return 2.f * foot - c;
}

float cross(cv::Point2f a, cv::Point2f b) {
  return a.x * b.y - a.y * b.x;
}

// Fills a triangle with 8 bits of sub-pixel precision; cell centres are integer coordinates
// after the frame -> cell map q = (p - origin) / scale.
void fill(cv::Mat1b& labels, const Polygon& p, cv::Point2f origin, float scale, uint8_t value) {
  constexpr int kShift = 8;
  cv::Point q[3];
  for (int k = 0; k < 3; ++k) {
    const cv::Point2f r = (p[k] - origin) * (static_cast<float>(1 << kShift) / scale);
    q[k] = cv::Point(cvRound(r.x), cvRound(r.y));
  }
  cv::fillConvexPoly(labels, q, 3, cv::Scalar(value), cv::LINE_8, kShift);
}

}  // namespace

Status Trimap::build(const std::vector<cv::Point2f>& positions,
                     const std::vector<cv::Vec3i>& triangles, cv::Size frameSize,
                     const TrimapOptions& options) {
  const cv::Rect previousBox =
      box.size() == cv::Size() || scale != options.scale ? cv::Rect() : box;
  box = cv::Rect();
  labels.release();
  unknown.clear();
  unknownPixels = 0;
  scale = options.scale;
  boundaryTriangles = 0;
  vertexTriangles = 0;
  if (triangles.empty() || positions.empty()) return Status::error("trimap: the mesh is empty");
  if (scale != 1 && scale != 2 && scale != 4)
    return Status::error("trimap: scale must be 1, 2 or 4");
  try {
    // Boundary edges (the edge keys that occur once) depend on the triangles only: the tracked
    // mesh keeps them from frame to frame, so they are found again only when the triangles change.
    if (triangles != topology_) {
      struct Edge {
        int64_t key;
        int triangle, k;
      };
      std::vector<Edge> edges;
      edges.reserve(triangles.size() * 3);
      for (size_t t = 0; t < triangles.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
          const int a = triangles[t][k], b = triangles[t][(k + 1) % 3];
          const int64_t key =
              (static_cast<int64_t>(std::min(a, b)) << 32) | static_cast<uint32_t>(std::max(a, b));
          edges.push_back({key, static_cast<int>(t), k});
        }
      }
      std::sort(edges.begin(), edges.end(),
                [](const Edge& l, const Edge& r) { return l.key < r.key; });
      boundaryEdges_.clear();
      for (size_t i = 0; i < edges.size(); ++i) {
        const bool shared = (i > 0 && edges[i - 1].key == edges[i].key) ||
                            (i + 1 < edges.size() && edges[i + 1].key == edges[i].key);
        if (!shared) boundaryEdges_.emplace_back(edges[i].triangle, edges[i].k);
      }
      topology_ = triangles;
    }

    std::vector<uint8_t> isBoundary(triangles.size(), 0);
    std::vector<Polygon> band;
    std::vector<std::pair<int, int>> outline;  // boundary edges, interior on the left

    // Per node: the mirror apex of its one outgoing and one incoming boundary edge (walking with
    // the interior on the left), for the corner wedges; counts > 1 mean a pinched outline.
    const size_t n = positions.size();
    std::vector<int> outCount(n, 0), inCount(n, 0), outTo(n, -1), inFrom(n, -1);
    std::vector<cv::Point2f> outMirror(n), inMirror(n);
    for (const cv::Vec2i& edge : boundaryEdges_) {
      const cv::Vec3i& tri = triangles[edge[0]];
      const int k = edge[1];

      int a = tri[k], b = tri[(k + 1) % 3];
      const int c = tri[(k + 2) % 3];
      const cv::Point2f pa = positions[a], pb = positions[b], pc = positions[c];
      if (cross(pb - pa, pc - pa) < 0.f) std::swap(a, b);  // a -> b keeps the interior on the left
      const cv::Point2f d = positions[b] - positions[a];
      isBoundary[edge[0]] = 1;

      if (d.dot(d) < 1e-6f) continue;
      const cv::Point2f m = reflect(pc, positions[a], positions[b]);
      band.push_back({positions[a], positions[b], m});
      outline.emplace_back(a, b);
      ++outCount[a], outTo[a] = b, outMirror[a] = m;
      ++inCount[b], inFrom[b] = a, inMirror[b] = m;
    }
    if (options.vertexTriangles) {
      for (size_t t = 0; t < triangles.size(); ++t) {
        if (isBoundary[t]) continue;
        const cv::Vec3i& tri = triangles[t];
        for (int k = 0; k < 3; ++k) {
          if (outCount[tri[k]] || inCount[tri[k]]) isBoundary[t] = 2;
        }
        vertexTriangles += isBoundary[t] == 2;
      }
    }
    if (options.fillCorners) {
      for (size_t v = 0; v < n; ++v) {
        if (outCount[v] != 1 || inCount[v] != 1) continue;
        const cv::Point2f u = positions[inFrom[v]], p = positions[v], w = positions[outTo[v]];
        if (cross(p - u, w - p) > 0.f) band.push_back({p, inMirror[v], outMirror[v]});
      }
    }

    cv::Rect2f bounds;
    bool first = true;
    auto extend = [&](cv::Point2f p) {
      if (first) {
        bounds = cv::Rect2f(p, p);
        first = false;
        return;
      }
      const float x0 = std::min(bounds.x, p.x), y0 = std::min(bounds.y, p.y);
      const float x1 = std::max(bounds.x + bounds.width, p.x);
      const float y1 = std::max(bounds.y + bounds.height, p.y);
      bounds = cv::Rect2f(x0, y0, x1 - x0, y1 - y0);
    };
    for (const cv::Vec3i& t : triangles) {
      for (int k = 0; k < 3; ++k) extend(positions[t[k]]);
    }
    for (const Polygon& p : band) extend(p[2]);
    const int m =
        std::max(options.margin, 0) + static_cast<int>(std::ceil(std::max(options.minDepth, 0.f)));

    const cv::Point tl(static_cast<int>(std::floor(bounds.x)) - m,
                       static_cast<int>(std::floor(bounds.y)) - m);
    const cv::Point br(static_cast<int>(std::ceil(bounds.x + bounds.width)) + m + 1,
                       static_cast<int>(std::ceil(bounds.y + bounds.height)) + m + 1);
    const cv::Rect frameRect(cv::Point(), frameSize);
    box = cv::Rect(tl, br) & frameRect;
    if (box.empty()) return Status::error("trimap: the mesh lies outside the frame");
    const int slack = std::max(options.boxSlack, 0);
    if (slack > 0) {
      // Keep last frame's box (and so its cells) while it holds this one without too much room.
      const bool keep = !previousBox.empty() && (box & previousBox) == box &&
                        previousBox.width - box.width <= 4 * slack &&
                        previousBox.height - box.height <= 4 * slack;
      box = keep ? previousBox
                 : cv::Rect(box.x - slack, box.y - slack, box.width + 2 * slack,
                            box.height + 2 * slack) &
                       frameRect;
    }

    labels = cv::Mat1b::zeros((box.height + scale - 1) / scale, (box.width + scale - 1) / scale);
    // Cell (0, 0)'s centre is frame point box.tl() + (scale - 1) / 2.
    const cv::Point2f origin = cv::Point2f(box.tl()) + cv::Point2f(0.5f, 0.5f) * float(scale - 1);
    const float s = static_cast<float>(scale);
    for (size_t t = 0; t < triangles.size(); ++t) {
      if (isBoundary[t]) {
        boundaryTriangles += isBoundary[t] == 1;
        continue;
      }
      const cv::Vec3i& tri = triangles[t];
      fill(labels, {positions[tri[0]], positions[tri[1]], positions[tri[2]]}, origin, s,
           kForeground);
    }
    for (size_t t = 0; t < triangles.size(); ++t) {
      if (!isBoundary[t]) continue;
      const cv::Vec3i& tri = triangles[t];
      fill(labels, {positions[tri[0]], positions[tri[1]], positions[tri[2]]}, origin, s, kUnknown);
    }
    for (const Polygon& p : band) fill(labels, p, origin, s, kUnknown);
    if (options.minDepth > 0.f) {
      // Every cell within minDepth of the outline: a thick line per boundary edge, round caps.
      constexpr int kShift = 8;
      const int thickness = std::max(1, cvRound(2.f * options.minDepth / s));
      auto at = [&](int node) {
        const cv::Point2f r = (positions[node] - origin) * (static_cast<float>(1 << kShift) / s);
        return cv::Point(cvRound(r.x), cvRound(r.y));
      };
      for (const auto& [a, b] : outline)
        cv::line(labels, at(a), at(b), cv::Scalar(kUnknown), thickness, cv::LINE_8, kShift);
    }

    for (int y = 0; y < labels.rows; ++y) {
      const uint8_t* row = labels[y];
      for (int x = 0; x < labels.cols; ++x) {
        if (row[x] == kUnknown) unknown.emplace_back(x, y);
      }
    }
    unknownPixels = static_cast<int>(unknown.size());
    return Status::success();
  } catch (const std::exception& e) {  // cv::Exception or bad_alloc
    box = cv::Rect();
    labels.release();
    unknown.clear();
    unknownPixels = 0;
    return Status::error(std::string("trimap: ") + e.what());
  }
}

}  // namespace retexture
