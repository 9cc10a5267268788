// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests for MeshEditor: append / delete / remesh keep the mesh invariants and the texture.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "mesh/mesh.hpp"
#include "mesh/mesh_builder.hpp"
#include "mesh/mesh_editor.hpp"

namespace retexture {
namespace {

const cv::Size kFrame(320, 240);
const cv::Point2d kKeyCentre(150.0, 120.0);
constexpr double kKeyRadius = 60.0;

// Key frame -> current frame: rotation by 6 degrees and scale 1.05 about the key centre, then a
// shift. The tests' uv field is affine in key coordinates, so also in current ones.
const cv::Matx23d kToCurrent = [] {
  cv::Matx23d m = cv::getRotationMatrix2D(cv::Point2f(kKeyCentre), 6.0, 1.05);
  m(0, 2) += 8.0;
  m(1, 2) -= 4.0;
  return m;
}();
const cv::Point2d kCurrentCentre(kToCurrent* cv::Vec3d(kKeyCentre.x, kKeyCentre.y, 1.0));

cv::Point2d apply(const cv::Matx23d& m, cv::Point2d p) {
  const cv::Vec2d q = m * cv::Vec3d(p.x, p.y, 1.0);
  return {q[0], q[1]};
}

cv::Matx23d invert(const cv::Matx23d& m) {
  cv::Matx23d inv;
  cv::invertAffineTransform(m, inv);
  return inv;
}

// uv = A key + t.
cv::Point2d uvOfKey(cv::Point2d key) {
  return {1.3 * key.x + 0.2 * key.y + 10.0, -0.1 * key.x + 0.9 * key.y + 20.0};
}
cv::Point2d uvOfCurrent(cv::Point2d p) {
  return uvOfKey(apply(invert(kToCurrent), p));
}

cv::Mat1b disc(cv::Point2d centre, double radius) {
  cv::Mat1b m(kFrame);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x)
      m(y, x) = std::hypot(x - centre.x, y - centre.y) <= radius ? 255 : 0;
  return m;
}

// The key mesh with its uvs, moved to the current frame; keys holds the key positions.
Mesh trackedMesh(std::vector<cv::Point2f>& keys, bool moved = true) {
  Mesh mesh;
  EXPECT_TRUE(
      MeshBuilder(MeshOptions{}).build(cv::Mat1b(kFrame, 128), disc(kKeyCentre, kKeyRadius), mesh));
  keys = mesh.positions;
  for (size_t i = 0; i < mesh.size(); ++i) {
    mesh.uvs[i] = cv::Point2f(uvOfKey(keys[i]));
    if (moved) mesh.positions[i] = cv::Point2f(apply(kToCurrent, keys[i]));
  }
  return mesh;
}

// Independent point-in-triangle test at pixel centres (the half-open rule of test_mesh): on an
// edge counts if a nudge towards (-1, -1e-6) moves the point inside.
bool owns(cv::Point2d a, cv::Point2d b, cv::Point2d c, cv::Point2d p) {
  const cv::Point2d v[3] = {a, b, c};
  for (int k = 0; k < 3; ++k) {
    const cv::Point2d e = v[(k + 1) % 3] - v[k];
    const double side = e.x * (p.y - v[k].y) - e.y * (p.x - v[k].x);
    if (side < 0) return false;
    if (side == 0 && e.x * -1e-6 - e.y * -1.0 <= 0) return false;
  }
  return true;
}

// Strictly inside by more than a hair: a pixel two triangles both hold like this is an overlap.
bool deepInside(cv::Point2d a, cv::Point2d b, cv::Point2d c, cv::Point2d p) {
  const cv::Point2d v[3] = {a, b, c};
  for (int k = 0; k < 3; ++k) {
    const cv::Point2d e = v[(k + 1) % 3] - v[k];
    if (e.x * (p.y - v[k].y) - e.y * (p.x - v[k].x) <= 1e-6 * std::hypot(e.x, e.y)) return false;
  }
  return true;
}

template <typename F>
void forPixels(const Mesh& mesh, const cv::Vec3i& t, F&& f) {
  const cv::Point2d a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
  const int x0 = std::max(0, int(std::floor(std::min({a.x, b.x, c.x}))));
  const int x1 = std::min(kFrame.width - 1, int(std::ceil(std::max({a.x, b.x, c.x}))));
  const int y0 = std::max(0, int(std::floor(std::min({a.y, b.y, c.y}))));
  const int y1 = std::min(kFrame.height - 1, int(std::ceil(std::max({a.y, b.y, c.y}))));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) f(a, b, c, cv::Point2d(x, y));
}

