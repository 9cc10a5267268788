// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests for Mesh and MeshBuilder: orientation, inside-ness, coverage, node placement.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "mesh/mesh.hpp"
#include "mesh/mesh_builder.hpp"
#include "mesh/node_rings.hpp"

namespace retexture {
namespace {

const cv::Size kFrame(360, 280);

cv::Mat1b disc() {
  cv::Mat1b m = cv::Mat1b::zeros(kFrame);
  cv::circle(m, {180, 140}, 100, 255, cv::FILLED);
  return m;
}

cv::Mat1b ellipse() {
  cv::Mat1b m = cv::Mat1b::zeros(kFrame);
  cv::ellipse(m, {180, 140}, {130, 70}, 30, 0, 360, 255, cv::FILLED);
  return m;
}

cv::Mat1b rotatedRect() {
  cv::Mat1b m = cv::Mat1b::zeros(kFrame);
  cv::Point2f corners[4];
  cv::RotatedRect({180, 140}, {200, 110}, 25).points(corners);
  std::vector<cv::Point> poly;
  for (const cv::Point2f& c : corners) poly.emplace_back(cvRound(c.x), cvRound(c.y));
  cv::fillConvexPoly(m, poly, 255);
  return m;
}

cv::Mat1b lShape() {
  cv::Mat1b m = cv::Mat1b::zeros(kFrame);
  cv::rectangle(m, cv::Rect(60, 40, 70, 200), 255, cv::FILLED);
  cv::rectangle(m, cv::Rect(60, 170, 240, 70), 255, cv::FILLED);
  return m;
}

// A disc with a narrow slot cut from its rim towards the centre and a wide wedge notch.
cv::Mat1b notchedBlob() {
  cv::Mat1b m = cv::Mat1b::zeros(kFrame);
  cv::circle(m, {180, 140}, 110, 255, cv::FILLED);
  cv::rectangle(m, cv::Rect(174, 25, 12, 80), 0, cv::FILLED);
  const std::vector<cv::Point> wedge = {{180, 150}, {320, 200}, {320, 100}};
  cv::fillConvexPoly(m, wedge, 0);
  return m;
}

// Teeth 3-12 px wide, 1-6 px apart, hanging from a bar: Delaunay over outline samples s apart
// bridges the gaps, so this needs the outline recovery.
cv::Mat1b comb() {
  cv::Mat1b m = cv::Mat1b::zeros(kFrame);
  cv::rectangle(m, cv::Rect(30, 30, 300, 40), 255, cv::FILLED);
  int x = 34;
  for (int i = 0; x < 320; ++i) {
    const int width = 3 + (i * 5) % 10, gap = 1 + (i * 3) % 6;
    cv::rectangle(m, cv::Rect(x, 70, width, 60 + (i * 37) % 150), 255, cv::FILLED);
    x += width + gap;
  }
  return m;
}

// A disc with a round hole and a small square one.
cv::Mat1b holedDisc() {
  cv::Mat1b m = cv::Mat1b::zeros(kFrame);
  cv::circle(m, {180, 140}, 110, 255, cv::FILLED);
  cv::circle(m, {150, 120}, 30, 0, cv::FILLED);
  m(cv::Rect(220, 170, 4, 4)) = 0;
  return m;
}

// A disc with 1 px diagonal cracks (8-connected across, so each is a row of pinholes).
cv::Mat1b crackedDisc() {
  cv::Mat1b m = cv::Mat1b::zeros(kFrame);
  cv::circle(m, {180, 140}, 110, 255, cv::FILLED);
  cv::line(m, {200, 150}, {260, 210}, 0, 1);
  cv::line(m, {120, 60}, {60, 130}, 0, 1);
  return m;
}

// Random grey blocks: many strong edges for Canny.
cv::Mat1b texturedLuma() {
  cv::Mat1b luma(kFrame);
  cv::RNG rng(7);
  for (int y = 0; y < luma.rows; y += 11) {
    for (int x = 0; x < luma.cols; x += 13) {
      luma(cv::Rect(x, y, 13, 11) & cv::Rect({}, kFrame)) = rng.uniform(30, 225);
    }
  }
  return luma;
}

cv::Mat1b flatLuma() {
  return cv::Mat1b(kFrame, 128);
}

// Independent point-in-triangle test at pixel centres: strictly inside, or on an edge such that
// a nudge towards (-1, -1e-6) moves the point inside (a consistent half-open tie rule).
bool owns(const cv::Point2f& a, const cv::Point2f& b, const cv::Point2f& c, cv::Point2d p) {
  const cv::Point2d v[3] = {a, b, c};
  for (int k = 0; k < 3; ++k) {
    const cv::Point2d e = v[(k + 1) % 3] - v[k];
    const double side = e.x * (p.y - v[k].y) - e.y * (p.x - v[k].x);
    if (side < 0) return false;
    if (side == 0 && e.x * -1e-6 - e.y * -1.0 <= 0) return false;
  }
  return true;
}

// Pixel centres owned by triangle t.
std::vector<cv::Point> ownedPixels(const Mesh& mesh, const cv::Vec3i& t, cv::Size size) {
  const cv::Point2f a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
  const cv::Rect box =
      cv::boundingRect(std::vector<cv::Point2f>{a, b, c}) & cv::Rect(cv::Point(), size);
  std::vector<cv::Point> pixels;
  for (int y = box.y; y < box.y + box.height; ++y)
    for (int x = box.x; x < box.x + box.width; ++x)
      if (owns(a, b, c, {double(x), double(y)})) pixels.emplace_back(x, y);
  return pixels;
}

bool onOutline(const cv::Mat1b& mask, cv::Point p) {
  if (!cv::Rect({}, mask.size()).contains(p) || !mask(p)) return false;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const cv::Point q = p + cv::Point(dx, dy);
      if (!cv::Rect({}, mask.size()).contains(q) || !mask(q)) return true;
    }
  }
  return false;
}

