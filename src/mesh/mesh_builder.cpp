// SPDX-License-Identifier: GPL-3.0-or-later
// MeshBuilder: outline, Canny and fill nodes, Delaunay-triangulated inside the region.
#include "mesh/mesh_builder.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <unordered_map>
#include <unordered_set>

namespace retexture {
namespace {

// Uniform-grid bucket of points, for "is any node closer than r" queries.
class SpatialHash {
 public:
  SpatialHash(cv::Size size, int cell)
      : cell_(std::max(cell, 1)),
        cols_(size.width / cell_ + 1),
        rows_(size.height / cell_ + 1),
        cells_(static_cast<size_t>(cols_) * rows_) {}

  void insert(cv::Point p) {
    cells_[static_cast<size_t>(p.y / cell_) * cols_ + p.x / cell_].push_back(p);
  }

  bool anyWithin(cv::Point p, double radius) const {
    const int reach = static_cast<int>(std::ceil(radius / cell_));
    const int cx = p.x / cell_, cy = p.y / cell_;
    const double r2 = radius * radius;
    for (int y = std::max(cy - reach, 0); y <= std::min(cy + reach, rows_ - 1); ++y) {
      for (int x = std::max(cx - reach, 0); x <= std::min(cx + reach, cols_ - 1); ++x) {
        for (const cv::Point& q : cells_[static_cast<size_t>(y) * cols_ + x]) {
          const double dx = q.x - p.x, dy = q.y - p.y;
          if (dx * dx + dy * dy < r2) return true;
        }
      }
    }
    return false;
  }

 private:
  int cell_, cols_, rows_;
  std::vector<std::vector<cv::Point>> cells_;
};

// Nodes at integer pixel centres of the (padded) crop; at most one node per pixel. Outline
// nodes remember their index along the outline, so it can be walked in order.
struct Nodes {
  Nodes(cv::Size size, int cell) : hash(size, cell) {}
  bool add(cv::Point p, int outlineIndex = -1) {
    if (!lookup.emplace(key(p), static_cast<int>(points.size())).second) return false;
    points.push_back(p);
    along.push_back(outlineIndex);
    hash.insert(p);
    return true;
  }
  bool onOutline(int node) const { return along[node] >= 0; }
  int find(cv::Point p) const {
    const auto it = lookup.find(key(p));
    return it == lookup.end() ? -1 : it->second;
  }
  static int64_t key(cv::Point p) {
    return (static_cast<int64_t>(p.y) << 32) | static_cast<uint32_t>(p.x);
  }
  std::vector<cv::Point> points;
  std::vector<int> along;                   // index into Outline::points, -1 for interior nodes
  std::unordered_map<int64_t, int> lookup;  // pixel -> node; sparse, nodes are few
  SpatialHash hash;
};

int64_t cross(cv::Point o, cv::Point a, cv::Point b) {
  return static_cast<int64_t>(a.x - o.x) * (b.y - o.y) -
         static_cast<int64_t>(a.y - o.y) * (b.x - o.x);
}

// Calls f(x, y) for every pixel centre inside the counter-clockwise triangle abc, with a
// half-open tie rule (a centre on a shared edge or vertex belongs to exactly one triangle).
template <typename F>
void rasterize(cv::Point a, cv::Point b, cv::Point c, cv::Size size, F&& f) {
  const int x0 = std::max(std::min({a.x, b.x, c.x}), 0);
  const int x1 = std::min(std::max({a.x, b.x, c.x}), size.width - 1);
  const int y0 = std::max(std::min({a.y, b.y, c.y}), 0);
  const int y1 = std::min(std::max({a.y, b.y, c.y}), size.height - 1);
  if (x0 > x1 || y0 > y1) return;
  const cv::Point v[3] = {a, b, c};
  int64_t row[3], stepX[3], stepY[3];
  for (int k = 0; k < 3; ++k) {
    const cv::Point p = v[k], q = v[(k + 1) % 3];
    const int dx = q.x - p.x, dy = q.y - p.y;
    // Ties go to the triangle on the side of a fixed direction (-1, -eps): "top-left" style.
    const int bias = (dy > 0 || (dy == 0 && dx < 0)) ? 0 : -1;
    row[k] = cross(p, q, {x0, y0}) + bias;
    stepX[k] = -dy;
    stepY[k] = dx;
  }
  for (int y = y0; y <= y1; ++y) {
    int64_t e0 = row[0], e1 = row[1], e2 = row[2];
    for (int x = x0; x <= x1; ++x) {
      if ((e0 | e1 | e2) >= 0) f(x, y);
      e0 += stepX[0];
      e1 += stepX[1];
      e2 += stepX[2];
    }
    for (int k = 0; k < 3; ++k) row[k] += stepY[k];
  }
}

// The region's outline: every part's outer contour followed by the contours of its holes, end to
// end, the largest part first.
struct Outline {
  std::vector<cv::Point> points;
  std::vector<int> start = {0};  // loop k is points[start[k], start[k + 1])
  int parts = 0;

