// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests for the visibility stage: trimap, colour model, band graph cut (and reuse), feather.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "mesh/mesh.hpp"
#include "mesh/mesh_builder.hpp"
#include "mesh/mesh_editor.hpp"

#include "visibility/band_cut.hpp"
#include "visibility/color_model.hpp"
#include "visibility/feather.hpp"
#include "visibility/frame_colour.hpp"

#include "visibility/trimap.hpp"

namespace retexture {
namespace {

// ---------------------------------------------------------------- trimap on a 4x4 node grid

struct Grid {
  std::vector<cv::Point2f> positions;
  std::vector<cv::Vec3i> triangles;
  cv::Point2f origin{60.f, 50.f};
  float step = 20.f;
  cv::Point2f at(float i, float j) const { return origin + cv::Point2f(i * step, j * step); }
};

// 4x4 nodes, 3x3 cells, each cut by its (i, j)-(i+1, j+1) diagonal into counter-clockwise
// A = (i,j)(i+1,j)(i+1,j+1) and B = (i,j)(i+1,j+1)(i,j+1).
Grid grid() {
  Grid g;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) g.positions.push_back(g.at(float(i), float(j)));
  auto id = [](int i, int j) { return j * 4 + i; };
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      g.triangles.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      g.triangles.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  for (const cv::Vec3i& t : g.triangles) EXPECT_GT(Mesh::signedArea(g.positions, t), 0.0);
  return g;
}

uint8_t label(const Trimap& t, cv::Point2f p) {
  return t.at(cv::Point(cvRound(p.x), cvRound(p.y)));
}

// The paper's construction alone (no minimum depth, no vertex triangles).
TrimapOptions mirrorsOnly() {
  TrimapOptions options;
  options.minDepth = 0.f;
  options.vertexTriangles = false;
  return options;
}

TEST(Trimap, BandIsBoundaryTrianglesAndTheirMirrors) {
  const Grid g = grid();
  Trimap trimap;
  ASSERT_TRUE(trimap.build(g.positions, g.triangles, {200, 160}, mirrorsOnly()));
  // 12 boundary edges; B of cell (0, 2) and A of cell (2, 0) have two each: 10 triangles.
  EXPECT_EQ(trimap.boundaryTriangles, 10);
  EXPECT_EQ(trimap.vertexTriangles, 0);
  const auto centroid = [](cv::Point2f a, cv::Point2f b, cv::Point2f c) {
    return (a + b + c) / 3.f;
  };
  // Inside boundary triangle A of cell (1, 0) and inside its mirror across the top edge.
  EXPECT_EQ(label(trimap, centroid(g.at(1, 0), g.at(2, 0), g.at(2, 1))), Trimap::kUnknown);
  EXPECT_EQ(label(trimap, centroid(g.at(1, 0), g.at(2, 0), g.at(2, -1))), Trimap::kUnknown);
  // Mirror of B of cell (0, 1) across the left edge.
  EXPECT_EQ(label(trimap, centroid(g.at(0, 1), g.at(0, 2), g.at(-1, 2))), Trimap::kUnknown);
  // B of cell (1, 0) touches the outline at one vertex only: certain foreground.
  EXPECT_EQ(label(trimap, centroid(g.at(1, 0), g.at(2, 1), g.at(1, 1))), Trimap::kForeground);
  EXPECT_EQ(label(trimap, g.at(1.5f, 1.5f)), Trimap::kForeground);
  // Between two mirrors of the saw-tooth above the top edge: not in the band.
  EXPECT_EQ(label(trimap, g.at(1.2f, -0.8f)), Trimap::kBackground);
  EXPECT_EQ(label(trimap, g.at(-2.f, -1.5f)), Trimap::kBackground);
  EXPECT_EQ(label(trimap, g.at(5.f, 5.f)), Trimap::kBackground);
  // Convex corner (3, 0): the wedge between the two mirrors is filled.
  EXPECT_EQ(label(trimap, centroid(g.at(3, 0), g.at(3, -1), g.at(4, 0))), Trimap::kUnknown);
  // Area: 10 boundary + 12 mirror half-cells + 2 corner wedges = 12 cells (plus the raster's
  // inclusive edges).
  const double cell = g.step * g.step;
  EXPECT_GT(trimap.unknownPixels, 12 * cell);
  EXPECT_LT(trimap.unknownPixels, 12 * cell * 1.15);
  // The box holds everything drawn, with its margin.
  EXPECT_LE(trimap.box.x, cvFloor(g.at(-1, 0).x) - 2);
  EXPECT_GE(trimap.box.br().x, cvCeil(g.at(4, 0).x) + 2);
}

TEST(Trimap, MinimumDepthAlongTheOutline) {
  const Grid g = grid();
  Trimap trimap;
  ASSERT_TRUE(trimap.build(g.positions, g.triangles, {200, 160}));  // minDepth 6 px
  // Inside B of cell (1, 0), which touches the outline only at (1, 0): 4 px below the top edge
  // it is unknown, 8 px below it is certain foreground.
  const cv::Point2f shallow = g.at(1.1f, 0.f) + cv::Point2f(0.f, 4.f);
  const cv::Point2f deep = g.at(1.1f, 0.f) + cv::Point2f(0.f, 8.f);
  EXPECT_EQ(label(trimap, shallow), Trimap::kUnknown);
  EXPECT_EQ(label(trimap, deep), Trimap::kForeground);
  EXPECT_EQ(trimap.vertexTriangles, 0);
  Trimap paper;
  ASSERT_TRUE(paper.build(g.positions, g.triangles, {200, 160}, mirrorsOnly()));
  EXPECT_EQ(label(paper, shallow), Trimap::kForeground);
  EXPECT_GT(trimap.unknownPixels, paper.unknownPixels);
}

TEST(Trimap, VertexTrianglesJoinTheBand) {
  const Grid g = grid();
  Trimap trimap;
  TrimapOptions options = mirrorsOnly();
  options.vertexTriangles = true;
  ASSERT_TRUE(trimap.build(g.positions, g.triangles, {200, 160}, options));

  // The 6 triangles outside the centre cell that touch the outline only at a vertex.
  EXPECT_EQ(trimap.boundaryTriangles, 10);
  EXPECT_EQ(trimap.vertexTriangles, 6);
  const cv::Point2f spike = (g.at(1, 0) + g.at(2, 1) + g.at(1, 1)) / 3.f;
  EXPECT_EQ(label(trimap, spike), Trimap::kUnknown);
  EXPECT_EQ(label(trimap, g.at(1.5f, 1.5f)), Trimap::kForeground);
  const double cell = g.step * g.step;
  EXPECT_GT(trimap.unknownPixels, 15 * cell);
  EXPECT_LT(trimap.unknownPixels, 15 * cell * 1.15);
}

TEST(Trimap, WithoutCornerFillTheWedgeIsBackground) {
  const Grid g = grid();
  Trimap trimap;
  TrimapOptions options = mirrorsOnly();
  options.fillCorners = false;
  ASSERT_TRUE(trimap.build(g.positions, g.triangles, {200, 160}, options));
  const cv::Point2f wedge = (g.at(3, 0) + g.at(3, -1) + g.at(4, 0)) / 3.f;
  EXPECT_EQ(label(trimap, wedge), Trimap::kBackground);
}

TEST(Trimap, ClipsToTheFrameAndRejectsAnEmptyMesh) {
  Grid g = grid();
  for (cv::Point2f& p : g.positions) p -= cv::Point2f(70.f, 0.f);  // left column at x = -10
  Trimap trimap;
  ASSERT_TRUE(trimap.build(g.positions, g.triangles, {200, 160}));
  EXPECT_EQ(trimap.box.x, 0);
  EXPECT_EQ(trimap.labels.size(), trimap.box.size());
  EXPECT_FALSE(trimap.build({}, {}, {200, 160}));
}

// ---------------------------------------------------------------- synthetic two-colour scene

const cv::Size kFrame(320, 240);
const cv::Point2d kCentre(160.0, 120.0);
constexpr double kRadius = 70.0;

// Red-ish noisy disc on a blue-ish noisy background (BGR), the disc exactly |p - c| <= r.
cv::Mat3b scene(cv::Point2d centre, double radius, uint64_t seed = 1) {
  cv::Mat3b image(kFrame);
  cv::RNG rng(seed);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const bool in = std::hypot(x - centre.x, y - centre.y) <= radius;
      const cv::Vec3i base = in ? cv::Vec3i(60, 70, 185) : cv::Vec3i(175, 95, 60);
      cv::Vec3b& p = image(y, x);
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uint8_t>(base[c] + rng.uniform(-22, 23));
    }
  }
  return image;
}