struct Invariants {
  double worstUncovered = 0.0;  // px from the outline of the deepest region pixel no triangle owns
  cv::Point where;
};

// The foundation's invariants: counter-clockwise, >= 90% inside the region, no duplicated node,
// every node used, no overlap; returns how far inside the region uncovered pixels reach.
Invariants checkInvariants(const Mesh& mesh, const std::vector<cv::Point2f>& keys,
                           const cv::Mat1b& region) {
  Invariants out;
  EXPECT_EQ(keys.size(), mesh.size());
  EXPECT_EQ(mesh.uvs.size(), mesh.size());
  EXPECT_EQ(mesh.ids.size(), mesh.size());
  EXPECT_EQ(mesh.onBoundary.size(), mesh.size());
  EXPECT_FALSE(mesh.triangles.empty());
  std::set<std::pair<float, float>> places;
  std::set<int> ids;
  for (size_t i = 0; i < mesh.size(); ++i) {
    EXPECT_TRUE(places.insert({mesh.positions[i].x, mesh.positions[i].y}).second)
        << "duplicate node " << i;
    EXPECT_TRUE(ids.insert(mesh.ids[i]).second) << "duplicate id " << mesh.ids[i];
    EXPECT_LT(mesh.ids[i], mesh.nextId);
  }
  std::vector<int> used(mesh.size(), 0);
  cv::Mat1i owners = cv::Mat1i::zeros(kFrame), deep = cv::Mat1i::zeros(kFrame);
  for (const cv::Vec3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) used[t[k]] = 1;
    EXPECT_GT(Mesh::signedArea(mesh.positions, t), 0.0) << "not counter-clockwise";
    EXPECT_GT(Mesh::signedArea(keys, t), 0.0) << "folded against the key frame";
    int owned = 0, inside = 0;
    forPixels(mesh, t, [&](cv::Point2d a, cv::Point2d b, cv::Point2d c, cv::Point2d p) {
      if (owns(a, b, c, p)) {
        ++owned;
        inside += region(cvRound(p.y), cvRound(p.x)) != 0;
        ++owners(cvRound(p.y), cvRound(p.x));
      }
      if (deepInside(a, b, c, p)) ++deep(cvRound(p.y), cvRound(p.x));
    });
    // One pixel of slack: this raster and the editor's fixed-point one may split an edge pixel.
    if (owned > 0) {
      EXPECT_GE(inside + 1, 0.9 * owned) << inside << " of " << owned;
    }
  }
  for (size_t i = 0; i < used.size(); ++i) EXPECT_TRUE(used[i]) << "unused node " << i;
  double maxDeep = 0;
  cv::minMaxLoc(deep, nullptr, &maxDeep);
  EXPECT_LE(maxDeep, 1.0) << "overlapping triangles";
  cv::Mat1f depth;
  cv::Mat1b padded;
  cv::copyMakeBorder(region, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
  cv::distanceTransform(padded, depth, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  for (int y = 0; y < kFrame.height; ++y)
    for (int x = 0; x < kFrame.width; ++x)
      if (region(y, x) && !owners(y, x) && depth(y + 1, x + 1) > out.worstUncovered) {
        out.worstUncovered = depth(y + 1, x + 1);
        out.where = cv::Point(x, y);
      }

  return out;
}

std::map<int, size_t> byId(const Mesh& mesh) {
  std::map<int, size_t> m;
  for (size_t i = 0; i < mesh.size(); ++i) m[mesh.ids[i]] = i;
  return m;
}

// Survivors keep position, key position and uv bit for bit.
int checkSurvivors(const Mesh& before, const std::vector<cv::Point2f>& keysBefore,
                   const Mesh& after, const std::vector<cv::Point2f>& keysAfter) {
  const std::map<int, size_t> old = byId(before);
  int survivors = 0;
  for (size_t i = 0; i < after.size(); ++i) {
    const auto it = old.find(after.ids[i]);
    if (it == old.end()) continue;
    ++survivors;
    EXPECT_EQ(after.positions[i], before.positions[it->second]);
    EXPECT_EQ(keysAfter[i], keysBefore[it->second]);
    EXPECT_EQ(after.uvs[i], before.uvs[it->second]);
  }
  return survivors;
}

// The uv field the mesh interpolates, against the true affine one, at every owned pixel; and the
// largest uv step between 8-neighbouring owned pixels.
struct UvField {
  double worstError = 0.0, worstStep = 0.0;
};
UvField uvField(const Mesh& mesh) {
  cv::Mat2f uv(kFrame, cv::Vec2f(NAN, NAN));
  UvField out;
  for (const cv::Vec3i& t : mesh.triangles) {
    const cv::Point2d ua = mesh.uvs[t[0]], ub = mesh.uvs[t[1]], uc = mesh.uvs[t[2]];
    forPixels(mesh, t, [&](cv::Point2d a, cv::Point2d b, cv::Point2d c, cv::Point2d p) {
      if (!owns(a, b, c, p)) return;
      const double area = (b - a).cross(c - a);
      const double wa = (b - p).cross(c - p) / area, wb = (c - p).cross(a - p) / area,
                   wc = 1 - wa - wb;
      const cv::Point2d q = wa * ua + wb * ub + wc * uc;
      uv(cvRound(p.y), cvRound(p.x)) = cv::Vec2f(float(q.x), float(q.y));
      out.worstError = std::max(out.worstError, cv::norm(q - uvOfCurrent(p)));
    });
  }
  for (int y = 0; y + 1 < kFrame.height; ++y) {
    for (int x = 0; x + 1 < kFrame.width; ++x) {
      const cv::Vec2f p = uv(y, x);
      if (std::isnan(p[0])) continue;
      for (const cv::Point d : {cv::Point(1, 0), cv::Point(0, 1), cv::Point(1, 1)}) {
        const cv::Vec2f q = uv(y + d.y, x + d.x);
        if (!std::isnan(q[0])) out.worstStep = std::max(out.worstStep, cv::norm(p - q));
      }
    }
  }
  return out;
}

TEST(MeshEditor, GrowthAppendsNodesThatContinueTheTexture) {
  std::vector<cv::Point2f> keys;
  Mesh mesh = trackedMesh(keys);
  const Mesh before = mesh;
  const std::vector<cv::Point2f> keysBefore = keys;
  const cv::Mat1b region = disc(kCurrentCentre, kKeyRadius * 1.05 + 18.0);  // 18 px of new surface
  MeshEditReport report;
  ASSERT_TRUE(MeshEditor().edit(region, {0, 0}, mesh, keys, report));
  EXPECT_TRUE(report.changed);
  EXPECT_GT(report.added, 30);
  EXPECT_EQ(int(mesh.size()), int(before.size()) + report.added - report.removed);
  EXPECT_GT(mesh.triangles.size(), before.triangles.size());
  const Invariants inv = checkInvariants(mesh, keys, region);
  EXPECT_LE(inv.worstUncovered, 3.0)
      << "at " << inv.where;  // appendDistance (2 px) + the distance convention
  EXPECT_GT(checkSurvivors(before, keysBefore, mesh, keys), int(before.size()) * 3 / 4);

  // New nodes: key position through the current -> key map, uv continuing the old field.
  const std::map<int, size_t> old = byId(before);
  const cv::Matx23d toKey = invert(kToCurrent);
  int fresh = 0;
  for (size_t i = 0; i < mesh.size(); ++i) {
    if (old.count(mesh.ids[i])) continue;
    ++fresh;
    EXPECT_GE(mesh.ids[i], before.nextId);
    EXPECT_LT(cv::norm(cv::Point2d(keys[i]) - apply(toKey, mesh.positions[i])), 1e-2);
    EXPECT_LT(cv::norm(cv::Point2d(mesh.uvs[i]) - uvOfKey(keys[i])), 1e-2);
    // Outside the key frame's region: the texture patch comes from beyond its boundary.
    EXPECT_GT(cv::norm(cv::Point2d(keys[i]) - kKeyCentre), kKeyRadius - 1.0);
  }
  EXPECT_EQ(fresh, report.added);
  // source maps every result node to its input node (or -1 for a new one).
  ASSERT_EQ(report.source.size(), mesh.size());
  for (size_t i = 0; i < mesh.size(); ++i) {
    if (report.source[i] < 0) {
      EXPECT_FALSE(old.count(mesh.ids[i]));
    } else {
      EXPECT_EQ(before.ids[report.source[i]], mesh.ids[i]);
    }
  }

  // No jump across the old / new boundary: the interpolated field is the affine one.
  const UvField field = uvField(mesh);
  EXPECT_LT(field.worstError, 0.05);
  EXPECT_LT(field.worstStep, 2.0);
  // The whole new surface is meshed, up to the outline.
  int covered = 0, total = 0;
  for (int y = 0; y < kFrame.height; ++y)
    for (int x = 0; x < kFrame.width; ++x)
      if (region(y, x)) ++total;
  for (const cv::Vec3i& t : mesh.triangles)
    covered += int(std::lround(Mesh::signedArea(mesh.positions, t)));
  EXPECT_GT(covered, 0.97 * total);
}

TEST(MeshEditor, ShrinkDeletesNodesOutsideTheRegion) {
  std::vector<cv::Point2f> keys;
  Mesh mesh = trackedMesh(keys);
  const Mesh before = mesh;
  const std::vector<cv::Point2f> keysBefore = keys;
  const cv::Mat1b region = disc(kCurrentCentre, kKeyRadius * 1.05 - 14.0);
  MeshEditReport report;
  ASSERT_TRUE(MeshEditor().edit(region, {0, 0}, mesh, keys, report));
  EXPECT_TRUE(report.changed);
  EXPECT_GT(report.removed, 20);
  const Invariants inv = checkInvariants(mesh, keys, region);
  EXPECT_LE(inv.worstUncovered, 3.0) << "at " << inv.where;
  checkSurvivors(before, keysBefore, mesh, keys);
  // Every node is in the region or next to its edge (a survivor may stick out a little while its
  // triangles stay >= 90% covered).

  for (const cv::Point2f& p : mesh.positions)
    EXPECT_LE(std::hypot(p.x - kCurrentCentre.x, p.y - kCurrentCentre.y),
              kKeyRadius * 1.05 - 14.0 + 3.0);
  EXPECT_LT(uvField(mesh).worstError, 0.05);
}

TEST(MeshEditor, MovedRegionGrowsOnOneSideAndShrinksOnTheOther) {
  std::vector<cv::Point2f> keys;
  Mesh mesh = trackedMesh(keys);
  const Mesh before = mesh;
  const std::vector<cv::Point2f> keysBefore = keys;
  const cv::Mat1b region = disc(kCurrentCentre + cv::Point2d(15.0, 3.0), kKeyRadius * 1.05);
  MeshEditReport report;
  ASSERT_TRUE(MeshEditor().edit(region, {0, 0}, mesh, keys, report));
  EXPECT_GT(report.added, 5);
  EXPECT_GT(report.removed, 5);
  const Invariants inv = checkInvariants(mesh, keys, region);
  EXPECT_LE(inv.worstUncovered, 3.0) << "at " << inv.where;
  checkSurvivors(before, keysBefore, mesh, keys);
  const UvField field = uvField(mesh);
  EXPECT_LT(field.worstError, 0.05);
  EXPECT_LT(field.worstStep, 2.0);
}

TEST(MeshEditor, RepeatedSmallGrowthKeepsTheSpacing) {
  // The object turns out of view a few px per frame: each edit appends a little, and the old
  // outline nodes it passes are thinned, so the node count follows the area, not the steps.
  std::vector<cv::Point2f> keys;
  Mesh mesh = trackedMesh(keys);
  double radius = kKeyRadius * 1.05;
  for (int step = 0; step < 8; ++step) {
    radius += 3.0;
    const cv::Mat1b region = disc(kCurrentCentre, radius);
    MeshEditReport report;
    ASSERT_TRUE(MeshEditor().edit(region, {0, 0}, mesh, keys, report));
    const Invariants inv = checkInvariants(mesh, keys, region);
    EXPECT_LE(inv.worstUncovered, 3.0) << "step " << step;
    const UvField field = uvField(mesh);
    EXPECT_LT(field.worstError, 0.05) << "step " << step;
    EXPECT_LT(field.worstStep, 2.0) << "step " << step;
  }
  Mesh fresh;
  ASSERT_TRUE(MeshBuilder(MeshOptions{})
                  .build(cv::Mat1b(kFrame, 128), disc(kCurrentCentre, radius), fresh));
  EXPECT_LT(mesh.size(), fresh.size() * 3 / 2) << "built from scratch: " << fresh.size();
}

TEST(MeshEditor, UnchangedRegionLeavesTheMeshAlone) {
  std::vector<cv::Point2f> keys;
  Mesh mesh = trackedMesh(keys, /*moved=*/false);
  const Mesh before = mesh;
  MeshEditReport report;
  ASSERT_TRUE(MeshEditor().edit(disc(kKeyCentre, kKeyRadius), {0, 0}, mesh, keys, report));
  EXPECT_FALSE(report.changed);
  ASSERT_EQ(report.source.size(), mesh.size());
  EXPECT_EQ(report.source.back(), int(mesh.size()) - 1);
  EXPECT_EQ(report.added, 0);

  EXPECT_EQ(report.removed, 0);
  EXPECT_EQ(mesh.positions, before.positions);
  EXPECT_EQ(mesh.triangles, before.triangles);
}

TEST(MeshEditor, RegionThroughAnOriginOffset) {
  std::vector<cv::Point2f> keys;
  Mesh a = trackedMesh(keys);
  std::vector<cv::Point2f> keysB = keys;
  Mesh b = a;
  const cv::Mat1b region = disc(kCurrentCentre, kKeyRadius * 1.05 + 18.0);
  const cv::Rect box(40, 20, 260, 200);
  MeshEditReport ra, rb;
  ASSERT_TRUE(MeshEditor().edit(region, {0, 0}, a, keys, ra));
  ASSERT_TRUE(MeshEditor().edit(region(box).clone(), box.tl(), b, keysB, rb));
  EXPECT_EQ(ra.added, rb.added);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.triangles, b.triangles);
}

