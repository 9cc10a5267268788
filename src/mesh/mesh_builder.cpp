// SPDX-License-Identifier: GPL-3.0-or-later
// MeshBuilder: outline samples, Canny nodes and fill nodes, Delaunay-triangulated inside the
// region.
#include "mesh/mesh_builder.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <unordered_set>

#include "region/region_mask.hpp"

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

// Nodes at integer pixel centres of the (padded) crop; at most one node per pixel.
struct Nodes {
  Nodes(cv::Size size, int cell) : index(size, -1), hash(size, cell) {}
  bool add(cv::Point p, bool onOutline) {
    if (index(p) >= 0) return false;
    index(p) = static_cast<int>(points.size());
    points.push_back(p);
    boundary.push_back(onOutline ? 1 : 0);
    hash.insert(p);
    return true;
  }
  std::vector<cv::Point> points;
  std::vector<uint8_t> boundary;
  cv::Mat1i index;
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

std::vector<cv::Point> outerContour(const cv::Mat1b& mask) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  size_t best = 0;
  for (size_t i = 1; i < contours.size(); ++i) {
    if (contours[i].size() > contours[best].size()) best = i;
  }
  return contours.empty() ? std::vector<cv::Point>() : contours[best];
}

// Outline nodes: Douglas-Peucker vertices (keep corners, within 1 px of the outline) plus
// evenly spaced samples between them, about `spacing` px of arc length apart.
void addBoundaryNodes(const std::vector<cv::Point>& contour, int spacing, Nodes& nodes) {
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
  for (size_t j = 0; j < anchors.size(); ++j) {
    const size_t from = anchors[j];
    const size_t to = j + 1 < anchors.size() ? anchors[j + 1] : anchors[0] + n;
    const double start = arc[from];
    const double length = (to <= n ? arc[to] : arc[n] + arc[to - n]) - start;
    nodes.add(contour[from], true);
    const int pieces = std::max(1, static_cast<int>(std::lround(length / spacing)));
    size_t i = from;
    for (int k = 1; k < pieces; ++k) {
      const double target = start + length * k / pieces;
      auto at = [&](size_t m) { return m <= n ? arc[m] : arc[n] + arc[m - n]; };
      while (i + 1 < to && at(i + 1) <= target) ++i;
      const size_t pick = (i + 1 < to && at(i + 1) - target < target - at(i)) ? i + 1 : i;
      nodes.add(contour[pick % n], true);
    }
  }
}

// Canny nodes: edge pixels at least spacing/2 inside the outline, strongest gradient first,
// each at least spacing/2 from every node taken before it.
void addCannyNodes(const cv::Mat1b& luma, const cv::Mat1f& dist, const MeshOptions& options,
                   Nodes& nodes) {
  cv::Mat1b edges;
  cv::Canny(luma, edges, options.cannyLow, options.cannyHigh);
  cv::Mat1s gx, gy;
  cv::Sobel(luma, gx, CV_16S, 1, 0);
  cv::Sobel(luma, gy, CV_16S, 0, 1);
  const float inset = options.spacing * 0.5f;
  constexpr int kBins = 2048;  // |gx| + |gy| of a 3x3 Sobel on 8 bits is at most 2040
  std::vector<std::vector<cv::Point>> bins(kBins);
  for (int y = 0; y < edges.rows; ++y) {
    for (int x = 0; x < edges.cols; ++x) {
      if (!edges(y, x) || dist(y, x) < inset) continue;
      const int magnitude = std::abs(gx(y, x)) + std::abs(gy(y, x));
      bins[std::min(magnitude, kBins - 1)].push_back({x, y});
    }
  }
  for (int b = kBins - 1; b >= 0; --b) {
    for (const cv::Point& p : bins[b]) {
      if (!nodes.hash.anyWithin(p, inset)) nodes.add(p, false);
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
      if (dist(y, x) >= inset && !nodes.hash.anyWithin({x, y}, radius)) nodes.add({x, y}, false);
    }
  }
}