double distance(cv::Point2f a, cv::Point2f b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

// Boundary nodes must sit on the outline (outer contour or a hole's) about s apart along it.
void expectOutlineSampling(const Mesh& mesh, const cv::Mat1b& mask, int s, double densest) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  // pixel -> (loop, index) for every loop through it (a pixel may be on two loops)
  std::multimap<std::pair<int, int>, std::pair<size_t, size_t>> where;
  double perimeter = 0;
  for (size_t loop = 0; loop < contours.size(); ++loop) {
    perimeter += cv::arcLength(contours[loop], true);
    for (size_t i = 0; i < contours[loop].size(); ++i)
      where.insert({{contours[loop][i].x, contours[loop][i].y}, {loop, i}});
  }
  std::vector<std::vector<std::pair<size_t, cv::Point2f>>> perLoop(contours.size());
  size_t total = 0;
  for (size_t i = 0; i < mesh.size(); ++i) {
    if (!mesh.onBoundary[i]) continue;
    const cv::Point2f p = mesh.positions[i];
    const auto [first, last] = where.equal_range({cvRound(p.x), cvRound(p.y)});
    ASSERT_NE(first, last) << "boundary node not on a contour: " << p;
    std::set<size_t> loops;
    for (auto it = first; it != last; ++it) {
      if (loops.insert(it->second.first).second)
        perLoop[it->second.first].emplace_back(it->second.second, p);
    }
    ++total;
  }
  double maxGap = 0;
  for (auto& loop : perLoop) {
    std::sort(loop.begin(), loop.end(), [](auto& a, auto& b) { return a.first < b.first; });
    for (size_t i = 0; i < loop.size(); ++i)
      maxGap =
          std::max(maxGap, double(distance(loop[i].second, loop[(i + 1) % loop.size()].second)));
  }
  EXPECT_LE(maxGap, 1.6 * s);
  EXPECT_GE(total, perimeter / (1.6 * s));
  EXPECT_LE(total, perimeter / (densest * s));
}