cv::Mat1b disc(cv::Point2d centre, double radius) {
  cv::Mat1b m(kFrame);
  for (int y = 0; y < m.rows; ++y)
    for (int x = 0; x < m.cols; ++x)
      m(y, x) = std::hypot(x - centre.x, y - centre.y) <= radius ? 255 : 0;
  return m;
}

Mesh meshOf(const cv::Mat1b& region) {
  Mesh mesh;
  EXPECT_TRUE(MeshBuilder(MeshOptions{}).build(cv::Mat1b(kFrame, 128), region, mesh));
  return mesh;
}

ColorModel model() {
  ColorModel m;
  EXPECT_TRUE(m.learn(scene(kCentre, kRadius, 99), disc(kCentre, kRadius), ColorModelOptions{}));
  return m;
}

// Pixels of the box where the cut differs from the true disc, and the farthest of them from the
// true outline.
struct Mismatch {
  int pixels = 0;
  double worst = 0.0;
};
Mismatch compare(const cv::Mat1b& region, cv::Rect box, cv::Point2d centre, double radius) {
  Mismatch m;
  for (int y = 0; y < kFrame.height; ++y) {
    for (int x = 0; x < kFrame.width; ++x) {
      const double d = std::hypot(x - centre.x, y - centre.y);
      const bool truth = d <= radius;
      const bool got = box.contains({x, y}) && region(y - box.y, x - box.x) != 0;
      if (truth == got) continue;
      ++m.pixels;
      m.worst = std::max(m.worst, std::abs(d - radius));
    }
  }
  return m;
}