  int loops() const { return static_cast<int>(start.size()) - 1; }
  int loopOf(int i) const {
    return static_cast<int>(std::upper_bound(start.begin(), start.end(), i) - start.begin()) - 1;
  }
};

// Every part of the region gets its loops (the caller has dropped the specks: see RegionMask);
// a part whose outer contour has fewer than 3 pixels cannot hold a triangle and is left out.
Outline findOutline(const cv::Mat1b& mask) {
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  cv::findContours(mask, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  std::vector<int> outers;
  for (int i = 0; i < static_cast<int>(contours.size()); ++i)
    if (hierarchy[i][3] < 0 && contours[i].size() >= 3) outers.push_back(i);
  std::stable_sort(outers.begin(), outers.end(),
                   [&](int a, int b) { return contours[a].size() > contours[b].size(); });
  Outline outline;
  auto append = [&](int i) {
    outline.points.insert(outline.points.end(), contours[i].begin(), contours[i].end());
    outline.start.push_back(static_cast<int>(outline.points.size()));
  };
  for (int outer : outers) {
    append(outer);
    for (int hole = hierarchy[outer][2]; hole >= 0; hole = hierarchy[hole][0]) append(hole);
    ++outline.parts;
  }
  return outline;
}

// Outline nodes: Douglas-Peucker vertices (keep corners, within 1 px of the outline) plus
// evenly spaced samples between them, about `spacing` px of arc length apart.
void addLoopNodes(const std::vector<cv::Point>& contour, int base, int spacing, Nodes& nodes) {
  const size_t n = contour.size();
  std::vector<cv::Point> corners;
  cv::approxPolyDP(contour, corners, 1.0, true);
  auto key = [](cv::Point p) {
    return (static_cast<int64_t>(p.y) << 32) | static_cast<uint32_t>(p.x);
  };
  std::unordered_set<int64_t> pending;
  for (const cv::Point& p : corners) pending.insert(key(p));
  std::vector<size_t> anchors;
  for (size_t i = 0; i < n; ++i) {
    if (pending.erase(key(contour[i]))) anchors.push_back(i);
  }
  if (anchors.empty()) anchors.push_back(0);

  std::vector<double> arc(n + 1, 0.0);  // arc length from contour[0]; arc[n] closes the loop
  for (size_t i = 0; i < n; ++i) {
    const cv::Point d = contour[(i + 1) % n] - contour[i];
    arc[i + 1] = arc[i] + std::sqrt(static_cast<double>(d.x * d.x + d.y * d.y));
  }
  auto at = [&](size_t m) { return m <= n ? arc[m] : arc[n] + arc[m - n]; };  // m < 2n
  for (size_t j = 0; j < anchors.size(); ++j) {
    const size_t from = anchors[j];
    const size_t to = j + 1 < anchors.size() ? anchors[j + 1] : anchors[0] + n;
    const double start = arc[from];
    const double length = at(to) - start;
    nodes.add(contour[from], base + static_cast<int>(from));
    const int pieces = std::max(1, static_cast<int>(std::lround(length / spacing)));
    size_t i = from;
    for (int k = 1; k < pieces; ++k) {
      const double target = start + length * k / pieces;
      while (i + 1 < to && at(i + 1) <= target) ++i;
      const size_t pick = (i + 1 < to && at(i + 1) - target < target - at(i)) ? i + 1 : i;
      nodes.add(contour[pick % n], base + static_cast<int>(pick % n));
    }
  }
}

// |gx| + |gy| of the 3x3 Sobel at an interior pixel (only needed at a few edge pixels).
int sobelMagnitude(const cv::Mat1b& luma, int x, int y) {
  const uint8_t *up = luma[y - 1] + x, *mid = luma[y] + x, *down = luma[y + 1] + x;
  const int gx = (up[1] + 2 * mid[1] + down[1]) - (up[-1] + 2 * mid[-1] + down[-1]);
  const int gy = (down[-1] + 2 * down[0] + down[1]) - (up[-1] + 2 * up[0] + up[1]);
  return std::abs(gx) + std::abs(gy);
}

// Canny nodes: edge pixels at least spacing/2 inside the outline, strongest gradient first,
// each at least spacing/2 from every node taken before it, and at most `budget` of them: on busy
// content edges are everywhere, and four times the fill density would cost four times the
// tracking without following the surface any better.
void addCannyNodes(const cv::Mat1b& luma, const cv::Mat1f& dist, const MeshOptions& options,
                   int budget, Nodes& nodes) {
  cv::Mat1b edges;
  cv::Canny(luma, edges, options.cannyLow, options.cannyHigh);
  const float inset = options.spacing * 0.5f;
  // Counting sort by |gx| + |gy| (at most 2040 for a 3x3 Sobel on 8 bits), strongest first.
  constexpr int kLevels = 2048;
  std::vector<std::pair<int, int>> candidates;  // (level, pixel offset)
  std::vector<int> count(kLevels + 1, 0);
  for (int y = 0; y < edges.rows; ++y) {
    const uint8_t* edge = edges[y];
    const float* depth = dist[y];
    for (int x = 0; x < edges.cols; ++x) {
      if (!edge[x] || depth[x] < inset) continue;  // inset > 0: (x, y) is off the crop's border
      const int level = kLevels - 1 - std::min(sobelMagnitude(luma, x, y), kLevels - 1);
      candidates.emplace_back(level, y * edges.cols + x);
      ++count[level + 1];
    }
  }
  for (int level = 0; level < kLevels; ++level) count[level + 1] += count[level];
  std::vector<int> order(candidates.size());
  for (const auto& [level, pixel] : candidates) order[count[level]++] = pixel;
  int added = 0;
  for (int pixel : order) {
    if (added >= budget) break;
    const cv::Point p(pixel % edges.cols, pixel / edges.cols);
    if (!nodes.hash.anyWithin(p, inset)) {
      nodes.add(p);
      ++added;
    }
  }
}

// Fill nodes: lattice points (multiples of spacing in frame coordinates) inside the region where
// no node is near, so textureless parts still get triangles of about the spacing.
void addFillNodes(const cv::Mat1f& dist, cv::Point offset, int spacing, Nodes& nodes) {
  const float inset = spacing * 0.5f;
  const double radius = spacing * 0.75;
  auto firstLattice = [&](int o) { return ((o + spacing - 1) / spacing) * spacing - o; };
  for (int y = firstLattice(offset.y); y < dist.rows; y += spacing) {
    for (int x = firstLattice(offset.x); x < dist.cols; x += spacing) {
      if (dist(y, x) >= inset && !nodes.hash.anyWithin({x, y}, radius)) nodes.add({x, y});
    }
  }
}

// Incremental Delaunay triangulation of the nodes (cv::Subdiv2D), mapped back to node indices.
class Triangulation {
 public:
  explicit Triangulation(cv::Size size) : subdiv_(cv::Rect(0, 0, size.width, size.height)) {}

  // Inserts the nodes added since the last call.
  void update(const Nodes& nodes) {
    std::vector<cv::Point2f> fresh(nodes.points.begin() + inserted_, nodes.points.end());
    // Row order keeps Subdiv2D's point location walks short.
    std::sort(fresh.begin(), fresh.end(), [](const cv::Point2f& a, const cv::Point2f& b) {
      return a.y < b.y || (a.y == b.y && a.x < b.x);
    });
    if (!fresh.empty()) subdiv_.insert(fresh);
    inserted_ = nodes.points.size();
  }

  // Counter-clockwise, non-degenerate triangles over real nodes (the outer virtual ones dropped).
  std::vector<cv::Vec3i> triangles(const Nodes& nodes) {
    subdiv_.getTriangleList(list_);
    std::vector<cv::Vec3i> out;
    out.reserve(list_.size());
    for (const cv::Vec6f& t : list_) {
      cv::Vec3i tri;
      bool real = true;
      for (int k = 0; k < 3 && real; ++k) {
        const cv::Point v(cvRound(t[2 * k]), cvRound(t[2 * k + 1]));
        real = (tri[k] = nodes.find(v)) >= 0;
      }
      if (!real) continue;
      const int64_t twiceArea =
          cross(nodes.points[tri[0]], nodes.points[tri[1]], nodes.points[tri[2]]);
      if (twiceArea == 0) continue;  // integer positions: anything else is at least 0.5 px^2
      if (twiceArea < 0) std::swap(tri[1], tri[2]);
      out.push_back(tri);
    }
    return out;
  }

 private:
  cv::Subdiv2D subdiv_;
  size_t inserted_ = 0;
  std::vector<cv::Vec6f> list_;
};

int64_t edgeKey(int a, int b) {
  return (static_cast<int64_t>(std::min(a, b)) << 32) | static_cast<uint32_t>(std::max(a, b));
}

// Conforming Delaunay: an outline segment (consecutive outline nodes) that is not a triangle edge
// is split at its contour midpoint. Once all are edges, the triangles tile the outline polygon.
int splitMissingSegments(const std::vector<cv::Vec3i>& triangles, const Outline& outline,
                         Nodes& nodes) {
  std::unordered_set<int64_t> edges;
  edges.reserve(triangles.size() * 2);
  for (const cv::Vec3i& t : triangles) {
    for (int k = 0; k < 3; ++k) edges.insert(edgeKey(t[k], t[(k + 1) % 3]));
  }
  std::vector<std::pair<int, int>> order;  // (outline index, node)
  for (size_t i = 0; i < nodes.points.size(); ++i) {
    if (nodes.onOutline(static_cast<int>(i)))
      order.emplace_back(nodes.along[i], static_cast<int>(i));
  }
  std::sort(order.begin(), order.end());
  std::vector<int> splits;
  for (size_t first = 0; first < order.size();) {
    const int loop = outline.loopOf(order[first].first);
    const int begin = outline.start[loop], n = outline.start[loop + 1] - begin;
    size_t last = first;
    while (last + 1 < order.size() && order[last + 1].first < begin + n) ++last;
    for (size_t k = first; k <= last && last > first; ++k) {
      const auto& [from, a] = order[k];
      const auto& [next, b] = order[k < last ? k + 1 : first];
      const int to = k < last ? next : next + n;
      if (to - from >= 2 && !edges.count(edgeKey(a, b)))
        splits.push_back(begin + ((from - begin + to - begin) / 2) % n);
    }
    first = last + 1;
  }
  int added = 0;
  for (int c : splits) added += nodes.add(outline.points[c], c);
  return added;
}

// Triangles that lie inside the region: centroid in the mask and >= 90% of the pixel centres
// they own in the mask. Fills `covered` with the pixel centres the kept triangles own.
std::vector<cv::Vec3i> insideTriangles(const std::vector<cv::Vec3i>& triangles, const Nodes& nodes,
                                       const cv::Mat1b& mask, cv::Mat1b& covered) {
  std::vector<cv::Vec3i> kept;
  covered.setTo(0);
  for (const cv::Vec3i& tri : triangles) {
    const cv::Point a = nodes.points[tri[0]], b = nodes.points[tri[1]], c = nodes.points[tri[2]];
    // Runs of outline nodes bend slightly inwards and Delaunay bridges them with slivers that
    // own only outline pixels and make long edges: drop them.
    if (nodes.onOutline(tri[0]) && nodes.onOutline(tri[1]) && nodes.onOutline(tri[2])) {
      const double longest = std::max({cv::norm(a - b), cv::norm(b - c), cv::norm(c - a)});
      if (cross(a, b, c) < 1.5 * longest) continue;  // height under 1.5 px
    }
    const cv::Point centroid(cvRound((a.x + b.x + c.x) / 3.0), cvRound((a.y + b.y + c.y) / 3.0));
    if (!mask(centroid)) continue;
    int total = 0, inside = 0;
    rasterize(a, b, c, mask.size(), [&](int x, int y) {
      ++total;
      inside += mask(y, x) != 0;
    });
    if (inside * 10 < total * 9) continue;
    rasterize(a, b, c, mask.size(), [&](int x, int y) { covered(y, x) = 255; });
    kept.push_back(tri);
  }
  return kept;
}

// Region pixels that are not next to the outside (distance > 1.5) and that no triangle owns.
std::vector<cv::Point> uncovered(const cv::Mat1f& dist, const cv::Mat1b& covered) {
  std::vector<cv::Point> pixels;
  for (int y = 0; y < dist.rows; ++y) {
    const float* depth = dist[y];
    const uint8_t* owned = covered[y];
    for (int x = 0; x < dist.cols; ++x) {
      if (depth[x] > 1.5f && !owned[x]) pixels.emplace_back(x, y);
    }
  }
  return pixels;
}

// Index of the outline point closest to p.
int closestOutlinePoint(const Outline& outline, cv::Point p) {
  int best = 0;
  int64_t bestDistance = INT64_MAX;
  for (size_t i = 0; i < outline.points.size(); ++i) {
    const cv::Point d = outline.points[i] - p;
    const int64_t d2 = static_cast<int64_t>(d.x) * d.x + static_cast<int64_t>(d.y) * d.y;
    if (d2 < bestDistance) bestDistance = d2, best = static_cast<int>(i);
  }
  return best;
}

// Fallback after segment recovery, for region pixels well inside the outline that no kept
// triangle owns: a node at the closest outline pixel when p is near the outline, else at p,
// else (p is a vertex already) at the deepest free pixel beside p, to change the triangles there.
int addHoleNodes(std::vector<cv::Point> pixels, const cv::Mat1f& dist, const Outline& outline,
                 int spacing, Nodes& nodes) {
  std::sort(pixels.begin(), pixels.end(),
            [&](cv::Point a, cv::Point b) { return dist(a) > dist(b); });
  const double suppress = std::max(2.0, spacing * 0.25);
  SpatialHash handled(dist.size(), static_cast<int>(suppress));
  int added = 0;
  for (const cv::Point& p : pixels) {
    if (handled.anyWithin(p, suppress)) continue;
    handled.insert(p);
    if (dist(p) < spacing * 0.5f) {
      const int q = closestOutlinePoint(outline, p);
      if (!nodes.hash.anyWithin(outline.points[q], 1.5) && nodes.add(outline.points[q], q)) {
        ++added;
        continue;
      }
    }
    if (nodes.add(p)) {
      ++added;
      continue;
    }
    cv::Point beside = p;
    float depth = 0.f;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const cv::Point q = p + cv::Point(dx, dy);
        if (nodes.find(q) < 0 && dist(q) > depth) beside = q, depth = dist(q);
      }
    }
    added += beside != p && nodes.add(beside);
  }
  return added;
}

}  // namespace

