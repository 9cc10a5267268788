// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests for Mesh and MeshBuilder: orientation, inside-ness, coverage, node placement.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "mesh/mesh.hpp"
#include "mesh/mesh_builder.hpp"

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

cv::Mat1b flatLuma() { return cv::Mat1b(kFrame, 128); }

// Independent point-in-triangle test at pixel centres: inside, or on an edge whose direction
// makes the point fall inside after a nudge towards (-1, -1e-6).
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

// Per-pixel count of the triangles owning each pixel centre.
cv::Mat1i ownership(const Mesh& mesh, cv::Size size, std::vector<cv::Vec2i>* perTriangle) {
  cv::Mat1i count = cv::Mat1i::zeros(size);
  for (const cv::Vec3i& t : mesh.triangles) {
    const cv::Point2f a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    const cv::Rect box = cv::boundingRect(std::vector<cv::Point2f>{a, b, c});
    int total = 0, owned = 0;
    for (int y = box.y; y < box.y + box.height; ++y) {
      for (int x = box.x; x < box.x + box.width; ++x) {
        if (!cv::Rect({}, size).contains({x, y}) || !owns(a, b, c, {double(x), double(y)})) continue;
        ++count(y, x);
        ++total;
        owned += x >= 0;
      }
    }
    if (perTriangle) perTriangle->emplace_back(total, owned);
  }
  return count;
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

double distance(cv::Point2f a, cv::Point2f b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Checks every invariant MeshBuilder promises; `flat` adds the triangle-size bound.
void expectValidMesh(const Mesh& mesh, const cv::Mat1b& mask, int s, bool flat) {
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

  // Triangles: valid indices, counter-clockwise, centroid inside, >= 90% of owned pixels inside.
  std::vector<int> uses(n, 0);
  double longestEdge = 0;
  for (const cv::Vec3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_GE(t[k], 0);
      ASSERT_LT(t[k], static_cast<int>(n));
      ++uses[t[k]];
      longestEdge = std::max(longestEdge, distance(mesh.positions[t[k]], mesh.positions[t[(k + 1) % 3]]));
    }
    EXPECT_GT(Mesh::signedArea(mesh.positions, t), 0.25);
    const cv::Point2f centroid = (mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3;
    EXPECT_TRUE(mask(cvRound(centroid.y), cvRound(centroid.x))) << "centroid " << centroid;
  }
  for (size_t i = 0; i < n; ++i) EXPECT_GT(uses[i], 0) << "unused node " << i;
  if (flat) EXPECT_LE(longestEdge, 2.5 * s);

  std::vector<cv::Vec2i> perTriangle;
  cv::Mat1i count = ownership(mesh, mask.size(), &perTriangle);
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const cv::Vec3i& t = mesh.triangles[i];
    int inside = 0;
    const cv::Point2f a = mesh.positions[t[0]], b = mesh.positions[t[1]], c = mesh.positions[t[2]];
    const cv::Rect box = cv::boundingRect(std::vector<cv::Point2f>{a, b, c});
    for (int y = box.y; y < box.y + box.height; ++y)
      for (int x = box.x; x < box.x + box.width; ++x)
        if (owns(a, b, c, {double(x), double(y)}) && mask(y, x)) ++inside;
    EXPECT_GE(inside * 10, perTriangle[i][0] * 9) << "triangle " << i << " leaves the region";
  }

  // Coverage: every pixel more than 2 px inside is owned by exactly one triangle; none by two.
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

  // Nodes: unique positions, boundary ones on the outline, interior ones inside.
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

  // Boundary nodes in outline order: gaps about s, none much longer.
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  ASSERT_EQ(contours.size(), 1u);
  std::map<std::pair<int, int>, size_t> order;
  for (size_t i = contours[0].size(); i-- > 0;) order[{contours[0][i].x, contours[0][i].y}] = i;
  std::vector<std::pair<size_t, cv::Point2f>> outline;
  for (size_t i = 0; i < n; ++i) {
    if (!mesh.onBoundary[i]) continue;
    auto it = order.find({cvRound(mesh.positions[i].x), cvRound(mesh.positions[i].y)});
    ASSERT_NE(it, order.end()) << "boundary node not on the outer contour: " << mesh.positions[i];
    outline.emplace_back(it->second, mesh.positions[i]);
  }
  std::sort(outline.begin(), outline.end(), [](auto& a, auto& b) { return a.first < b.first; });
  ASSERT_GE(outline.size(), 3u);
  const double perimeter = cv::arcLength(contours[0], true);
  double maxGap = 0;
  for (size_t i = 0; i < outline.size(); ++i)
    maxGap = std::max(maxGap, double(distance(outline[i].second, outline[(i + 1) % outline.size()].second)));
  EXPECT_LE(maxGap, 1.6 * s);
  EXPECT_GE(outline.size(), perimeter / (1.6 * s));
  EXPECT_LE(outline.size(), perimeter / (0.4 * s));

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

// Non-boundary nodes closer than `minimum` to another non-boundary node.
int closeInteriorPairs(const Mesh& mesh, double minimum) {
  int close = 0;
  for (size_t i = 0; i < mesh.size(); ++i)
    for (size_t j = i + 1; j < mesh.size(); ++j)
      close += !mesh.onBoundary[i] && !mesh.onBoundary[j] &&
               distance(mesh.positions[i], mesh.positions[j]) < minimum;
  return close;
}

struct Shape {
  const char* name;
  cv::Mat1b (*make)();
};

const Shape kShapes[] = {{"disc", disc},           {"ellipse", ellipse}, {"rotatedRect", rotatedRect},
                         {"lShape", lShape},       {"notchedBlob", notchedBlob}};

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
  for (cv::Point2f p : {cv::Point2f(0, 0), {10, 0}, {10, 10}, {0, 10}, {20, 5}}) mesh.addNode(p, false);
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 4, 2}};
  const auto rings = mesh.oneRings();
  EXPECT_EQ(rings[0], (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(rings[1], (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(rings[2], (std::vector<int>{0, 1, 3, 4}));
  EXPECT_EQ(rings[3], (std::vector<int>{0, 2}));
  EXPECT_EQ(rings[4], (std::vector<int>{1, 2}));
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
      if (!mesh.onBoundary[i] && std::abs(mesh.positions[i].x - 202.5f) < 1.0f) found.push_back(mesh.positions[i]);
    return found;
  };
  const auto edgeNodes = onEdge(withEdge);
  // The edge crosses the disc over ~195 px; minus s/2 at both ends, nodes every ~s/2 along it.
  EXPECT_GE(edgeNodes.size(), 180u / s);
  EXPECT_TRUE(onEdge(flat).empty());
  for (size_t i = 0; i < edgeNodes.size(); ++i)
    for (size_t j = i + 1; j < edgeNodes.size(); ++j) EXPECT_GE(distance(edgeNodes[i], edgeNodes[j]), s / 2.0);
  expectValidMesh(withEdge, disc(), s, false);
}

TEST(MeshBuilderTest, InteriorNodesOfConvexRegionsKeepHalfTheSpacing) {
  for (const Shape& shape : {kShapes[0], kShapes[1], kShapes[2]}) {
    SCOPED_TRACE(shape.name);
    Mesh mesh;
    ASSERT_TRUE(MeshBuilder(MeshOptions{}).build(texturedLuma(), shape.make(), mesh).ok());
    EXPECT_EQ(closeInteriorPairs(mesh, 8.0), 0);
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
    EXPECT_NE(std::find(mesh.positions.begin(), mesh.positions.end(), corner), mesh.positions.end()) << corner;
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
  EXPECT_FALSE(builder.build(flatLuma(), line, mesh).ok());

  status = builder.build(cv::Mat1b(100, 100, uint8_t(0)), disc(), mesh);
  EXPECT_FALSE(status.ok());
  EXPECT_NE(status.message().find("100x100"), std::string::npos) << status.message();
}

}  // namespace
}  // namespace retexture