TEST(ColorModel, SeparatesTheTwoColours) {
  const ColorModel m = model();
  ASSERT_FALSE(m.empty());
  const uint8_t red[3] = {60, 70, 185}, blue[3] = {175, 95, 60};
  const int r = ColorModel::binOf(red), b = ColorModel::binOf(blue);
  EXPECT_LT(m.foregroundCost(r) + 5.f, m.backgroundCost(r));
  EXPECT_LT(m.backgroundCost(b) + 5.f, m.foregroundCost(b));
  EXPECT_GT(m.beta(), 0.0);
  EXPECT_LT(m.beta(), 0.1);
}

TEST(ColorModel, RejectsARegionWithoutBackground) {
  ColorModel m;
  EXPECT_FALSE(m.learn(scene(kCentre, kRadius), cv::Mat1b(kFrame, 255), ColorModelOptions{}));
  EXPECT_TRUE(m.empty());
  EXPECT_FALSE(m.learn(scene(kCentre, kRadius), cv::Mat1b(10, 10, 255), ColorModelOptions{}));
}

struct CutCase {
  cv::Point2d meshCentre;
  double meshRadius;
  int scale;  // of the trimap: 1 cuts at full resolution, 2 and 4 coarse-to-fine
};

TrimapOptions scaled(int scale) {
  TrimapOptions options;
  options.scale = scale;
  return options;
}

class BandCutRecovers : public ::testing::TestWithParam<CutCase> {};

TEST_P(BandCutRecovers, TheTrueOutlineWithinOnePixel) {
  const CutCase c = GetParam();
  const Mesh mesh = meshOf(disc(c.meshCentre, c.meshRadius));
  Trimap trimap;
  ASSERT_TRUE(trimap.build(mesh.positions, mesh.triangles, kFrame, scaled(c.scale)));
  // The true outline must lie in the band for the test to mean anything.
  for (int a = 0; a < 360; a += 5) {
    const double t = a * CV_PI / 180.0;
    const cv::Point p(cvRound(kCentre.x + kRadius * std::cos(t)),
                      cvRound(kCentre.y + kRadius * std::sin(t)));
    ASSERT_EQ(trimap.at(p), Trimap::kUnknown) << "angle " << a;
  }
  // Without the cut the mesh region misses (or exceeds) a ring of the disc.
  cv::Mat1b meshOnly = disc(c.meshCentre, c.meshRadius)(trimap.box);
  EXPECT_GT(compare(meshOnly, trimap.box, kCentre, kRadius).worst, 2.0);

  BandCut cut;
  ASSERT_TRUE(cut.setModel(model()));
  cv::Mat1b region;
  BandCutReport report;
  ASSERT_TRUE(cut.solve(trimap, scene(kCentre, kRadius), {0, 0}, region, report));
  EXPECT_EQ(region.size(), trimap.box.size());
  EXPECT_EQ(report.bandPixels, trimap.unknownPixels * c.scale * c.scale);
  EXPECT_GE(report.fine.nodes, c.scale > 1 ? 1 : trimap.unknownPixels);
  EXPECT_EQ(report.coarse.nodes > 0, c.scale > 1);
  EXPECT_FALSE(report.reused);
  const Mismatch m = compare(region, trimap.box, kCentre, kRadius);
  EXPECT_LE(m.worst, 1.0) << m.pixels << " mislabelled";

  EXPECT_LT(m.pixels, 2.0 * CV_PI * kRadius * 0.25);
}