Status MeshBuilder::build(const cv::Mat1b& luma, const cv::Mat1b& mask, Mesh& mesh) const {
  mesh = Mesh();
  const int spacing = options_.spacing;
  if (spacing < 2)
    return Status::error("mesh spacing must be at least 2 px, got " + std::to_string(spacing));
  if (mask.empty() || luma.size() != mask.size()) {
    return Status::error("mesh needs a luma and a mask of the same size, got " +
                         std::to_string(luma.cols) + "x" + std::to_string(luma.rows) + " and " +
                         std::to_string(mask.cols) + "x" + std::to_string(mask.rows));
  }
  try {
    const cv::Rect box = cv::boundingRect(mask);
    if (box.empty()) return Status::error("cannot build a mesh: the region is empty");
    // Work on the region's bounding box in a 1 px zero frame: the frame edge counts as outline.
    const cv::Point offset = box.tl() - cv::Point(1, 1);
    cv::Mat1b region, lumaCrop;
    cv::copyMakeBorder(mask(box) != 0, region, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
    cv::copyMakeBorder(luma(box), lumaCrop, 1, 1, 1, 1, cv::BORDER_REPLICATE);
    const Outline outline = findOutline(region);
    if (outline.parts == 0) return Status::error("cannot build a mesh: the region is too small");
    cv::Mat1f dist;
    cv::distanceTransform(region, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    Nodes nodes(region.size(), std::max(spacing / 2, 1));
    for (int loop = 0; loop < outline.loops(); ++loop) {
      const int begin = outline.start[loop];
      const std::vector<cv::Point> contour(outline.points.begin() + begin,
                                           outline.points.begin() + outline.start[loop + 1]);
      addLoopNodes(contour, begin, spacing, nodes);
    }
    // As many Canny nodes as the fill lattice would have nodes, at most.
    const int budget = std::max(1, cv::countNonZero(region) / (spacing * spacing));
    addCannyNodes(lumaCrop, dist, options_, budget, nodes);
    addFillNodes(dist, offset, spacing, nodes);

    Triangulation delaunay(region.size());
    cv::Mat1b covered(region.size());
    std::vector<cv::Vec3i> triangles;
    // Bounded refinement: recover the outline segments, then fill any remaining interior hole.
    for (int pass = 0; pass < 64; ++pass) {
      delaunay.update(nodes);
      const std::vector<cv::Vec3i> all = delaunay.triangles(nodes);
      if (splitMissingSegments(all, outline, nodes) > 0) continue;
      triangles = insideTriangles(all, nodes, region, covered);
      const std::vector<cv::Point> holes = uncovered(dist, covered);
      if (holes.empty() || addHoleNodes(holes, dist, outline, spacing, nodes) == 0) break;
      triangles.clear();
    }
    if (triangles.empty()) {
      delaunay.update(nodes);
      triangles = insideTriangles(delaunay.triangles(nodes), nodes, region, covered);
    }
    if (triangles.empty())
      return Status::error("cannot build a mesh: the region is too small or thin for any triangle");

    // Keep only used nodes, in their original order.
    std::vector<int> remap(nodes.points.size(), -1);
    for (const cv::Vec3i& t : triangles) {
      for (int k = 0; k < 3; ++k) remap[t[k]] = 0;
    }
    for (size_t i = 0; i < remap.size(); ++i) {
      if (remap[i] == 0) {
        const cv::Point p = nodes.points[i] + offset;
        remap[i] = mesh.addNode(cv::Point2f(p), nodes.onOutline(static_cast<int>(i)));
      }
    }
    mesh.triangles.reserve(triangles.size());
    for (const cv::Vec3i& t : triangles)
      mesh.triangles.emplace_back(remap[t[0]], remap[t[1]], remap[t[2]]);
    return Status::success();
  } catch (const cv::Exception& e) {
    mesh = Mesh();
    return Status::error(std::string("cannot build a mesh: ") + e.what());
  }
}

}  // namespace retexture