// Checks every invariant MeshBuilder promises; `flat` adds the triangle-size bound.
void expectValidMesh(const Mesh& mesh, const cv::Mat1b& mask, int s, bool flat,
                     double densestOutline = 0.4) {
  ASSERT_FALSE(mesh.empty());
  const size_t n = mesh.size();
  ASSERT_EQ(mesh.uvs.size(), n);
  ASSERT_EQ(mesh.ids.size(), n);
  ASSERT_EQ(mesh.onBoundary.size(), n);
  EXPECT_EQ(mesh.nextId, static_cast<int>(n));
  for (size_t i = 0; i < n; ++i) {
    EXPECT_EQ(mesh.ids[i], static_cast<int>(i));
    EXPECT_EQ(mesh.uvs[i], cv::Point2f(0, 0));
  }

  // Triangles: valid indices, counter-clockwise, centroid inside, >= 90% of owned pixels inside;
  // no pixel centre owned twice, and every one more than 2 px inside owned once.
  std::vector<int> uses(n, 0);
  double longestEdge = 0;
  cv::Mat1i count = cv::Mat1i::zeros(mask.size());
  for (const cv::Vec3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(t[k], 0);
      ASSERT_LT(t[k], static_cast<int>(n));
      ++uses[t[k]];
      longestEdge =
          std::max(longestEdge, distance(mesh.positions[t[k]], mesh.positions[t[(k + 1) % 3]]));
    }
    EXPECT_GE(Mesh::signedArea(mesh.positions, t), 0.5);
    const cv::Point2f centroid =
        (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3;
    EXPECT_TRUE(mask(cvRound(centroid.y), cvRound(centroid.x))) << "centroid " << centroid;
    int inside = 0;
    const std::vector<cv::Point> pixels = ownedPixels(mesh, t, mask.size());
    for (const cv::Point& p : pixels) {
      ++count(p);
      inside += mask(p) != 0;
    }
    EXPECT_GE(inside * 10, static_cast<int>(pixels.size()) * 9) << "triangle leaves the region";
  }
  for (size_t i = 0; i < n; ++i) EXPECT_GT(uses[i], 0) << "unused node " << i;
  if (flat) {
    EXPECT_LE(longestEdge, 2.5 * s);
  }
  cv::Mat1f dist;
  cv::distanceTransform(mask, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  int uncovered = 0, overlapped = 0;
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      overlapped += count(y, x) > 1;
      uncovered += dist(y, x) > 2 && count(y, x) != 1;
    }
  }
  EXPECT_EQ(uncovered, 0);
  EXPECT_EQ(overlapped, 0);

  // Nodes: unique integer positions, boundary ones on the outline, interior ones inside.
  std::set<std::pair<float, float>> seen;
  for (size_t i = 0; i < n; ++i) {
    const cv::Point2f p = mesh.positions[i];
    EXPECT_TRUE(seen.insert({p.x, p.y}).second) << "duplicate node at " << p;
    EXPECT_EQ(p.x, std::round(p.x));
    EXPECT_EQ(p.y, std::round(p.y));
    const cv::Point q(cvRound(p.x), cvRound(p.y));
    if (mesh.onBoundary[i]) {
      EXPECT_TRUE(onOutline(mask, q)) << "boundary node off the outline at " << p;
    } else {
      EXPECT_TRUE(mask(q)) << "interior node outside at " << p;
    }
  }
  expectOutlineSampling(mesh, mask, s, densestOutline);

  // One-rings: symmetric, sorted, no self loops, every triangle edge present.
  const auto rings = mesh.oneRings();
  ASSERT_EQ(rings.size(), n);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_TRUE(std::is_sorted(rings[i].begin(), rings[i].end()));
    EXPECT_TRUE(std::adjacent_find(rings[i].begin(), rings[i].end()) == rings[i].end());
    for (int j : rings[i]) {
      EXPECT_NE(j, static_cast<int>(i));
      EXPECT_TRUE(std::binary_search(rings[j].begin(), rings[j].end(), static_cast<int>(i)));
    }
  }
  for (const cv::Vec3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k)
      EXPECT_TRUE(std::binary_search(rings[t[k]].begin(), rings[t[k]].end(), t[(k + 1) % 3]));
}