INSTANTIATE_TEST_SUITE_P(
    Meshes, BandCutRecovers,
    ::testing::Values(CutCase{kCentre, kRadius - 4.0, 1},                 // object grew
                      CutCase{kCentre, kRadius + 4.0, 1},                 // object shrank
                      CutCase{kCentre + cv::Point2d(4, -3), kRadius, 1},  // moved
                      CutCase{kCentre, kRadius - 4.0, 2}, CutCase{kCentre, kRadius + 4.0, 2},
                      CutCase{kCentre + cv::Point2d(4, -3), kRadius, 2},
                      CutCase{kCentre, kRadius - 4.0, 4}, CutCase{kCentre, kRadius + 4.0, 4},
                      CutCase{kCentre + cv::Point2d(4, -3), kRadius, 4}));

// Solves the same problem on a fresh cut that always rebuilds.
cv::Mat1b rebuilt(const Trimap& trimap, const cv::Mat3b& image) {
  BandCutOptions options;
  options.forceRebuild = true;
  BandCut cut(options);
  EXPECT_TRUE(cut.setModel(model()));
  cv::Mat1b region;
  BandCutReport report;
  EXPECT_TRUE(cut.solve(trimap, image, {0, 0}, region, report));
  EXPECT_FALSE(report.reused);
  return region;
}

int differences(const cv::Mat1b& a, const cv::Mat1b& b) {
  if (a.size() != b.size()) return -1;
  return cv::countNonZero(a != b);
}

class BandCutReuse : public ::testing::TestWithParam<int> {};

TEST_P(BandCutReuse, MatchesARebuild) {
  const int scale = GetParam();
  const bool half = scale > 1;  // coarse-to-fine
  const Mesh mesh = meshOf(disc(kCentre, kRadius - 4.0));
  Trimap trimap;
  ASSERT_TRUE(trimap.build(mesh.positions, mesh.triangles, kFrame, scaled(scale)));
  BandCut cut;
  ASSERT_TRUE(cut.setModel(model()));
  cv::Mat1b first, second;
  BandCutReport report;
  const cv::Mat3b image = scene(kCentre, kRadius);
  ASSERT_TRUE(cut.solve(trimap, image, {0, 0}, first, report));
  EXPECT_FALSE(report.reused);

  // Same band, same colours: reused, same labels.
  ASSERT_TRUE(cut.solve(trimap, image, {0, 0}, second, report));
  EXPECT_TRUE(report.reused);
  EXPECT_EQ(differences(first, second), 0);

  // Graphs live in the trimap's box coordinates, so a band that only translates with its box is
  // reused; coarse-to-fine, the fine band follows the coarse outline and may be rebuilt.
  const auto firstLevelReused = [&] { return half ? report.coarse.reused : report.fine.reused; };

  // Same band, new colours (the object moved 2 px, new noise): reuse equals a rebuild.
  const cv::Point2d moved = kCentre + cv::Point2d(2.0, 1.0);
  const cv::Mat3b image2 = scene(moved, kRadius, 5);
  ASSERT_TRUE(cut.solve(trimap, image2, {0, 0}, second, report));
  EXPECT_TRUE(firstLevelReused());
  EXPECT_GT(report.fine.marked + report.coarse.marked, 0);
  EXPECT_EQ(differences(second, rebuilt(trimap, image2)), 0);
  EXPECT_GT(differences(first, second), 0);  // the cut did follow the colours

  // The right half of the mesh moved by a pixel: the band changed within the graph's margin.
  std::vector<cv::Point2f> shifted = mesh.positions;
  for (cv::Point2f& p : shifted) {
    if (p.x > kCentre.x) p += cv::Point2f(1.f, 0.5f);
  }
  Trimap trimap2;
  ASSERT_TRUE(trimap2.build(shifted, mesh.triangles, kFrame, scaled(scale)));
  ASSERT_TRUE(cut.solve(trimap2, image2, {0, 0}, second, report));
  EXPECT_TRUE(firstLevelReused());
  EXPECT_EQ(differences(second, rebuilt(trimap2, image2)), 0);

  EXPECT_NE(differences(trimap.labels, trimap2.labels), 0);

  // The mesh grew by 12%: the band left the margin, so the graph is rebuilt, and still right.
  for (cv::Point2f& p : shifted) p = cv::Point2f(kCentre) + 1.12f * (p - cv::Point2f(kCentre));
  ASSERT_TRUE(trimap2.build(shifted, mesh.triangles, kFrame, scaled(scale)));
  ASSERT_TRUE(cut.solve(trimap2, image2, {0, 0}, second, report));
  EXPECT_FALSE(firstLevelReused());
  EXPECT_EQ(differences(second, rebuilt(trimap2, image2)), 0);
}

