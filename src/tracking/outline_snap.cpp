// SPDX-License-Identifier: GPL-3.0-or-later
// OutlineSnap: outline edges of the key mesh, edge profiles, and their search along the normal.
#include "tracking/outline_snap.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace retexture {

namespace {

// Bilinear luma at p, clamped to the image.
float sampleAt(const cv::Mat1b& luma, cv::Point2f p) {
  const float x = std::min(std::max(p.x, 0.f), static_cast<float>(luma.cols - 1));
  const float y = std::min(std::max(p.y, 0.f), static_cast<float>(luma.rows - 1));
  const int x0 = std::min(static_cast<int>(x), luma.cols - 2);
  const int y0 = std::min(static_cast<int>(y), luma.rows - 2);
  const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
  const uint8_t* a = luma[y0] + x0;
  const uint8_t* b = luma[y0 + 1] + x0;
  return (a[0] * (1.f - fx) + a[1] * fx) * (1.f - fy) + (b[0] * (1.f - fx) + b[1] * fx) * fy;
}

// Normalised cross-correlation of n values of a and b (-1 where either is flat).
float zncc(const float* a, const float* b, int n) {
  double ma = 0, mb = 0;
  for (int i = 0; i < n; ++i) ma += a[i], mb += b[i];
  ma /= n, mb /= n;
  double ab = 0, aa = 0, bb = 0;
  for (int i = 0; i < n; ++i) {
    const double da = a[i] - ma, db = b[i] - mb;
    ab += da * db, aa += da * da, bb += db * db;
  }
  return aa > 1e-6 && bb > 1e-6 ? static_cast<float>(ab / std::sqrt(aa * bb)) : -1.f;
}

}  // namespace

void OutlineSnap::setKey(const cv::Mat1b& keyLuma, const std::vector<cv::Point2f>& keyPositions,
                         const std::vector<cv::Vec3i>& triangles) {
  edges_.clear();
  nodes_.clear();
  meshSize_ = keyPositions.size();
  if (keyLuma.cols < 2 || keyLuma.rows < 2) return;
  // An outline edge belongs to one triangle only.
  std::map<std::pair<int, int>, std::pair<int, int>> uses;  // edge -> (count, opposite node)
  for (const cv::Vec3i& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      auto& u = uses[{std::min(a, b), std::max(a, b)}];
      ++u.first, u.second = t[(k + 2) % 3];
    }
  std::map<int, int> nodeOf;  // mesh node -> index into nodes_
  for (const auto& [edge, use] : uses) {
    if (use.first != 1) continue;
    // Oriented once, with the key triangle on the left of a -> b, so that the normal stays
    // outward when tracking folds that triangle over the outline.
    int a = edge.first, b = edge.second;
    const cv::Point2f d = keyPositions[b] - keyPositions[a];
    const cv::Point2f o = keyPositions[use.second] - keyPositions[a];
    if (d.x * o.y - d.y * o.x < 0.f) std::swap(a, b);
    edges_.push_back({a, b});
    for (const int v : {edge.first, edge.second}) {
      auto it = nodeOf.find(v);
      if (it == nodeOf.end()) {
        it = nodeOf.emplace(v, static_cast<int>(nodes_.size())).first;
        nodes_.push_back({v, {}, -1, -1, {}});
      }
      nodes_[it->second].edges.push_back(static_cast<int>(edges_.size()) - 1);
    }
  }
  // Key profiles; nodes on a weak edge are dropped.
  std::vector<Node> kept;
  std::map<int, int> keptOf;
  const int reach = options_.reach;
  for (Node& n : nodes_) {
    const cv::Point2f normal = normalAt(n, keyPositions);
    if (normal == cv::Point2f()) continue;
    profileAt(keyLuma, keyPositions[n.index], normal, reach, n.profile);
    double inside = 0, outside = 0;
    for (int k = 1; k <= reach; ++k)
      inside += n.profile[reach - k], outside += n.profile[reach + k];
    if (std::abs(outside - inside) / reach < options_.minContrast) continue;
    keptOf[n.index] = static_cast<int>(kept.size());
    kept.push_back(std::move(n));
  }
  // Neighbours along the outline: the other ends of a node's outline edges, if kept.
  for (Node& n : kept)
    for (const int e : n.edges) {
      const int other = edges_[e].a == n.index ? edges_[e].b : edges_[e].a;
      const auto it = keptOf.find(other);
      if (it == keptOf.end()) continue;
      (n.prev < 0 ? n.prev : n.next) = it->second;
    }
  nodes_ = std::move(kept);
}