struct Shape {
  const char* name;
  cv::Mat1b (*make)();
};

const Shape kShapes[] = {
    {"disc", disc},     {"ellipse", ellipse},         {"rotatedRect", rotatedRect},
    {"lShape", lShape}, {"notchedBlob", notchedBlob}, {"holedDisc", holedDisc}};

TEST(MeshTest, AddNodeAssignsIndicesAndIds) {
  Mesh mesh;
  EXPECT_EQ(mesh.addNode({1, 2}, true), 0);
  EXPECT_EQ(mesh.addNode({3, 4}, false, {5, 6}), 1);
  ASSERT_EQ(mesh.size(), 2u);
  EXPECT_EQ(mesh.ids, (std::vector<int>{0, 1}));
  EXPECT_EQ(mesh.nextId, 2);
  EXPECT_EQ(mesh.onBoundary, (std::vector<uint8_t>{1, 0}));
  EXPECT_EQ(mesh.uvs[1], cv::Point2f(5, 6));
  EXPECT_EQ(mesh.positions[1], cv::Point2f(3, 4));
  EXPECT_TRUE(mesh.empty());  // no triangle yet
}

TEST(MeshTest, SignedAreaIsPositiveForCounterClockwiseInImageCoordinates) {
  const std::vector<cv::Point2f> p = {{0, 0}, {4, 0}, {0, 2}};
  EXPECT_DOUBLE_EQ(Mesh::signedArea(p, {0, 1, 2}), 4.0);
  EXPECT_DOUBLE_EQ(Mesh::signedArea(p, {0, 2, 1}), -4.0);
}