INSTANTIATE_TEST_SUITE_P(Scales, BandCutReuse, ::testing::Values(1, 2, 4));

TEST(BandCut, RebuildsWhenTheBandBoxShrinksUnderItsSlack) {
  // The graph keeps a ring of slack nodes around the band. When the next box ends right after the
  // band (the region shrank) while the band itself still lies in the graph, reusing the graph
  // would read labels past the box (a heap overflow on webcam at 1108x832): it is rebuilt.
  const Mesh mesh = meshOf(disc(kCentre, kRadius - 4.0));
  Trimap trimap;
  ASSERT_TRUE(trimap.build(mesh.positions, mesh.triangles, kFrame, scaled(1)));
  BandCut cut;
  ASSERT_TRUE(cut.setModel(model()));
  const cv::Mat3b image = scene(kCentre, kRadius);
  cv::Mat1b first, second;
  BandCutReport report;
  ASSERT_TRUE(cut.solve(trimap, image, {0, 0}, first, report));
  Trimap smaller = trimap;
  // The box's cells end right after the band's: the ring of slack beyond it is cut off.
  cv::Size cells;
  for (const cv::Point& p : trimap.unknown)
    cells = cv::Size(std::max(cells.width, p.x + 1), std::max(cells.height, p.y + 1));
  ASSERT_LT(cells.width, trimap.labels.cols);
  smaller.labels = trimap.labels(cv::Rect(cv::Point(), cells)).clone();
  smaller.box = cv::Rect(trimap.box.tl(), cells);
  smaller.unknown.clear();
  for (const cv::Point& p : trimap.unknown)
    if (p.x < cells.width && p.y < cells.height) smaller.unknown.push_back(p);
  smaller.unknownPixels = static_cast<int>(smaller.unknown.size());
  ASSERT_EQ(smaller.unknownPixels, trimap.unknownPixels) << "the band itself must fit";
  ASSERT_TRUE(cut.solve(smaller, image, {0, 0}, second, report));
  EXPECT_FALSE(report.reused);
  EXPECT_EQ(differences(second, rebuilt(smaller, image)), 0);
}

TEST(BandCut, WorksInYCrCb) {
  // The engine feeds FrameColour crops: Y'CrCb for learning and for cutting.
  auto ycrcb = [](const cv::Mat3b& bgr) {
    cv::Mat3b out;
    cv::cvtColor(bgr, out, cv::COLOR_BGR2YCrCb);
    return out;
  };
  ColorModel colours;
  ASSERT_TRUE(colours.learn(ycrcb(scene(kCentre, kRadius, 99)), disc(kCentre, kRadius),
                            ColorModelOptions{}));
  const Mesh mesh = meshOf(disc(kCentre + cv::Point2d(4, -3), kRadius));
  Trimap trimap;
  ASSERT_TRUE(trimap.build(mesh.positions, mesh.triangles, kFrame, scaled(4)));
  BandCut cut;
  ASSERT_TRUE(cut.setModel(colours));
  cv::Mat1b region;
  BandCutReport report;
  ASSERT_TRUE(cut.solve(trimap, ycrcb(scene(kCentre, kRadius)), {0, 0}, region, report));
  const Mismatch m = compare(region, trimap.box, kCentre, kRadius);
  EXPECT_LE(m.worst, 1.0) << m.pixels << " mislabelled";
}

