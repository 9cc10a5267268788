// SPDX-License-Identifier: GPL-3.0-or-later
// MeshEditor: coverage test, outline sampling, affine extrapolation and local Delaunay remeshing.
#include "mesh/mesh_editor.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <unordered_map>
#include <unordered_set>

namespace retexture {
namespace {

using Pt = cv::Point2f;

struct Region {
  Region(const cv::Mat1b& m, cv::Point o) : mask(m), origin(o) {
    cv::integral(mask != 0, sum, CV_32S);  // 0 / 255 per pixel
  }
  const cv::Mat1b& mask;
  cv::Point origin;
  cv::Mat1i sum;

  bool at(int x, int y) const {
    x -= origin.x;
    y -= origin.y;
    return x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask(y, x) != 0;
  }
  // Every pixel of the frame rectangle r is region.
  bool full(cv::Rect r) const {
    r -= origin;
    if (r.x < 0 || r.y < 0 || r.x + r.width > mask.cols || r.y + r.height > mask.rows) return false;
    const int s = sum(r.y + r.height, r.x + r.width) - sum(r.y, r.x + r.width) -
                  sum(r.y + r.height, r.x) + sum(r.y, r.x);
    return s == 255 * r.area();
  }
  // Every pixel within Chebyshev distance r is region.
  bool deep(int x, int y, int r) const {
    return full(cv::Rect(x - r, y - r, 2 * r + 1, 2 * r + 1));
  }
};

double cross(Pt o, Pt a, Pt b) {
  return static_cast<double>(a.x - o.x) * (b.y - o.y) -
         static_cast<double>(a.y - o.y) * (b.x - o.x);
}

// Pixel centres (integer coordinates) owned by the counter-clockwise triangle abc, in 1/256 px
// fixed point with MeshBuilder's half-open tie rule: triangles that share an edge share no pixel.
template <typename F>
void rasterize(Pt a, Pt b, Pt c, cv::Rect clip, F&& f) {
  constexpr int64_t kOne = 256;
  const Pt v[3] = {a, b, c};
  int64_t vx[3], vy[3];
  for (int k = 0; k < 3; ++k) {
    vx[k] = std::llround(v[k].x * kOne);
    vy[k] = std::llround(v[k].y * kOne);
  }
  auto ceilDiv = [](int64_t n) {
    return static_cast<int>(n >= 0 ? (n + kOne - 1) / kOne : -((-n) / kOne));
  };
  auto floorDiv = [](int64_t n) {
    return static_cast<int>(n >= 0 ? n / kOne : -((-n + kOne - 1) / kOne));
  };
  const int x0 = std::max(ceilDiv(std::min({vx[0], vx[1], vx[2]})), clip.x);
  const int x1 = std::min(floorDiv(std::max({vx[0], vx[1], vx[2]})), clip.x + clip.width - 1);
  const int y0 = std::max(ceilDiv(std::min({vy[0], vy[1], vy[2]})), clip.y);
  const int y1 = std::min(floorDiv(std::max({vy[0], vy[1], vy[2]})), clip.y + clip.height - 1);
  if (x0 > x1 || y0 > y1) return;
  int64_t row[3], stepX[3], stepY[3];
  for (int k = 0; k < 3; ++k) {
    const int q = (k + 1) % 3;
    const int64_t dx = vx[q] - vx[k], dy = vy[q] - vy[k];
    const int64_t bias = (dy > 0 || (dy == 0 && dx < 0)) ? 0 : -1;
    row[k] = dx * (y0 * kOne - vy[k]) - dy * (x0 * kOne - vx[k]) + bias;
    stepX[k] = -dy * kOne;
    stepY[k] = dx * kOne;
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

const cv::Rect kEverywhere(-(1 << 20), -(1 << 20), 1 << 21, 1 << 21);

// Fraction of the triangle's pixel centres inside the region (the centroid decides for a
// triangle too small to own any).
// Pixel centres a counter-clockwise triangle owns, and how many of them are region (a triangle
// too small to own any counts as one pixel, at its centroid).
struct Cover {
  double owned = 0.0, inside = 0.0;
  double fraction() const { return owned > 0.0 ? inside / owned : 0.0; }
};

Cover cover(Pt a, Pt b, Pt c, const Region& region) {
  // Most triangles lie well inside: their whole bounding box is region.
  const int x0 = cvFloor(std::min({a.x, b.x, c.x})), y0 = cvFloor(std::min({a.y, b.y, c.y}));
  const int x1 = cvCeil(std::max({a.x, b.x, c.x})), y1 = cvCeil(std::max({a.y, b.y, c.y}));
  if (region.full(cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1))) {
    const double area = std::max(0.5 * std::abs(cross(a, b, c)), 1.0);
    return {area, area};
  }
  Cover out;
  rasterize(a, b, c, kEverywhere, [&](int x, int y) {
    ++out.owned;
    out.inside += region.at(x, y);
  });
  if (out.owned == 0) {
    const Pt g = (a + b + c) / 3.f;
    return {1.0, region.at(cvRound(g.x), cvRound(g.y)) ? 1.0 : 0.0};
  }
  return out;
}

double coverage(Pt a, Pt b, Pt c, const Region& region) {
  return cover(a, b, c, region).fraction();
}

double segmentDistance(Pt p, Pt a, Pt b) {
  const Pt d = b - a;
  const double len2 = d.dot(d);
  double t = len2 > 0 ? (p - a).dot(d) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double ex = a.x + t * d.x - p.x, ey = a.y + t * d.y - p.y;
  return std::sqrt(ex * ex + ey * ey);
}

// Distance from p to the counter-clockwise triangle abc (0 inside).
double triangleDistance(Pt p, Pt a, Pt b, Pt c) {
  if (cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0) return 0.0;
  return std::min({segmentDistance(p, a, b), segmentDistance(p, b, c), segmentDistance(p, c, a)});
}

// Whether two counter-clockwise triangles share interior (touching along edges does not count).
bool overlap(const Pt* t, const Pt* u) {
  constexpr double kSlack = 0.01;  // px
  auto separates = [&](const Pt* s, const Pt* o) {
    for (int k = 0; k < 3; ++k) {
      const Pt a = s[k], b = s[(k + 1) % 3];
      const double len = std::sqrt((b - a).dot(b - a));
      if (cross(a, b, o[0]) <= kSlack * len && cross(a, b, o[1]) <= kSlack * len &&
          cross(a, b, o[2]) <= kSlack * len)
        return true;
    }
    return false;
  };
  return !separates(t, u) && !separates(u, t);
}

// Strictly inside the circumcircle of abc (either orientation).
bool inCircumcircle(Pt a, Pt b, Pt c, Pt p) {
  const double ax = a.x - p.x, ay = a.y - p.y, bx = b.x - p.x, by = b.y - p.y;
  const double cx = c.x - p.x, cy = c.y - p.y;
  const double det = (ax * ax + ay * ay) * (bx * cy - cx * by) -
                     (bx * bx + by * by) * (ax * cy - cx * ay) +
                     (cx * cx + cy * cy) * (ax * by - bx * ay);
  const double orient = cross(a, b, c);
  return orient > 0 ? det > 1e-3 : det < -1e-3;
}

// Uniform grid over ids with axis-aligned boxes; visit() reports each id once per call.
class Grid {
 public:
  Grid(cv::Rect2f bounds, float cell)
      : origin_(bounds.tl()),
        cell_(std::max(cell, 1.f)),
        cols_(std::max(1, static_cast<int>(bounds.width / cell_) + 1)),
        rows_(std::max(1, static_cast<int>(bounds.height / cell_) + 1)),
        cells_(static_cast<size_t>(cols_) * rows_) {}

  void insert(int id, const cv::Rect2f& box) {
    cover(box, [&](std::vector<int>& c) { c.push_back(id); });
    if (id >= static_cast<int>(stamp_.size())) stamp_.resize(id + 1, 0);
  }
  template <typename F>
  void visit(const cv::Rect2f& box, F&& f) {
    ++epoch_;
    cover(box, [&](std::vector<int>& c) {
      for (int id : c) {
        if (stamp_[id] == epoch_) continue;
        stamp_[id] = epoch_;
        f(id);
      }
    });
  }

 private:
  template <typename F>
  void cover(const cv::Rect2f& box, F&& f) {
    const int cx0 = std::clamp(static_cast<int>((box.x - origin_.x) / cell_), 0, cols_ - 1);
    const int cy0 = std::clamp(static_cast<int>((box.y - origin_.y) / cell_), 0, rows_ - 1);
    const int cx1 =
        std::clamp(static_cast<int>((box.x + box.width - origin_.x) / cell_), 0, cols_ - 1);
    const int cy1 =
        std::clamp(static_cast<int>((box.y + box.height - origin_.y) / cell_), 0, rows_ - 1);
    for (int y = cy0; y <= cy1; ++y) {
      for (int x = cx0; x <= cx1; ++x) f(cells_[static_cast<size_t>(y) * cols_ + x]);
    }
  }
  Pt origin_;
  float cell_;
  int cols_, rows_;
  std::vector<std::vector<int>> cells_;
  std::vector<int> stamp_;
  int epoch_ = 0;
};

cv::Rect2f boundsOf(const Pt* p, int n, float grow = 0.f) {
  float x0 = p[0].x, y0 = p[0].y, x1 = x0, y1 = y0;
  for (int i = 1; i < n; ++i) {
    x0 = std::min(x0, p[i].x), y0 = std::min(y0, p[i].y);
    x1 = std::max(x1, p[i].x), y1 = std::max(y1, p[i].y);
  }
  return cv::Rect2f(x0 - grow, y0 - grow, x1 - x0 + 2 * grow, y1 - y0 + 2 * grow);
}

uint64_t pointKey(Pt p) {
  uint32_t x, y;
  std::memcpy(&x, &p.x, 4);
  std::memcpy(&y, &p.y, 4);
  return (static_cast<uint64_t>(x) << 32) | y;
}

uint64_t triangleKey(cv::Vec3i t) {
  std::sort(t.val, t.val + 3);
  return (static_cast<uint64_t>(t[0]) << 42) | (static_cast<uint64_t>(t[1]) << 21) |
         static_cast<uint64_t>(t[2]);
}

// Delaunay triangles (cv::Subdiv2D) over points[nodes[i]], as node indices, any orientation.
std::vector<cv::Vec3i> delaunay(const std::vector<Pt>& points, const std::vector<int>& nodes) {
  std::vector<cv::Vec3i> out;
  if (nodes.size() < 3) return out;
  std::vector<Pt> sub;
  for (int n : nodes) sub.push_back(points[n]);
  const cv::Rect2f b = boundsOf(sub.data(), static_cast<int>(sub.size()));
  const cv::Rect rect(static_cast<int>(std::floor(b.x)) - 8, static_cast<int>(std::floor(b.y)) - 8,
                      static_cast<int>(std::ceil(b.width)) + 17,
                      static_cast<int>(std::ceil(b.height)) + 17);
  cv::Subdiv2D subdiv(rect);
  std::unordered_map<uint64_t, int> lookup;
  for (int n : nodes) {
    if (lookup.emplace(pointKey(points[n]), n).second) subdiv.insert(points[n]);
  }
  std::vector<cv::Vec6f> list;
  subdiv.getTriangleList(list);
  for (const cv::Vec6f& t : list) {
    cv::Vec3i tri;
    bool real = true;
    for (int k = 0; k < 3 && real; ++k) {
      const auto it = lookup.find(pointKey(Pt(t[2 * k], t[2 * k + 1])));
      real = it != lookup.end();
      if (real) tri[k] = it->second;
    }
    if (real) out.push_back(tri);
  }
  return out;
}

}  // namespace

Status MeshEditor::edit(const cv::Mat1b& regionMask, cv::Point regionOrigin, Mesh& mesh,
                        std::vector<cv::Point2f>& keyPositions, MeshEditReport& report) const {
  const auto start = std::chrono::steady_clock::now();
  report = MeshEditReport();
  const size_t n0 = mesh.size();
  if (keyPositions.size() != n0 || mesh.uvs.size() != n0 || mesh.ids.size() != n0 ||
      mesh.onBoundary.size() != n0)
    return Status::error("mesh edit: node arrays of different lengths");
  if (regionMask.empty()) return Status::error("mesh edit: empty region");
  if (options_.spacing < 2) return Status::error("mesh edit: spacing must be at least 2 px");
  try {
    const Region region{regionMask, regionOrigin};
    const float spacing = static_cast<float>(options_.spacing);
    const double appendDistance = options_.appendDistance >= 0 ? options_.appendDistance : 2.0;
    const double thinDistance = options_.thinDistance >= 0 ? options_.thinDistance : spacing * 0.75;

    // Nodes of the edit: the input ones, then the new ones.
    std::vector<Pt> cur = mesh.positions, key = keyPositions, uv = mesh.uvs;
    std::vector<uint8_t> alive(n0, 0);
    const std::vector<cv::Vec3i>& tris = mesh.triangles;

    auto keyNode = [&](size_t i) { return options_.keepAll && mesh.ids[i] < options_.keyIds; };
    auto keyTriangle = [&](const cv::Vec3i& t) {
      return keyNode(t[0]) && keyNode(t[1]) && keyNode(t[2]);
    };
    // 1. Nodes that stay: their incident triangles together are covered enough, and one of them
    // is on its own. Triangles that stay: counter-clockwise, covered enough, nodes staying.
    std::vector<uint8_t> good(tris.size(), 0), hasGood(n0, 0);
    std::vector<double> fanOwned(n0, 0.0), fanInside(n0, 0.0);
    for (size_t t = 0; t < tris.size(); ++t) {
      const Pt a = cur[tris[t][0]], b = cur[tris[t][1]], c = cur[tris[t][2]];
      const bool ccw = Mesh::signedArea(cur, tris[t]) > 0.0;
      const Cover fan = ccw ? cover(a, b, c, region) : Cover{std::abs(cross(a, b, c)) / 2 + 1, 0.0};
      good[t] = keyTriangle(tris[t]) || (ccw && fan.fraction() >= options_.minCoverage);
      for (int k = 0; k < 3; ++k) {
        fanOwned[tris[t][k]] += fan.owned;
        fanInside[tris[t][k]] += fan.inside;
        hasGood[tris[t][k]] |= good[t];
      }
    }
    for (size_t i = 0; i < n0; ++i) {
      alive[i] = keyNode(i) || (hasGood[i] && fanInside[i] >= options_.minCoverage * fanOwned[i]);
    }
    bool anyBad = false;
    cv::Rect2f all = n0 ? boundsOf(cur.data(), static_cast<int>(n0), spacing) : cv::Rect2f();
    all |= cv::Rect2f(cv::Point2f(regionOrigin), cv::Size2f(regionMask.size()));
    Grid goodGrid(all, 2 * spacing);
    for (size_t t = 0; t < tris.size(); ++t) {
      const cv::Vec3i& tri = tris[t];
      good[t] = good[t] && alive[tri[0]] && alive[tri[1]] && alive[tri[2]];
      anyBad |= !good[t];
      if (!good[t]) continue;
      const Pt p[3] = {cur[tri[0]], cur[tri[1]], cur[tri[2]]};
      goodGrid.insert(static_cast<int>(t), boundsOf(p, 3));
    }

    // Whether a good triangle lies within r of p.
    auto nearMesh = [&](Pt p, double r) {
      bool near = false;
      goodGrid.visit(cv::Rect2f(p.x - r, p.y - r, 2 * r, 2 * r), [&](int t) {
        near = near || triangleDistance(p, cur[tris[t][0]], cur[tris[t][1]], cur[tris[t][2]]) <= r;
      });
      return near;
    };

    // 2. The new outline: every part's outer contour and its holes, in frame coordinates. A part
    // of the region may be the surface on the far side of an occluder (a shirt split by a tie).
    // Parts under half a spacing squared (a triangle's worth) are specks of the cut, too small to
    // hold a triangle of their own.
    std::vector<std::vector<cv::Point>> contours;
    std::vector<cv::Vec4i> hierarchy;
    cv::findContours(regionMask != 0, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE,
                     regionOrigin);
    std::vector<const std::vector<cv::Point>*> loops;
    const double minPart = 0.5 * spacing * spacing;
    for (int outer = 0; outer < static_cast<int>(contours.size()); ++outer) {
      if (hierarchy[outer][3] >= 0 || cv::contourArea(contours[outer]) < minPart) continue;
      loops.push_back(&contours[outer]);
      for (int h = hierarchy[outer][2]; h >= 0; h = hierarchy[h][0]) loops.push_back(&contours[h]);
    }

    // 3. New outline nodes, `spacing` apart along the runs of outline far outside the mesh.
    Grid nodeGrid(all, spacing);
    for (size_t i = 0; i < n0; ++i) {
      if (alive[i]) nodeGrid.insert(static_cast<int>(i), cv::Rect2f(cur[i], cv::Size2f()));
    }
    auto nearNode = [&](Pt p, double r, size_t from = 0) {
      bool near = false;
      nodeGrid.visit(cv::Rect2f(p.x - r, p.y - r, 2 * r, 2 * r), [&](int j) {
        near = near ||
               (j >= static_cast<int>(from) && alive[j] && (cur[j] - p).dot(cur[j] - p) < r * r);
      });
      return near;
    };
    // Old nodes that go (step 6) when a new node comes near, all strictly inside the new region:
    // outline nodes the region has passed that have an interior node within 3/4 spacing (else
    // the rows of a slowly growing outline pile up a few px apart; one without such a neighbour
    // stays, as the next row), and any node within spacing / 4 of the new outline (a shrinking
    // outline would otherwise crowd new outline nodes against old interior ones).
    std::vector<uint8_t> goes(n0, 0);
    if (thinDistance > 0) {
      const double r = spacing * 0.75;
      const int crowd = std::max(1, options_.spacing / 4);
      for (size_t i = 0; i < n0; ++i) {
        const cv::Point p(cvRound(cur[i].x), cvRound(cur[i].y));
        if (!alive[i] || !region.deep(p.x, p.y, 1)) continue;
        goes[i] = !region.deep(p.x, p.y, crowd);
        if (goes[i] || !mesh.onBoundary[i]) continue;
        nodeGrid.visit(cv::Rect2f(cur[i].x - r, cur[i].y - r, 2 * r, 2 * r), [&](int j) {
          goes[i] = goes[i] || (j != static_cast<int>(i) && alive[j] && !mesh.onBoundary[j] &&
                                (cur[j] - cur[i]).dot(cur[j] - cur[i]) < r * r);
        });
      }
    }
    auto nearStaying = [&](Pt p, double r) {
      bool near = false;
      nodeGrid.visit(cv::Rect2f(p.x - r, p.y - r, 2 * r, 2 * r), [&](int j) {
        near = near || (j < static_cast<int>(n0) && alive[j] && !goes[j] &&
                        (cur[j] - p).dot(cur[j] - p) < r * r);
      });
      return near;
    };

    auto addNode = [&](Pt p) {
      const int j = static_cast<int>(cur.size());
      cur.push_back(p);
      key.emplace_back();
      uv.emplace_back();
      alive.push_back(1);
      nodeGrid.insert(j, cv::Rect2f(p, cv::Size2f()));
    };
    const size_t firstNew = n0;
    for (const std::vector<cv::Point>* loop : loops) {
      const int n = static_cast<int>(loop->size());
      std::vector<uint8_t> far(n);
      int farCount = 0;
      for (int i = 0; i < n; ++i) {
        far[i] = !nearMesh(Pt((*loop)[i]), appendDistance);

        farCount += far[i];
      }
      if (farCount == 0) continue;
      const bool closed = farCount == n;
      int first = 0;
      if (!closed) {
        while (!(far[first] && !far[(first + n - 1) % n])) ++first;
      }
      // Walk runs of far points starting at `first`.
      for (int done = 0; done < n;) {
        const int s = (first + done) % n;
        if (!far[s]) {
          ++done;
          continue;
        }
        int len = 0;
        while (len < n && far[(s + len) % n]) ++len;
        std::vector<double> arc(len + 1, 0.0);
        for (int i = 1; i <= len; ++i) {
          const cv::Point d = (*loop)[(s + i) % n] - (*loop)[(s + i - 1) % n];
          arc[i] = arc[i - 1] + std::sqrt(static_cast<double>(d.dot(d)));
        }
        const double total = closed ? arc[len] : arc[len - 1];
        const int pieces = std::max(1, static_cast<int>(std::lround(total / spacing)));
        int i = 0;
        for (int k = 0; k <= pieces - (closed ? 1 : 0); ++k) {
          const double target = total * k / pieces;
          while (i + 1 < len && arc[i + 1] <= target) ++i;
          const int pick = (i + 1 < len && arc[i + 1] - target < target - arc[i]) ? i + 1 : i;
          const Pt p((*loop)[(s + pick) % n]);
          // p is farther than appendDistance from every triangle, so from every old node; keep
          // it a quarter spacing from new nodes, and a pixel further from old nodes that stay.
          if (!nearNode(p, spacing * 0.25, firstNew) && !nearStaying(p, appendDistance + 1.0))
            addNode(p);
        }
        done += len;
      }
    }

    // 4. Fill nodes on the spacing lattice where the newly visible area is wide: no triangle
    // near, or inside a triangle much larger than the spacing (one that spans a grown area).
    {
      const double large = 1.25 * spacing;
      auto inLargeTriangle = [&](Pt p) {
        bool large2 = false;
        goodGrid.visit(cv::Rect2f(p, cv::Size2f()), [&](int t) {
          const Pt a = cur[tris[t][0]], b = cur[tris[t][1]], c = cur[tris[t][2]];
          if (large2 || triangleDistance(p, a, b, c) > 0.0) return;
          // Circumradius = |ab| |bc| |ca| / (4 area).
          const double area2 = std::abs(cross(a, b, c));
          const double r =
              cv::norm(b - a) * cv::norm(c - b) * cv::norm(a - c) / (2.0 * area2 + 1e-9);
          large2 = r > large;
        });
        return large2;
      };

      const cv::Rect box(regionOrigin, regionMask.size());
      const int step = options_.spacing;
      const int r = options_.spacing / 2;
      auto firstLattice = [&](int o) {
        const int m = ((o % step) + step) % step;
        return m == 0 ? o : o + step - m;
      };
      for (int y = firstLattice(box.y); y < box.y + box.height; y += step) {
        for (int x = firstLattice(box.x); x < box.x + box.width; x += step) {
          const Pt p(static_cast<float>(x), static_cast<float>(y));
          if (!region.at(x, y) || !region.deep(x, y, r) || nearNode(p, spacing * 0.75)) continue;
          if (nearMesh(p, spacing * 0.75) && !inLargeTriangle(p)) continue;

          addNode(p);
        }
      }
    }
    const size_t total = cur.size();
    if (!anyBad && total == firstNew) {
      report.source.resize(n0);
      for (size_t i = 0; i < n0; ++i) report.source[i] = static_cast<int>(i);
      report.us = std::chrono::duration_cast<std::chrono::microseconds>(

                      std::chrono::steady_clock::now() - start)
                      .count();
      return Status::success();
    }

    // 5. Key position and uv of the new nodes: the affine map of the nearest good triangle.
    for (size_t j = firstNew; j < total; ++j) {
      int best = -1;
      double bestDistance = 1e30;
      for (double reach = 2 * spacing; best < 0 && reach < 1e6; reach *= 4) {
        goodGrid.visit(
            cv::Rect2f(cur[j].x - reach, cur[j].y - reach, 2 * reach, 2 * reach), [&](int t) {
              if (Mesh::signedArea(cur, tris[t]) < 0.5) return;
              const double d =
                  triangleDistance(cur[j], cur[tris[t][0]], cur[tris[t][1]], cur[tris[t][2]]);
              if (d < bestDistance) bestDistance = d, best = t;
            });
      }
      if (best < 0) {  // no usable triangle: the node cannot be placed in the key frame
        alive[j] = 0;
        continue;
      }
      const cv::Vec3i& t = tris[best];
      const Pt a = cur[t[0]], b = cur[t[1]], c = cur[t[2]];
      const double area = cross(a, b, c);
      const double wa = cross(cur[j], b, c) / area, wb = cross(a, cur[j], c) / area;
      const double wc = 1.0 - wa - wb;
      key[j] = Pt(static_cast<float>(wa * key[t[0]].x + wb * key[t[1]].x + wc * key[t[2]].x),
                  static_cast<float>(wa * key[t[0]].y + wb * key[t[1]].y + wc * key[t[2]].y));
      uv[j] = Pt(static_cast<float>(wa * uv[t[0]].x + wb * uv[t[1]].x + wc * uv[t[2]].x),
                 static_cast<float>(wa * uv[t[0]].y + wb * uv[t[1]].y + wc * uv[t[2]].y));
    }

    // 6. Thinning: nodes that go, next to a new node.
    if (thinDistance > 0 && total > firstNew) {
      for (size_t i = 0; i < n0; ++i) {
        if (!goes[i] || keyNode(i)) continue;
        bool near = false;
        nodeGrid.visit(

            cv::Rect2f(cur[i].x - thinDistance, cur[i].y - thinDistance, 2 * thinDistance,
                       2 * thinDistance),
            [&](int j) {
              near = near || (j >= static_cast<int>(firstNew) && alive[j] &&
                              (cur[j] - cur[i]).dot(cur[j] - cur[i]) < thinDistance * thinDistance);
            });
        if (near) alive[i] = 0;
      }
    }

    // 7. Kept triangles: good, all nodes alive, circumcircle (key space) free of new nodes.
    std::vector<cv::Vec3i> result;
    std::unordered_set<uint64_t> keptKeys;
    std::vector<uint8_t> affected(total, 0), cavity(tris.size(), 0);
    for (size_t j = firstNew; j < total; ++j) affected[j] = alive[j];
    {
      // Bowyer-Watson cavities of the new nodes, found through a grid of circumcircle boxes.
      const cv::Rect2f keyBounds = boundsOf(key.data(), static_cast<int>(key.size()), spacing);
      Grid circles(keyBounds, 2 * spacing);
      for (size_t t = 0; t < tris.size(); ++t) {
        if (!good[t]) continue;
        const Pt a = key[tris[t][0]], b = key[tris[t][1]], c = key[tris[t][2]];
        const double d = 2.0 * cross(a, b, c);
        if (std::abs(d) < 1e-9) continue;
        const double a2 = a.dot(a), b2 = b.dot(b), c2 = c.dot(c);
        const double ux = (a2 * (b.y - c.y) + b2 * (c.y - a.y) + c2 * (a.y - b.y)) / d;
        const double uy = (a2 * (c.x - b.x) + b2 * (a.x - c.x) + c2 * (b.x - a.x)) / d;
        const double r = std::hypot(a.x - ux, a.y - uy) + 1.0;
        circles.insert(static_cast<int>(t),
                       cv::Rect2f(float(ux - r), float(uy - r), float(2 * r), float(2 * r)));
      }
      for (size_t j = firstNew; j < total; ++j) {
        if (!alive[j]) continue;
        circles.visit(cv::Rect2f(key[j], cv::Size2f()), [&](int t) {
          const cv::Vec3i& tri = tris[t];
          cavity[t] = cavity[t] || inCircumcircle(key[tri[0]], key[tri[1]], key[tri[2]], key[j]);
        });
      }
    }
    for (size_t t = 0; t < tris.size(); ++t) {
      const cv::Vec3i& tri = tris[t];
      const bool keep = good[t] && !cavity[t] && alive[tri[0]] && alive[tri[1]] && alive[tri[2]];
      if (keep) {
        result.push_back(tri);
        keptKeys.insert(triangleKey(tri));
      } else {
        for (int k = 0; k < 3; ++k) affected[tri[k]] = affected[tri[k]] || alive[tri[k]];
      }
    }
    Grid resultGrid(all, 2 * spacing);
    auto corners = [&](const cv::Vec3i& t, Pt* p) {
      for (int k = 0; k < 3; ++k) p[k] = cur[t[k]];
    };
    for (size_t t = 0; t < result.size(); ++t) {
      Pt p[3];
      corners(result[t], p);
      resultGrid.insert(static_cast<int>(t), boundsOf(p, 3));
    }

    // 8. Candidates from a Delaunay triangulation; `wanted` says which may fill the gaps.
    auto accept = [&](const std::vector<cv::Vec3i>& candidates, auto&& wanted) {
      int accepted = 0;
      for (cv::Vec3i tri : candidates) {
        if (Mesh::signedArea(cur, tri) < 0) std::swap(tri[1], tri[2]);
        if (keptKeys.count(triangleKey(tri)) || !wanted(tri)) continue;
        Pt p[3];
        corners(tri, p);
        const double twice = cross(p[0], p[1], p[2]);
        const double longest =
            std::sqrt(std::max({(p[1] - p[0]).dot(p[1] - p[0]), (p[2] - p[1]).dot(p[2] - p[1]),
                                (p[0] - p[2]).dot(p[0] - p[2])}));
        if (twice < longest) continue;                    // height under 1 px: a sliver
        if (Mesh::signedArea(key, tri) <= 0.0) continue;  // folded against the key frame
        if (coverage(p[0], p[1], p[2], region) < options_.minCoverage) continue;
        bool clash = false;
        resultGrid.visit(boundsOf(p, 3), [&](int r) {
          if (clash) return;
          Pt q[3];
          corners(result[r], q);
          clash = overlap(p, q);
        });
        if (clash) continue;
        resultGrid.insert(static_cast<int>(result.size()), boundsOf(p, 3));
        result.push_back(tri);
        keptKeys.insert(triangleKey(tri));
        ++accepted;
      }
      return accepted;
    };
    std::vector<int> live;
    for (size_t j = 0; j < total; ++j) {
      if (alive[j]) live.push_back(static_cast<int>(j));
    }
    auto touchesAffected = [&](const cv::Vec3i& t) {
      return affected[t[0]] || affected[t[1]] || affected[t[2]];
    };
    // Neither the nodes nor their positions change from here on: triangulate each space once.
    const std::vector<cv::Vec3i> keyDelaunay = delaunay(key, live);
    std::vector<cv::Vec3i> curDelaunay;
    accept(keyDelaunay, touchesAffected);

    // 9. Holes: region pixels 2 px inside the outline, in the affected area, that no triangle
    // owns. Current-space Delaunay candidates fill them; a hole that stays (a thin wedge between
    // two triangles that do not share an edge) has its neighbouring triangles re-made.
    cv::Rect2f zone;
    bool anyZone = false;
    for (size_t j = 0; j < total; ++j) {
      if (!affected[j]) continue;
      const cv::Rect2f r(cur[j].x - spacing * 2, cur[j].y - spacing * 2, spacing * 4, spacing * 4);
      zone = anyZone ? (zone | r) : r;
      anyZone = true;
    }
    const cv::Rect roi = anyZone ? cv::Rect(cvFloor(zone.x), cvFloor(zone.y), cvCeil(zone.width),
                                            cvCeil(zone.height)) &
                                       cv::Rect(regionOrigin, regionMask.size())
                                 : cv::Rect();
    if (!roi.empty()) {
      // Deep region pixels: the region eroded by a 5 x 5 square (outside the mask is not region).
      cv::Mat1b padded = cv::Mat1b::zeros(roi.height + 4, roi.width + 4);
      const cv::Rect ext = cv::Rect(roi.x - 2, roi.y - 2, roi.width + 4, roi.height + 4);
      const cv::Rect common = ext & cv::Rect(regionOrigin, regionMask.size());
      regionMask(common - regionOrigin).copyTo(padded(common - ext.tl()));
      cv::Mat1b deep;
      cv::erode(padded, deep, cv::getStructuringElement(cv::MORPH_RECT, {5, 5}));
      deep = deep(cv::Rect(2, 2, roi.width, roi.height)) != 0;
      cv::Mat1b owned(roi.size()), hole;
      cv::Mat1i holeSum;
      for (int round = 0; round < 3; ++round) {
        owned.setTo(0);
        for (const cv::Vec3i& t : result) {
          Pt p[3];
          corners(t, p);
          rasterize(p[0], p[1], p[2], roi,
                    [&](int x, int y) { owned(y - roi.y, x - roi.x) = 255; });
        }
        hole = deep & ~owned;
        // A few stray pixels are not worth another round of re-making triangles (each costs
        // a rasterisation of the whole result): the warp extrapolates uv there.
        if (cv::countNonZero(hole) <= options_.spacing) break;
        if (round > 0) {
          // Drop the triangles within 2 px of a hole pixel; their nodes are affected now.
          std::vector<uint8_t> drop(result.size(), 0);
          for (int y = 0; y < roi.height; ++y) {
            for (int x = 0; x < roi.width; ++x) {
              if (!hole(y, x)) continue;
              const Pt q(static_cast<float>(roi.x + x), static_cast<float>(roi.y + y));
              resultGrid.visit(cv::Rect2f(q.x - 2, q.y - 2, 4, 4), [&](int r) {
                const cv::Vec3i& t = result[r];
                if (!drop[r] && triangleDistance(q, cur[t[0]], cur[t[1]], cur[t[2]]) <= 2.0)
                  drop[r] = 1;
              });
            }
          }
          std::vector<cv::Vec3i> kept;
          std::fill(affected.begin(), affected.end(), 0);
          keptKeys.clear();
          resultGrid = Grid(all, 2 * spacing);
          for (size_t r = 0; r < result.size(); ++r) {
            if (drop[r]) {
              for (int k = 0; k < 3; ++k) affected[result[r][k]] = 1;
              continue;
            }
            Pt p[3];
            corners(result[r], p);
            resultGrid.insert(static_cast<int>(kept.size()), boundsOf(p, 3));
            keptKeys.insert(triangleKey(result[r]));
            kept.push_back(result[r]);
          }
          result.swap(kept);
          accept(keyDelaunay, touchesAffected);
        }
        if (curDelaunay.empty()) curDelaunay = delaunay(cur, live);
        cv::integral(hole, holeSum, CV_32S);
        accept(curDelaunay, [&](const cv::Vec3i& t) {
          // Most candidates are nowhere near a hole: their bounding box says so in O(1).
          const Pt p[3] = {cur[t[0]], cur[t[1]], cur[t[2]]};
          const cv::Rect2f b = boundsOf(p, 3, 1.f);
          const cv::Rect r = cv::Rect(cvFloor(b.x) - roi.x, cvFloor(b.y) - roi.y,
                                      cvCeil(b.width) + 1, cvCeil(b.height) + 1) &
                             cv::Rect(0, 0, roi.width, roi.height);
          if (r.empty() || holeSum(r.y + r.height, r.x + r.width) - holeSum(r.y, r.x + r.width) -
                                   holeSum(r.y + r.height, r.x) + holeSum(r.y, r.x) ==
                               0)
            return false;
          bool covers = false;
          rasterize(cur[t[0]], cur[t[1]], cur[t[2]], roi,
                    [&](int x, int y) { covers = covers || hole(y - roi.y, x - roi.x); });
          return covers;
        });
      }
    }

    // 10. The result: used input nodes in their order, then used new nodes.
    std::vector<int> remap(total, -1);
    for (const cv::Vec3i& t : result) {
      for (int k = 0; k < 3; ++k) remap[t[k]] = 0;
    }
    Mesh out;
    out.nextId = mesh.nextId;
    std::vector<Pt> outKey;
    for (size_t j = 0; j < total; ++j) {
      if (remap[j] < 0) continue;
      remap[j] = static_cast<int>(out.positions.size());
      report.source.push_back(j < n0 ? static_cast<int>(j) : -1);

      out.positions.push_back(cur[j]);
      out.uvs.push_back(uv[j]);
      out.ids.push_back(j < n0 ? mesh.ids[j] : out.nextId++);
      out.onBoundary.push_back(0);
      outKey.push_back(key[j]);
      if (j >= n0) ++report.added;
    }
    report.removed = static_cast<int>(n0) - (static_cast<int>(out.positions.size()) - report.added);
    std::unordered_set<uint64_t> before;
    for (const cv::Vec3i& t : tris) before.insert(triangleKey(t));
    for (const cv::Vec3i& t : result) report.triangles += !before.count(triangleKey(t));
    out.triangles.reserve(result.size());
    for (const cv::Vec3i& t : result)
      out.triangles.emplace_back(remap[t[0]], remap[t[1]], remap[t[2]]);
    // onBoundary: nodes on an edge that only one triangle has.
    std::unordered_map<uint64_t, int> edgeCount;
    for (const cv::Vec3i& t : out.triangles) {
      for (int k = 0; k < 3; ++k) {
        const int a = std::min(t[k], t[(k + 1) % 3]), b = std::max(t[k], t[(k + 1) % 3]);
        ++edgeCount[(static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b)];
      }
    }
    for (const auto& [edge, count] : edgeCount) {
      if (count != 1) continue;
      out.onBoundary[edge >> 32] = 1;
      out.onBoundary[edge & 0xffffffffu] = 1;
    }
    report.changed = true;
    mesh = std::move(out);
    keyPositions = std::move(outKey);
    report.us = std::chrono::duration_cast<std::chrono::microseconds>(
                    std::chrono::steady_clock::now() - start)
                    .count();
    return Status::success();
  } catch (const std::exception& e) {  // cv::Exception or bad_alloc
    return Status::error(std::string("mesh edit: ") + e.what());
  }
}

}  // namespace retexture