TEST(MeshTest, OneRingsAndIncidentTriangles) {
  Mesh mesh;
  for (cv::Point2f p : {cv::Point2f(0, 0), {10, 0}, {10, 10}, {0, 10}, {20, 5}})
    mesh.addNode(p, false);
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 4, 2}};
  const auto rings = mesh.oneRings();
  EXPECT_EQ(rings[0], (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(rings[1], (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(rings[2], (std::vector<int>{0, 1, 3, 4}));
  EXPECT_EQ(rings[3], (std::vector<int>{0, 2}));
  EXPECT_EQ(rings[4], (std::vector<int>{1, 2}));
  // The same rings, back to back.
  const NodeRings table(rings);
  ASSERT_EQ(table.nodes(), 5);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(table.size(i), static_cast<int>(rings[i].size())) << i;
    EXPECT_EQ(std::vector<int>(table.begin(i), table.end(i)), rings[i]) << i;
    if (i > 0) {
      EXPECT_EQ(table.begin(i), table.end(i - 1));
    }
  }
  EXPECT_EQ(NodeRings().nodes(), 0);
  const auto incident = mesh.incidentTriangles();
  EXPECT_EQ(incident[0], (std::vector<int>{0, 1}));
  EXPECT_EQ(incident[2], (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(incident[4], (std::vector<int>{2}));
}

TEST(MeshBuilderTest, TexturedRegionsGiveValidMeshes) {
  const int s = 16;
  for (const Shape& shape : kShapes) {
    SCOPED_TRACE(shape.name);
    const cv::Mat1b mask = shape.make();
    Mesh mesh;
    const Status status = MeshBuilder(MeshOptions{}).build(texturedLuma(), mask, mesh);
    ASSERT_TRUE(status.ok()) << status.message();
    expectValidMesh(mesh, mask, s, false);
  }
}

TEST(MeshBuilderTest, FlatRegionsGiveValidMeshesOfAboutTheSpacing) {
  for (int s : {8, 16, 24}) {
    for (const Shape& shape : kShapes) {
      SCOPED_TRACE(std::string(shape.name) + " s=" + std::to_string(s));
      const cv::Mat1b mask = shape.make();
      MeshOptions options;
      options.spacing = s;
      Mesh mesh;
      const Status status = MeshBuilder(options).build(flatLuma(), mask, mesh);
      ASSERT_TRUE(status.ok()) << status.message();
      expectValidMesh(mesh, mask, s, true);
      // Fill nodes about s apart: the node count is close to region area / s^2.
      const double expected = cv::countNonZero(mask) / double(s * s);
      EXPECT_GT(mesh.size(), 0.7 * expected);
      EXPECT_LT(mesh.size(), 2.0 * expected);
    }
  }
}

TEST(MeshBuilderTest, NarrowTeethAndGapsAreCovered) {
  for (int s : {8, 16, 32}) {
    SCOPED_TRACE("s=" + std::to_string(s));
    MeshOptions options;
    options.spacing = s;
    for (const cv::Mat1b& luma : {flatLuma(), texturedLuma()}) {
      Mesh mesh;
      const Status status = MeshBuilder(options).build(luma, comb(), mesh);
      ASSERT_TRUE(status.ok()) << status.message();
      // The outline is refined where teeth are narrower than s: allow a denser outline.
      expectValidMesh(mesh, comb(), s, false, 0.05);
    }
  }
}

TEST(MeshBuilderTest, CracksAreCovered) {
  for (int s : {8, 16, 32}) {
    SCOPED_TRACE("s=" + std::to_string(s));
    MeshOptions options;
    options.spacing = s;
    Mesh mesh;
    const Status status = MeshBuilder(options).build(flatLuma(), crackedDisc(), mesh);
    ASSERT_TRUE(status.ok()) << status.message();
    expectValidMesh(mesh, crackedDisc(), s, false, 0.05);  // pinholes are outline too
  }
}

TEST(MeshBuilderTest, CannyNodesFollowEdgesAndKeepHalfTheSpacing) {
  const int s = 16;
  cv::Mat1b step = flatLuma();
  step(cv::Rect(203, 0, kFrame.width - 203, kFrame.height)) = 220;  // vertical edge at x = 202.5
  Mesh withEdge, flat;
  ASSERT_TRUE(MeshBuilder(MeshOptions{}).build(step, disc(), withEdge).ok());
  ASSERT_TRUE(MeshBuilder(MeshOptions{}).build(flatLuma(), disc(), flat).ok());
  auto onEdge = [](const Mesh& mesh) {
    std::vector<cv::Point2f> found;
    for (size_t i = 0; i < mesh.size(); ++i)
      if (!mesh.onBoundary[i] && std::abs(mesh.positions[i].x - 202.5f) < 1.0f)
        found.push_back(mesh.positions[i]);
    return found;
  };
  const auto edgeNodes = onEdge(withEdge);
  // The edge crosses the disc over ~195 px; minus s/2 at both ends, nodes every ~s/2 along it.
  EXPECT_GE(edgeNodes.size(), 180u / s);
  EXPECT_TRUE(onEdge(flat).empty());
  for (size_t i = 0; i < edgeNodes.size(); ++i)
    for (size_t j = i + 1; j < edgeNodes.size(); ++j)
      EXPECT_GE(distance(edgeNodes[i], edgeNodes[j]), s / 2.0);
  expectValidMesh(withEdge, disc(), s, false);
}

TEST(MeshBuilderTest, InteriorNodesKeepHalfTheSpacing) {
  const int s = 16;
  for (const Shape& shape : kShapes) {
    SCOPED_TRACE(shape.name);
    Mesh mesh;
    ASSERT_TRUE(MeshBuilder(MeshOptions{}).build(texturedLuma(), shape.make(), mesh).ok());
    int offLattice = 0, close = 0;
    for (size_t i = 0; i < mesh.size(); ++i) {
      if (mesh.onBoundary[i]) continue;
      const cv::Point2f p = mesh.positions[i];
      offLattice += int(p.x) % s != 0 || int(p.y) % s != 0;  // fill nodes sit on the s lattice
      for (size_t j = i + 1; j < mesh.size(); ++j)
        close += !mesh.onBoundary[j] && distance(p, mesh.positions[j]) < s / 2.0;
    }
    EXPECT_GT(offLattice, 40);  // Canny nodes exist
    EXPECT_EQ(close, 0);
  }
}

TEST(MeshBuilderTest, RegionOffsetInTheFrameKeepsFrameCoordinates) {
  cv::Mat1b mask = cv::Mat1b::zeros(kFrame);
  cv::rectangle(mask, cv::Rect(250, 180, 60, 50), 255, cv::FILLED);
  Mesh mesh;
  ASSERT_TRUE(MeshBuilder(MeshOptions{}).build(flatLuma(), mask, mesh).ok());
  expectValidMesh(mesh, mask, 16, true);
  // The four corners of the rectangle are nodes.
  for (cv::Point2f corner : {cv::Point2f(250, 180), {309, 180}, {309, 229}, {250, 229}})
    EXPECT_NE(std::find(mesh.positions.begin(), mesh.positions.end(), corner), mesh.positions.end())
        << corner;
}

// A shirt on both sides of a tie: two parts, one with a hole, 12 px apart, and a small third.
cv::Mat1b splitShirt() {
  cv::Mat1b m = cv::Mat1b::zeros(kFrame);
  cv::rectangle(m, cv::Rect(30, 40, 140, 200), 255, cv::FILLED);
  cv::circle(m, {90, 140}, 25, 0, cv::FILLED);  // a hole in the left part
  cv::rectangle(m, cv::Rect(182, 40, 140, 200), 255, cv::FILLED);
  cv::circle(m, {340, 20}, 10, 255, cv::FILLED);
  return m;
}

TEST(MeshBuilderTest, MeshesEveryPartWithItsHoles) {
  for (bool textured : {false, true}) {
    SCOPED_TRACE(textured ? "textured" : "flat");
    const cv::Mat1b mask = splitShirt();
    Mesh mesh;
    ASSERT_TRUE(
        MeshBuilder(MeshOptions{}).build(textured ? texturedLuma() : flatLuma(), mask, mesh).ok());
    // Every invariant over the union: each part covered up to its outline, its hole left out, no
    // triangle across the gap (>= 90% of every triangle is region).
    expectValidMesh(mesh, mask, 16, !textured);
    cv::Mat1i labels;
    const int parts = cv::connectedComponents(mask, labels, 8, CV_32S);
    ASSERT_EQ(parts, 4);
    std::vector<int> triangles(parts, 0);
    for (const cv::Vec3i& t : mesh.triangles) {
      const cv::Point2f g =
          (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3;
      std::set<int> of;  // the parts of its nodes: one
      for (int k = 0; k < 3; ++k)
        of.insert(labels(cvRound(mesh.positions[t[k]].y), cvRound(mesh.positions[t[k]].x)));
      EXPECT_EQ(of.size(), 1u);
      ++triangles[labels(cvRound(g.y), cvRound(g.x))];
    }
    for (int l = 1; l < parts; ++l) EXPECT_GT(triangles[l], 2) << "part " << l;
    EXPECT_EQ(triangles[0], 0);
  }
}

TEST(MeshBuilderTest, EmptyTinyOrMismatchedInputIsAnError) {
  const MeshBuilder builder{MeshOptions{}};
  Mesh mesh;
  cv::Mat1b empty = cv::Mat1b::zeros(kFrame);
  Status status = builder.build(flatLuma(), empty, mesh);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("empty"), std::string::npos) << status.message();
  EXPECT_TRUE(mesh.empty());

  cv::Mat1b dot = cv::Mat1b::zeros(kFrame);
  dot(50, 60) = 255;
  status = builder.build(flatLuma(), dot, mesh);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("small"), std::string::npos) << status.message();

  cv::Mat1b line = cv::Mat1b::zeros(kFrame);
  cv::line(line, {10, 10}, {100, 10}, 255);
  status = builder.build(flatLuma(), line, mesh);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("thin"), std::string::npos) << status.message();

  status = builder.build(cv::Mat1b(100, 100, uint8_t(0)), disc(), mesh);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("100x100"), std::string::npos) << status.message();

  MeshOptions bad;
  bad.spacing = 1;
  EXPECT_FALSE(MeshBuilder(bad).build(flatLuma(), disc(), mesh).ok());
}

}  // namespace
}  // namespace retexture