TEST(BandCut, ForceRebuildNeverReuses) {
  const Mesh mesh = meshOf(disc(kCentre, kRadius));
  Trimap trimap;
  ASSERT_TRUE(trimap.build(mesh.positions, mesh.triangles, kFrame));
  BandCutOptions options;
  options.forceRebuild = true;
  BandCut cut(options);
  ASSERT_TRUE(cut.setModel(model()));
  cv::Mat1b region;
  BandCutReport report;
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(cut.solve(trimap, scene(kCentre, kRadius), {0, 0}, region, report));
    EXPECT_FALSE(report.reused);
  }
}

TEST(BandCut, ReadsColourThroughItsOrigin) {
  const Mesh mesh = meshOf(disc(kCentre, kRadius - 4.0));
  Trimap trimap;
  ASSERT_TRUE(trimap.build(mesh.positions, mesh.triangles, kFrame));
  const cv::Mat3b image = scene(kCentre, kRadius);
  BandCut cut;
  ASSERT_TRUE(cut.setModel(model()));
  cv::Mat1b whole, cropped;
  BandCutReport report;
  ASSERT_TRUE(cut.solve(trimap, image, {0, 0}, whole, report));
  BandCut other;
  ASSERT_TRUE(other.setModel(model()));
  ASSERT_TRUE(other.solve(trimap, image(trimap.box).clone(), trimap.box.tl(), cropped, report));
  EXPECT_EQ(differences(whole, cropped), 0);
  // A colour image that does not cover the box is refused.
  EXPECT_FALSE(other.solve(trimap, image(cv::Rect(0, 0, 50, 50)).clone(), {0, 0}, cropped, report));
}

TEST(BandCut, NeedsAModel) {
  BandCut cut;
  Trimap trimap;
  const Grid g = grid();
  ASSERT_TRUE(trimap.build(g.positions, g.triangles, kFrame));
  cv::Mat1b region;
  BandCutReport report;
  EXPECT_FALSE(cut.solve(trimap, scene(kCentre, kRadius), {0, 0}, region, report));
  EXPECT_FALSE(cut.setModel(ColorModel()));
}

// ---------------------------------------------------------------- the stage, frame after frame

double iou(const cv::Mat1b& a, const cv::Mat1b& b) {
  return double(cv::countNonZero(a & b)) / std::max(1, cv::countNonZero(a | b));
}

// Pixels the mesh's triangles cover.
cv::Mat1b meshCoverage(const Mesh& mesh) {
  cv::Mat1b m = cv::Mat1b::zeros(kFrame);
  for (const cv::Vec3i& t : mesh.triangles) {
    const cv::Point p[3] = {mesh.positions[t[0]], mesh.positions[t[1]], mesh.positions[t[2]]};
    cv::fillConvexPoly(m, p, 3, 255);
  }
  return m;
}

class VisibilityLoop : public ::testing::TestWithParam<double> {};

// The object grows (or shrinks) by a pixel a frame about a still mesh: trimap, cut and mesh edit
// each frame keep both the cut and the mesh on the true outline.
TEST_P(VisibilityLoop, FollowsTheOutline) {
  const double step = GetParam();
  const double start = kRadius - 10.0 * step;
  std::vector<cv::Point2f> keys;
  Mesh mesh = meshOf(disc(kCentre, start));
  keys = mesh.positions;
  ColorModel colours;
  ASSERT_TRUE(colours.learn(scene(kCentre, start, 7), disc(kCentre, start), ColorModelOptions{}));
  BandCut cut;
  ASSERT_TRUE(cut.setModel(colours));
  Trimap trimap;
  const size_t startNodes = mesh.size();
  for (int frame = 1; frame <= 20; ++frame) {
    const double radius = start + step * frame;
    ASSERT_TRUE(trimap.build(mesh.positions, mesh.triangles, kFrame, scaled(4)));
    cv::Mat1b region;
    BandCutReport report;
    ASSERT_TRUE(cut.solve(trimap, scene(kCentre, radius, 100 + frame), {0, 0}, region, report));
    cv::Mat1b full = cv::Mat1b::zeros(kFrame);
    region.copyTo(full(trimap.box));
    EXPECT_GT(iou(full, disc(kCentre, radius)), 0.98) << "frame " << frame;
    MeshEditReport edit;
    ASSERT_TRUE(MeshEditor().edit(region, trimap.box.tl(), mesh, keys, edit));
    EXPECT_GT(iou(meshCoverage(mesh), disc(kCentre, radius)), 0.96) << "frame " << frame;
  }
  // Node count follows the area.
  const double areaRatio = std::pow((start + 20 * step) / start, 2.0);
  EXPECT_LT(mesh.size(), startNodes * areaRatio * 1.4 + 10);
  EXPECT_GT(mesh.size(), startNodes * areaRatio * 0.6);
}