cv::Point2f OutlineSnap::normalAt(const Node& n, const std::vector<cv::Point2f>& positions) const {
  // The sum of the node's outline edges' normals, each pointing away from its key triangle.
  cv::Point2f sum(0.f, 0.f);
  for (const int e : n.edges) {
    const Edge& edge = edges_[e];
    const cv::Point2f d = positions[edge.b] - positions[edge.a];
    const cv::Point2f normal(d.y, -d.x);
    const float len = std::sqrt(normal.dot(normal));
    if (len > 1e-3f) sum += normal * (1.f / len);
  }
  const float len = std::sqrt(sum.dot(sum));
  return len > 1e-3f ? sum * (1.f / len) : cv::Point2f();
}

void OutlineSnap::profileAt(const cv::Mat1b& luma, cv::Point2f p, cv::Point2f normal, int half,
                            std::vector<float>& out) const {
  const cv::Point2f tangent(-normal.y, normal.x);
  out.resize(2 * half + 1);
  for (int k = -half; k <= half; ++k) {
    const cv::Point2f q = p + normal * static_cast<float>(k);
    out[k + half] =
        (sampleAt(luma, q - tangent) + sampleAt(luma, q) + sampleAt(luma, q + tangent)) / 3.f;
  }
}

bool OutlineSnap::bestShift(const Node& n, float& shift) {
  const int s = options_.search, len = 2 * options_.reach + 1;
  scores_.assign(2 * s + 1, 0.f);  // the zero shift is the candidate until it is scored
  std::vector<float>& score = scores_;
  int best = 0;
  for (int d = -s; d <= s; ++d) {
    score[d + s] = zncc(n.profile.data(), current_.data() + d + s, len);
    if (score[d + s] > score[best + s]) best = d;
  }
  if (!(score[best + s] >= options_.minMatch)) return false;
  shift = static_cast<float>(best);
  if (best > -s && best < s) {  // a parabola through the three scores around the best
    const float l = score[best + s - 1], c = score[best + s], r = score[best + s + 1];
    const float den = l - 2.f * c + r;
    if (den < 0.f) shift += std::min(std::max(0.5f * (l - r) / den, -0.5f), 0.5f);
  }
  return true;
}

int OutlineSnap::refine(const cv::Mat1b& luma, std::vector<cv::Point2f>& positions) {
  if (nodes_.empty() || positions.size() != meshSize_ || luma.cols < 2 || luma.rows < 2) return 0;
  const size_t n = nodes_.size();
  probes_.assign(n, Probe{});
  for (size_t i = 0; i < n; ++i) {
    Probe& p = probes_[i];
    p.normal = normalAt(nodes_[i], positions);
    if (p.normal == cv::Point2f()) continue;
    profileAt(luma, positions[nodes_[i].index], p.normal, options_.reach + options_.search,
              current_);
    p.found = bestShift(nodes_[i], p.shift);
  }
  // The median of a node's shift and its found neighbours' along the outline (the shifts and
  // normals are all measured before any node moves).
  int moved = 0;
  for (size_t i = 0; i < n; ++i) {
    const Probe& p = probes_[i];
    if (!p.found) continue;
    float v[3] = {p.shift, 0.f, 0.f};
    int count = 1;
    for (const int j : {nodes_[i].prev, nodes_[i].next})
      if (j >= 0 && probes_[j].found) v[count++] = probes_[j].shift;
    std::sort(v, v + count);
    const float s = count == 2 ? 0.5f * (v[0] + v[1]) : v[count / 2];
    if (s == 0.f) continue;
    positions[nodes_[i].index] += p.normal * (static_cast<float>(options_.rate) * s);
    ++moved;
  }
  return moved;
}

}  // namespace retexture