// Delaunay triangles of all nodes that lie inside the region, counter-clockwise; fills
// `covered` with the pixel centres they own.
std::vector<cv::Vec3i> insideTriangles(cv::Subdiv2D& subdiv, const Nodes& nodes,
                                       const cv::Mat1b& mask, cv::Mat1b& covered) {
  std::vector<cv::Vec6f> list;
  subdiv.getTriangleList(list);
  std::vector<cv::Vec3i> kept;
  covered.setTo(0);
  const cv::Rect frame(0, 0, mask.cols, mask.rows);
  for (const cv::Vec6f& t : list) {
    cv::Vec3i tri;
    cv::Point v[3];
    bool valid = true;
    for (int k = 0; k < 3 && valid; ++k) {
      v[k] = cv::Point(cvRound(t[2 * k]), cvRound(t[2 * k + 1]));
      valid = frame.contains(v[k]) && (tri[k] = nodes.index(v[k])) >= 0;
    }
    if (!valid) continue;  // a virtual outer vertex of the subdivision
    int64_t twiceArea = cross(v[0], v[1], v[2]);
    if (twiceArea < 0) {
      std::swap(v[1], v[2]);
      std::swap(tri[1], tri[2]);
      twiceArea = -twiceArea;
    }
    if (twiceArea < 1) continue;  // degenerate: area < 0.5 px^2
    const cv::Point centroid(cvRound((v[0].x + v[1].x + v[2].x) / 3.0),
                             cvRound((v[0].y + v[1].y + v[2].y) / 3.0));
    if (!mask(centroid)) continue;
    int total = 0, inside = 0;
    rasterize(v[0], v[1], v[2], mask.size(), [&](int x, int y) {
      ++total;
      inside += mask(y, x) != 0;
    });
    if (inside * 10 < total * 9) continue;
    rasterize(v[0], v[1], v[2], mask.size(), [&](int x, int y) { covered(y, x) = 255; });
    kept.push_back(tri);
  }
  return kept;
}

// Nodes for region pixels well inside the outline that no kept triangle owns: near the outline
// the closest outline pixel (refining the outline where Delaunay cut across it), else the pixel.
int addHoleNodes(const cv::Mat1b& holes, const cv::Mat1f& dist,
                 const std::vector<cv::Point>& contour, int spacing, Nodes& nodes) {
  std::vector<cv::Point> pixels;
  cv::findNonZero(holes, pixels);
  std::sort(pixels.begin(), pixels.end(),
            [&](cv::Point a, cv::Point b) { return dist(a) > dist(b); });
  const double suppress = std::max(2.0, spacing * 0.25);
  SpatialHash handled(holes.size(), static_cast<int>(suppress));
  int added = 0;
  for (const cv::Point& p : pixels) {
    if (handled.anyWithin(p, suppress)) continue;
    handled.insert(p);
    cv::Point target = p;
    bool outline = false;
    if (dist(p) < spacing * 0.5f) {
      int64_t best = INT64_MAX;
      for (const cv::Point& q : contour) {
        const int64_t d = static_cast<int64_t>(q.x - p.x) * (q.x - p.x) +
                          static_cast<int64_t>(q.y - p.y) * (q.y - p.y);
        if (d < best) best = d, target = q;
      }
      outline = true;
    }
    if (nodes.hash.anyWithin(target, 1.5)) {
      if (outline || nodes.hash.anyWithin(p, 1.5)) continue;
      target = p;
      outline = false;
    }
    added += nodes.add(target, outline);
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
    // Work on the region's bounding box with a 1 px zero frame, so the frame edge counts as
    // outline.
    const cv::Point offset = box.tl() - cv::Point(1, 1);
    cv::Mat1b region, lumaCrop;
    cv::copyMakeBorder(mask(box) != 0, region, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
    RegionMask::keepLargestComponent(region);
    cv::copyMakeBorder(luma(box), lumaCrop, 1, 1, 1, 1, cv::BORDER_REPLICATE);
    cv::Mat1f dist;
    cv::distanceTransform(region, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);

    const std::vector<cv::Point> contour = outerContour(region);
    if (contour.size() < 3) return Status::error("cannot build a mesh: the region is too small");
    Nodes nodes(region.size(), std::max(spacing / 2, 1));
    addBoundaryNodes(contour, spacing, nodes);
    addCannyNodes(lumaCrop, dist, options_, nodes);
    addFillNodes(dist, offset, spacing, nodes);

    cv::Subdiv2D subdiv(cv::Rect(0, 0, region.cols, region.rows));
    std::vector<cv::Point2f> points(nodes.points.begin(), nodes.points.end());
    subdiv.insert(points);
    cv::Mat1b covered(region.size()), holes;
    std::vector<cv::Vec3i> triangles = insideTriangles(subdiv, nodes, region, covered);
    // Delaunay is not constrained to the outline: where it cut across a concavity, refine.
    for (int pass = 0; pass < 4; ++pass) {
      holes = (dist > 1.5f) & (covered == 0);
      if (cv::countNonZero(holes) == 0) break;
      const size_t before = nodes.points.size();
      if (addHoleNodes(holes, dist, contour, spacing, nodes) == 0) break;
      for (size_t i = before; i < nodes.points.size(); ++i)
        subdiv.insert(cv::Point2f(nodes.points[i]));
      triangles = insideTriangles(subdiv, nodes, region, covered);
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
        remap[i] = mesh.addNode(cv::Point2f(p), nodes.boundary[i] != 0);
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