INSTANTIATE_TEST_SUITE_P(GrowAndShrink, VisibilityLoop, ::testing::Values(1.0, -1.0));

// ---------------------------------------------------------------- feather

TEST(Feather, RampsAcrossTheOutlineOnly) {
  const cv::Point2d centre(100.3, 90.6);
  const double radius = 50.0;
  cv::Mat1b mask(200, 200);
  for (int y = 0; y < mask.rows; ++y)
    for (int x = 0; x < mask.cols; ++x)
      mask(y, x) = std::hypot(x - centre.x, y - centre.y) <= radius ? 255 : 0;
  cv::Mat1b coverage;
  ASSERT_TRUE(Feather().apply(mask, coverage));
  ASSERT_EQ(coverage.size(), mask.size());
  int partial = 0;
  for (int y = 0; y < mask.rows; ++y) {
    for (int x = 0; x < mask.cols; ++x) {
      const double inside = radius - std::hypot(x - centre.x, y - centre.y);
      if (inside > 2.0) {
        EXPECT_EQ(coverage(y, x), 255) << x << "," << y;
      }
      if (inside < -2.0) {
        EXPECT_EQ(coverage(y, x), 0) << x << "," << y;
      }
      partial += coverage(y, x) > 0 && coverage(y, x) < 255;
    }
  }
  // About two partial pixels per outline pixel: a real ramp, not a hard edge.
  EXPECT_GT(partial, 2.0 * CV_PI * radius * 1.2);
  EXPECT_LT(partial, 2.0 * CV_PI * radius * 3.5);
  // Monotone along rays from the centre, through the outline.
  for (int a = 0; a < 360; a += 7) {
    const double t = a * CV_PI / 180.0;
    int previous = 256;
    for (double r = radius - 6.0; r <= radius + 6.0; r += 1.0) {
      const int v =
          coverage(cvRound(centre.y + r * std::sin(t)), cvRound(centre.x + r * std::cos(t)));
      EXPECT_LE(v, previous + 8) << "angle " << a << " r " << r;  // pixel rounding along the ray
      previous = std::min(previous, v);
    }
  }
  // Along a row through the centre the coverage is exactly non-increasing outwards.
  const int row = cvRound(centre.y);
  for (int x = cvRound(centre.x); x + 1 < mask.cols; ++x)
    EXPECT_GE(coverage(row, x), coverage(row, x + 1));
}

TEST(Feather, AOnePixelChangeStaysLocal) {
  cv::Mat1b mask = cv::Mat1b::zeros(120, 120);
  mask(cv::Rect(20, 20, 80, 80)) = 255;
  cv::Mat1b before, after;
  Feather feather;
  ASSERT_TRUE(feather.apply(mask, before));
  mask(19, 60) = 255;  // one pixel grows out of the top edge
  ASSERT_TRUE(feather.apply(mask, after));
  const cv::Mat1b changed = before != after;
  EXPECT_GT(cv::countNonZero(changed), 0);
  const cv::Rect reach = cv::boundingRect(changed);
  EXPECT_LE(reach.width, 7);
  EXPECT_LE(reach.height, 7);
}

TEST(Feather, RejectsBadInput) {
  cv::Mat1b coverage;
  EXPECT_FALSE(Feather().apply(cv::Mat1b(), coverage));
  FeatherOptions bad;
  bad.ramp = 0.0;
  EXPECT_FALSE(Feather(bad).apply(cv::Mat1b(10, 10, 255), coverage));
}

// ---------------------------------------------------------------- frame colour