TEST(MeshEditor, RejectsMismatchedInput) {
  std::vector<cv::Point2f> keys;
  Mesh mesh = trackedMesh(keys);
  keys.pop_back();
  MeshEditReport report;
  EXPECT_FALSE(MeshEditor().edit(disc(kCurrentCentre, 60), {0, 0}, mesh, keys, report));
  keys.emplace_back();
  EXPECT_FALSE(MeshEditor().edit(cv::Mat1b(), {0, 0}, mesh, keys, report));
}

// Two cushions (or a shirt on both sides of a tie): a key mesh in two parts, both growing. Each
// part's outline gets nodes and the new surface continues its texture; a speck the cut left
// far from both gets none.
TEST(MeshEditor, EveryPartOfTheRegionGrows) {
  const cv::Point2d centres[2] = {{90.0, 120.0}, {225.0, 120.0}};
  const double radii[2] = {45.0, 40.0};  // the second is the smaller
  cv::Mat1b key = disc(centres[0], radii[0]) | disc(centres[1], radii[1]);
  Mesh mesh;
  ASSERT_TRUE(MeshBuilder(MeshOptions{}).build(cv::Mat1b(kFrame, 128), key, mesh));
  std::vector<cv::Point2f> keys = mesh.positions;
  for (size_t i = 0; i < mesh.size(); ++i) {
    mesh.uvs[i] = cv::Point2f(uvOfKey(keys[i]));
    mesh.positions[i] = cv::Point2f(apply(kToCurrent, keys[i]));
  }
  const Mesh before = mesh;
  const std::vector<cv::Point2f> keysBefore = keys;
  cv::Mat1b region = cv::Mat1b::zeros(kFrame);
  cv::Point2d moved[2];
  for (int k = 0; k < 2; ++k) {
    moved[k] = apply(kToCurrent, centres[k]);
    region |= disc(moved[k], radii[k] * 1.05 + 12.0);
  }
  region(cv::Rect(150, 225, 3, 3)).setTo(255);  // a speck of the cut
  MeshEditReport report;
  ASSERT_TRUE(MeshEditor().edit(region, {0, 0}, mesh, keys, report));
  ASSERT_TRUE(report.changed);
  const Invariants inv = checkInvariants(mesh, keys, region);
  EXPECT_LE(inv.worstUncovered, 3.0) << "at " << inv.where;
  EXPECT_GT(checkSurvivors(before, keysBefore, mesh, keys), int(before.size()) / 2);
  const UvField field = uvField(mesh);
  EXPECT_LT(field.worstError, 0.05);
  EXPECT_LT(field.worstStep, 2.0);
  int added[2] = {0, 0};
  const std::map<int, size_t> old = byId(before);
  for (size_t i = 0; i < mesh.size(); ++i) {
    EXPECT_GT(cv::norm(cv::Point2d(mesh.positions[i]) - cv::Point2d(151, 226)), 10.0);
    if (old.count(mesh.ids[i])) continue;
    for (int k = 0; k < 2; ++k)
      added[k] += cv::norm(cv::Point2d(mesh.positions[i]) - moved[k]) < radii[k] * 1.05 + 13.0;
  }
  // The outline of each grown part, 12 px out, is 2 pi r / 16 nodes or so.
  EXPECT_GT(added[0], 15);
  EXPECT_GT(added[1], 15);
}

}  // namespace
}  // namespace retexture