TEST(FrameColour, EveryLayoutGivesTheSameYCrCbInTheBox) {
  const cv::Mat3b bgr = scene(kCentre, kRadius);
  const cv::Rect box(33, 21, 101, 77);  // odd offsets and sizes
  cv::Mat3b expected;
  cv::cvtColor(bgr(box), expected, cv::COLOR_BGR2YCrCb);

  FrameView view;
  view.width = bgr.cols;
  view.height = bgr.rows;
  cv::Mat3b out;
  // BGR and BGRA: OpenCV's conversion of the box.
  view.format = PixelFormat::BGR;
  view.data[0] = const_cast<uint8_t*>(bgr.ptr());
  view.stride[0] = static_cast<int>(bgr.step);
  ASSERT_TRUE(FrameColour::crop(view, box, out));
  EXPECT_EQ(cv::norm(out, expected, cv::NORM_INF), 0.0);
  cv::Mat bgra;
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  view.format = PixelFormat::BGRA;
  view.data[0] = bgra.ptr();
  view.stride[0] = static_cast<int>(bgra.step);
  ASSERT_TRUE(FrameColour::crop(view, box, out));
  EXPECT_EQ(cv::norm(out, expected, cv::NORM_INF), 0.0);

  // I420 and NV12 from the same samples: identical crops, the stored Y / V / U.
  cv::Mat1b i420;
  cv::cvtColor(bgr, i420, cv::COLOR_BGR2YUV_I420);
  const int w = bgr.cols, h = bgr.rows;
  uint8_t* y = i420.ptr();
  uint8_t* u = y + w * h;
  uint8_t* v = u + (w / 2) * (h / 2);
  view.format = PixelFormat::I420;
  view.data[0] = y, view.data[1] = u, view.data[2] = v;
  view.stride[0] = w, view.stride[1] = view.stride[2] = w / 2;
  cv::Mat3b planar;
  ASSERT_TRUE(FrameColour::crop(view, box, planar));
  for (const cv::Point p :
       {cv::Point(0, 0), cv::Point(1, 0), cv::Point(100, 76), cv::Point(50, 33)}) {
    const cv::Point f = p + box.tl();
    EXPECT_EQ(planar(p), cv::Vec3b(y[f.y * w + f.x], v[(f.y / 2) * (w / 2) + f.x / 2],
                                   u[(f.y / 2) * (w / 2) + f.x / 2]));
  }
  // Chroma subsampling aside it is the BGR conversion (both BT.601; I420 is limited range).
  EXPECT_LT(cv::norm(planar, expected, cv::NORM_L1) / planar.total() / 3, 12.0);
  cv::Mat1b uv(h / 2, w);
  for (int r = 0; r < h / 2; ++r)
    for (int c = 0; c < w / 2; ++c)
      uv(r, 2 * c) = u[r * (w / 2) + c], uv(r, 2 * c + 1) = v[r * (w / 2) + c];
  view.format = PixelFormat::NV12;
  view.data[1] = uv.ptr(), view.data[2] = nullptr;
  view.stride[1] = w;
  ASSERT_TRUE(FrameColour::crop(view, box, out));
  EXPECT_EQ(cv::norm(out, planar, cv::NORM_INF), 0.0);
  // YUY2 with the same luma and the top chroma row of each 2x2 block.
  cv::Mat1b yuy2(h, 2 * w);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; c += 2) {
      uint8_t* q = yuy2.ptr(r) + 2 * c;
      q[0] = y[r * w + c], q[1] = u[(r / 2) * (w / 2) + c / 2], q[2] = y[r * w + c + 1],
      q[3] = v[(r / 2) * (w / 2) + c / 2];
    }
  view.format = PixelFormat::YUY2;
  view.data[0] = yuy2.ptr(), view.data[1] = nullptr;
  view.stride[0] = 2 * w;
  ASSERT_TRUE(FrameColour::crop(view, box, out));
  EXPECT_EQ(cv::norm(out, planar, cv::NORM_INF), 0.0);
  // Clipped to the frame; outside it is an error.
  ASSERT_TRUE(FrameColour::crop(view, cv::Rect(w - 10, h - 5, 50, 50), out));
  EXPECT_EQ(out.size(), cv::Size(10, 5));
  EXPECT_FALSE(FrameColour::crop(view, cv::Rect(w + 1, 0, 5, 5), out));
}

}  // namespace
}  // namespace retexture
