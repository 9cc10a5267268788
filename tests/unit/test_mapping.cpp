// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests of the mapping stage: Guo et al. eq. 2-9 texture coordinates (PoissonMapper).
#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <set>
#include <utility>

#include "grid_mesh.hpp"
#include "mapping/poisson_mapper.hpp"
#include "mapping/poisson_system.hpp"
#include "mapping/spring_mapper.hpp"
#include "mesh/mesh_builder.hpp"

namespace retexture {
namespace {

// sqrt(1 + t^2) - 1, computed independently of the library's form.
double excess(double t) {
  return std::sqrt(1.0 + t * t) - 1.0;
}

// Smooth shading with strong gradients, so that the eq. 2-5 offsets are clearly measurable.
cv::Mat1b texturedLuma(cv::Size size) {
  cv::Mat1b luma(size);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      luma(y, x) = cv::saturate_cast<uchar>(128 + 100 * std::sin(x / 5.0) * std::cos(y / 7.0) +
                                            20 * std::sin((x + 2 * y) / 3.0));
  return luma;
}

// A 42-level zigzag in x, period 12 px (|I_x| = 42 / 255 everywhere).
void zigzag(cv::Mat1b& luma) {
  for (int y = 0; y < luma.rows; ++y)
    for (int x = 0; x < luma.cols; ++x) luma(y, x) = 42 * std::min(x % 12, 12 - x % 12);
}

cv::Mat1b discMask(cv::Size size, cv::Point centre, int radius) {
  cv::Mat1b mask(size, uchar(0));
  cv::circle(mask, centre, radius, cv::Scalar(255), cv::FILLED);
  return mask;
}

// Pixels of the rasterised triangle edges (8-connected, between rounded node positions).
cv::Mat1b meshEdgePixels(const Mesh& mesh, cv::Size size) {
  cv::Mat1b edges(size, uchar(0));
  for (const cv::Vec3i& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const cv::Point2f a = mesh.positions[t[k]], b = mesh.positions[t[(k + 1) % 3]];
      cv::line(edges, cv::Point(cvRound(a.x), cvRound(a.y)), cv::Point(cvRound(b.x), cvRound(b.y)),
               cv::Scalar(255), 1, cv::LINE_8);
    }
  return edges;
}

// Unplaced (û, v̂) at frame pixel (x, y) of a map computed with scale 1, angle 0, no offset.
cv::Vec2d uvAt(const UvMap& map, int x, int y) {
  return map.uv(y - map.box.y, x - map.box.x);
}

struct Fixture {
  cv::Mat1b luma;
  cv::Mat1b mask;
  Mesh mesh;
  cv::Rect bbox;
};

Fixture texturedDisc() {
  Fixture f;
  const cv::Size size(96, 80);
  f.luma = texturedLuma(size);
  f.mask = discMask(size, {47, 40}, 30);
  f.mesh = gridMesh(cv::Rect(15, 8, 64, 64), 8);
  f.bbox = cv::boundingRect(f.mask);
  return f;
}

// ---- 1. A flat image gives the flat layout exactly, in both modes.

TEST(PoissonMapper, FlatImageGivesInitialCoordinatesExactly) {
  const cv::Size size(90, 70);
  const cv::Mat1b luma(size, uchar(128));
  const cv::Mat1b mask = discMask(size, {44, 35}, 25);
  const cv::Rect bbox = cv::boundingRect(mask);
  for (PoissonBoundary mode : {PoissonBoundary::MeshEdges, PoissonBoundary::Free}) {
    PoissonOptions options;
    options.boundary = mode;
    Mesh mesh = gridMesh(cv::Rect(19, 10, 56, 56), 8);
    UvMap map;
    ASSERT_TRUE(PoissonMapper(options).compute(luma, mask, mesh, map).ok());
    ASSERT_EQ(map.uv.size(), map.box.size());
    EXPECT_EQ(map.box, cv::Rect(bbox.x - 4, bbox.y - 4, bbox.width + 8, bbox.height + 8));
    for (int y = map.box.y; y < map.box.br().y; ++y)
      for (int x = map.box.x; x < map.box.br().x; ++x) {
        const cv::Vec2d uv = uvAt(map, x, y);
        ASSERT_LT(std::abs(uv[0] - (x - bbox.x)), 1e-9) << x << "," << y;
        ASSERT_LT(std::abs(uv[1] - (y - bbox.y)), 1e-9) << x << "," << y;
      }
  }
}

// ---- 2. A horizontal luma ramp stretches u by the eq. 2 offset and v by the eq. 5 offset.

TEST(PoissonMapper, HorizontalRampGivesEquationTwoAndFiveSlopes) {
  const int step = 4;  // luma per px, so I_x = 4 / 255
  cv::Mat1b luma(60, 64);
  for (int y = 0; y < luma.rows; ++y)
    for (int x = 0; x < luma.cols; ++x) luma(y, x) = static_cast<uchar>(step * x);
  cv::Mat1b mask(luma.size(), uchar(0));
  mask(cv::Rect(4, 10, 56, 40)).setTo(255);
  PoissonOptions options;
  options.boundary = PoissonBoundary::Free;
  options.k1 = 3.0;
  options.k2 = 1.5;
  Mesh mesh;
  UvMap map;
  ASSERT_TRUE(PoissonMapper(options).compute(luma, mask, mesh, map).ok());

  const double g = step / 255.0;
  const double excessU = excess(options.k1 * g), excessV = excess(options.k2 * g);
  const int y = 30;
  const int x0 = 15, x1 = 45;  // away from the outline
  const cv::Vec2d a = uvAt(map, x0, y), b = uvAt(map, x1, y);
  const double dudx = (b[0] - a[0]) / (x1 - x0), dvdx = (b[1] - a[1]) / (x1 - x0);
  EXPECT_LT(std::abs(dudx - (1.0 + excessU)), excessU / 10);
  EXPECT_LT(std::abs(dvdx - excessV), excessV / 10);
  // Vertically nothing changes: du/dy = 0, dv/dy = 1.
  const cv::Vec2d c = uvAt(map, 30, 15), d = uvAt(map, 30, 45);
  EXPECT_LT(std::abs((d[0] - c[0]) / 30), 1e-5);
  EXPECT_LT(std::abs((d[1] - c[1]) / 30 - 1.0), 1e-5);
}

// ---- 3. MeshEdges: eq. 7 on the mesh-edge pixels, the discrete eq. 9 everywhere else.

TEST(PoissonMapper, MeshEdgePixelsTakeEquationSevenAndTheRestSolvePoisson) {
  Fixture f = texturedDisc();
  PoissonOptions options;
  options.k1 = 3.0;
  options.k2 = 1.5;
  UvMap map;
  ASSERT_TRUE(PoissonMapper(options).compute(f.luma, f.mask, f.mesh, map).ok());
  const cv::Mat1b edges = meshEdgePixels(f.mesh, f.luma.size());
  auto I = [&](int x, int y) { return f.luma(y, x) / 255.0; };
  auto in = [&](int x, int y) { return f.mask(y, x) != 0; };

  int fixedCount = 0, interiorCount = 0;
  double maxFixedError = 0.0, maxResidual = 0.0, maxTarget = 0.0;
  for (int y = f.bbox.y; y < f.bbox.br().y; ++y)
    for (int x = f.bbox.x; x < f.bbox.br().x; ++x) {
      if (!in(x, y)) continue;
      const cv::Vec2d uv = uvAt(map, x, y);
      if (edges(y, x)) {
        const double ix = I(x, y) - I(x - 1, y), iy = I(x, y) - I(x, y - 1);
        const double u = (x - f.bbox.x) + excess(options.k1 * ix);
        const double v = (y - f.bbox.y) + excess(options.k1 * iy);
        maxFixedError = std::max({maxFixedError, std::abs(uv[0] - u), std::abs(uv[1] - v)});
        ++fixedCount;
        continue;
      }
      // Sum over region neighbours of (p - q) minus (target of p - q), for u and v (eq. 2-5).
      double ru = 0.0, rv = 0.0;
      auto edge = [&](int qx, int qy) {
        if (!in(qx, qy)) return;
        const cv::Vec2d q = uvAt(map, qx, qy);
        double tu, tv;  // target of p - q
        if (qy == y) {  // horizontal: I_x at the right pixel of the pair
          const int r = std::max(x, qx);
          const double ix = I(r, y) - I(r - 1, y);
          tu = 1.0 + excess(options.k1 * ix);
          tv = excess(options.k2 * ix);
        } else {
          const int r = std::max(y, qy);
          const double iy = I(x, r) - I(x, r - 1);
          tu = excess(options.k2 * iy);
          tv = 1.0 + excess(options.k1 * iy);
        }
        const double sign = (qx < x || qy < y) ? 1.0 : -1.0;
        ru += uv[0] - q[0] - sign * tu;
        rv += uv[1] - q[1] - sign * tv;
        maxTarget = std::max(maxTarget, std::max(std::abs(tu - (qy == y)), std::abs(tv)));
      };
      edge(x - 1, y);
      edge(x + 1, y);
      edge(x, y - 1);
      edge(x, y + 1);
      maxResidual = std::max({maxResidual, std::abs(ru), std::abs(rv)});
      ++interiorCount;
    }
  EXPECT_GT(fixedCount, 300);
  EXPECT_GT(interiorCount, 1000);
  EXPECT_GT(maxTarget, 0.05);      // the check below is meaningful
  EXPECT_LT(maxFixedError, 1e-5);  // float storage of values < 100
  EXPECT_LT(maxResidual, 1e-4);    // float storage; a wrong sign or term gives > 1e-2
}

// ---- 4. CG agrees with a direct solve; its reported residual is real; the limit is enforced.

TEST(PoissonSystem, ConjugateGradientsAgreeWithDirectSolve) {
  Fixture f = texturedDisc();
  for (PoissonBoundary mode : {PoissonBoundary::MeshEdges, PoissonBoundary::Free}) {
    PoissonOptions options;
    options.boundary = mode;
    options.k1 = 3.0;
    options.k2 = 1.5;
    options.tolerance = 1e-12;
    PoissonSystem system;
    ASSERT_TRUE(system.build(f.luma, f.mask, f.mesh, options).ok());
    ASSERT_GT(system.unknowns(), 1000);
    PoissonSystem::Rhs cg;
    SolveReport report;
    ASSERT_TRUE(system.solve(options, cg, report).ok());

    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(system.matrix());
    ASSERT_EQ(ldlt.info(), Eigen::Success);
    const PoissonSystem::Rhs direct = ldlt.solve(system.rhs());
    EXPECT_LT((cg - direct).cwiseAbs().maxCoeff(), 1e-6);
    EXPECT_GT(direct.cwiseAbs().maxCoeff(), 1e-2);  // a non-trivial solution

    // The residual of the û system: b_û = b + L u0 (u0 = the flat layout of the unknowns).
    PoissonSystem::Rhs flat(system.unknowns(), 2);
    for (int i = 0; i < system.index().rows; ++i)
      for (int j = 0; j < system.index().cols; ++j)
        if (system.index()(i, j) >= 0) flat.row(system.index()(i, j)) << j, i;
    const auto L = system.matrix().selfadjointView<Eigen::Lower>();
    const PoissonSystem::Rhs bAbs = system.rhs() + L * flat;
    double residual = 0.0;
    for (int c = 0; c < 2; ++c)
      residual =
          std::max(residual, (L * cg.col(c) - system.rhs().col(c)).norm() / bAbs.col(c).norm());
    EXPECT_NEAR(report.residual, residual, 1e-3 * residual + 1e-15);
    EXPECT_LT(report.residual, options.tolerance);
    EXPECT_GT(report.iterations, 0);
  }
}

TEST(PoissonMapper, ReportsTheSolveAndFailsWhenTheIterationLimitIsTooLow) {
  Fixture f = texturedDisc();
  PoissonOptions options;
  options.boundary = PoissonBoundary::Free;
  UvMap map;
  SolveReport report;
  ASSERT_TRUE(PoissonMapper(options).compute(f.luma, f.mask, f.mesh, map, &report).ok());
  EXPECT_EQ(report.unknowns, cv::countNonZero(f.mask) - 1);  // one anchor
  EXPECT_GT(report.iterations, 2);
  EXPECT_LT(report.residual, options.tolerance);

  options.maxIterations = 2;
  const Status s = PoissonMapper(options).compute(f.luma, f.mask, f.mesh, map, &report);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("converge"), std::string::npos) << s.message();
  EXPECT_EQ(report.iterations, 2);
}

// ---- 5. Placement about the region's centre, and node uvs sampled from the map.

TEST(PoissonMapper, PlacementScalesRotatesAndShiftsAboutTheCentre) {
  Fixture f = texturedDisc();
  PoissonOptions base;
  UvMap ref;
  ASSERT_TRUE(PoissonMapper(base).compute(f.luma, f.mask, f.mesh, ref).ok());
  const cv::Vec2d c((f.bbox.width - 1) * 0.5, (f.bbox.height - 1) * 0.5);

  PoissonOptions scaled = base, rotated = base, shifted = base;
  scaled.scale = 2.0;
  rotated.angleDeg = 90.0;
  shifted.offsetX = 7.5;
  shifted.offsetY = -3.0;
  UvMap s, r, o;
  Mesh mesh = f.mesh;
  ASSERT_TRUE(PoissonMapper(scaled).compute(f.luma, f.mask, mesh, s).ok());
  ASSERT_TRUE(PoissonMapper(rotated).compute(f.luma, f.mask, mesh, r).ok());
  ASSERT_TRUE(PoissonMapper(shifted).compute(f.luma, f.mask, mesh, o).ok());
  ASSERT_EQ(s.box, ref.box);
  double spanRef = 0.0, spanScaled = 0.0;
  for (int i = 0; i < ref.uv.rows; ++i)
    for (int j = 0; j < ref.uv.cols; ++j) {
      const cv::Vec2d p = cv::Vec2d(ref.uv(i, j)) - c;
      const cv::Vec2d ps = cv::Vec2d(s.uv(i, j)) - c;
      const cv::Vec2d pr = cv::Vec2d(r.uv(i, j)) - c;
      const cv::Vec2d po = cv::Vec2d(o.uv(i, j)) - c;
      ASSERT_LT(cv::norm(ps - 2.0 * p), 1e-4);
      ASSERT_LT(cv::norm(pr - cv::Vec2d(-p[1], p[0])), 1e-4);
      ASSERT_LT(cv::norm(po - p - cv::Vec2d(7.5, -3.0)), 1e-4);
      spanRef = std::max(spanRef, cv::norm(p));
      spanScaled = std::max(spanScaled, cv::norm(ps));
    }
  EXPECT_NEAR(spanScaled, 2.0 * spanRef, 1e-3);
  EXPECT_GT(spanRef, 30.0);

  // Node uvs: the (scale 1) map at the node, bilinear between pixels.
  mesh = f.mesh;
  mesh.positions.push_back({50.25f, 33.5f});
  UvMap map;
  ASSERT_TRUE(PoissonMapper(base).compute(f.luma, f.mask, mesh, map).ok());
  ASSERT_EQ(mesh.uvs.size(), mesh.positions.size());
  for (size_t n = 0; n + 1 < mesh.positions.size(); ++n) {
    const cv::Point p(cvRound(mesh.positions[n].x), cvRound(mesh.positions[n].y));
    if (!map.box.contains(p)) continue;
    const cv::Vec2f uv = map.uv(p.y - map.box.y, p.x - map.box.x);
    EXPECT_NEAR(mesh.uvs[n].x, uv[0], 1e-4);
    EXPECT_NEAR(mesh.uvs[n].y, uv[1], 1e-4);
  }
  auto at = [&](int x, int y) { return cv::Vec2d(map.uv(y - map.box.y, x - map.box.x)); };
  const cv::Vec2d expected =
      0.5 * (0.75 * at(50, 33) + 0.25 * at(51, 33)) + 0.5 * (0.75 * at(50, 34) + 0.25 * at(51, 34));
  EXPECT_NEAR(mesh.uvs.back().x, expected[0], 1e-4);
  EXPECT_NEAR(mesh.uvs.back().y, expected[1], 1e-4);
}

// ---- 6. Outside the region the map continues with the nearest pixel's displacement.

TEST(PoissonMapper, ExtrapolationContinuesSmoothlyAcrossTheOutline) {
  Fixture f = texturedDisc();
  // A zigzag in x (|I_x| = 42 / 255 everywhere): in Free mode u stretches by ~0.05 px per px, so
  // the displacement grows to px at the outline.
  zigzag(f.luma);
  PoissonOptions options;
  options.boundary = PoissonBoundary::Free;
  options.k1 = 2.0;
  UvMap map;
  ASSERT_TRUE(PoissonMapper(options).compute(f.luma, f.mask, f.mesh, map, nullptr, 5).ok());
  EXPECT_EQ(map.box, cv::Rect(f.bbox.x - 5, f.bbox.y - 5, f.bbox.width + 10, f.bbox.height + 10));
  cv::Mat1b expectedCoverage = f.mask(map.box);
  EXPECT_EQ(cv::countNonZero(map.coverage != expectedCoverage), 0);

  int checked = 0;
  double maxJump = 0.0, maxDisplacement = 0.0;
  const int dxs[4] = {-1, 1, 0, 0}, dys[4] = {0, 0, -1, 1};
  for (int y = map.box.y; y < map.box.br().y; ++y)
    for (int x = map.box.x; x < map.box.br().x; ++x) {
      if (f.mask(y, x)) {
        const cv::Vec2d d = uvAt(map, x, y) - cv::Vec2d(x - f.bbox.x, y - f.bbox.y);
        maxDisplacement = std::max(maxDisplacement, cv::norm(d));
        continue;
      }
      for (int k = 0; k < 4; ++k) {  // an outside pixel next to an inside one
        const int qx = x + dxs[k], qy = y + dys[k];
        if (!map.box.contains({qx, qy}) || !f.mask(qy, qx)) continue;
        const cv::Vec2d jump = uvAt(map, x, y) - uvAt(map, qx, qy) - cv::Vec2d(-dxs[k], -dys[k]);
        maxJump = std::max(maxJump, cv::norm(jump));
        ++checked;
      }
    }
  EXPECT_GT(checked, 100);
  EXPECT_GT(maxDisplacement, 1.0);  // without the extrapolated displacement the jump would show
  EXPECT_LT(maxJump, 0.2);          // a ~1 px step, like the steps inside
  // Far outside (the box corner), still a 1 px step per px.
  const cv::Vec2d corner = map.uv(0, 0), next = map.uv(0, 1);
  EXPECT_NEAR(next[0] - corner[0], 1.0, 0.2);
  EXPECT_NEAR(next[1] - corner[1], 0.0, 0.2);
}

// ---- 7. Errors, and no crash on awkward input.

TEST(PoissonMapper, RejectsBadInput) {
  Fixture f = texturedDisc();
  PoissonMapper mapper{PoissonOptions()};
  UvMap map;
  EXPECT_FALSE(mapper.compute(f.luma, cv::Mat1b(), f.mesh, map).ok());
  EXPECT_FALSE(mapper.compute(f.luma, cv::Mat1b(f.luma.size(), uchar(0)), f.mesh, map).ok());
  EXPECT_FALSE(mapper.compute(f.luma, f.mask(cv::Rect(0, 0, 50, 50)).clone(), f.mesh, map).ok());
  Mesh empty;
  const Status s = mapper.compute(f.luma, f.mask, empty, map);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("mesh"), std::string::npos) << s.message();
  Mesh broken = f.mesh;
  broken.triangles.emplace_back(0, 1, 100000);
  EXPECT_FALSE(mapper.compute(f.luma, f.mask, broken, map).ok());
}

TEST(PoissonMapper, SurvivesASinglePixelRegionAndLostNodes) {
  Fixture f = texturedDisc();
  cv::Mat1b dot(f.luma.size(), uchar(0));
  dot(20, 30) = 255;
  UvMap map;
  SolveReport report;
  PoissonOptions options;
  options.boundary = PoissonBoundary::Free;
  ASSERT_TRUE(PoissonMapper(options).compute(f.luma, dot, f.mesh, map, &report).ok());
  EXPECT_EQ(report.unknowns, 0);
  const double ix = (f.luma(20, 30) - f.luma(20, 29)) / 255.0;
  EXPECT_NEAR(map.uv(20 - map.box.y, 30 - map.box.x)[0], excess(options.k1 * ix), 1e-6);

  Mesh lost = f.mesh;  // tracking lost two nodes: far away and NaN
  lost.positions[0] = {1e9f, -1e9f};
  lost.positions[1].x = std::nanf("");
  options.boundary = PoissonBoundary::MeshEdges;
  ASSERT_TRUE(PoissonMapper(options).compute(f.luma, f.mask, lost, map, &report).ok());
  EXPECT_TRUE(cv::checkRange(map.uv));
}

TEST(PoissonMapper, FreeModeAnchorsEveryDisconnectedPart) {
  const cv::Size size(80, 40);
  const cv::Mat1b luma = texturedLuma(size);
  cv::Mat1b mask(size, uchar(0));
  mask(cv::Rect(2, 2, 30, 30)).setTo(255);
  mask(cv::Rect(40, 5, 30, 30)).setTo(255);
  mask(0, 79) = 255;  // a single-pixel part at the frame's corner
  PoissonOptions options;
  options.boundary = PoissonBoundary::Free;
  Mesh mesh;
  UvMap map;
  SolveReport report;
  ASSERT_TRUE(PoissonMapper(options).compute(luma, mask, mesh, map, &report).ok());
  EXPECT_EQ(report.unknowns, cv::countNonZero(mask) - 3);
  EXPECT_LT(report.residual, options.tolerance);
  EXPECT_TRUE(cv::checkRange(map.uv));
}

// ---- 8. A region in several parts: one surface split by an occluder (a shirt and its tie).

// The shirt's shading everywhere, and the same with a flat dark tie over columns [100, 116);
// the two-part mask leaves the tie out, the one-part mask is the shirt as if nothing covered it.
struct SplitShirt {
  cv::Mat1b shirt, tied;  // luma
  cv::Mat1b whole, parts;
  static constexpr int kLeftEdge = 99, kRightEdge = 116;  // the parts' columns facing the tie
};

SplitShirt splitShirt() {
  SplitShirt s;
  const cv::Size size(220, 130);
  s.shirt = texturedLuma(size);
  s.tied = s.shirt.clone();
  s.tied(cv::Rect(100, 0, 16, size.height)).setTo(40);
  s.whole = cv::Mat1b::zeros(size);
  s.whole(cv::Rect(10, 15, 196, 100)).setTo(255);
  s.parts = s.whole.clone();
  s.parts(cv::Rect(100, 0, 16, size.height)).setTo(0);
  return s;
}

// The phase mismatch across the tie, px: per row, the step of (u, v) from the left part's edge
// column to the right part's, against the step the surface's own texel rate on either side
// gives over the gap (each side's slope over its last 4 px, averaged); the worst row. Nothing
// is known under the tie, so continuing the rate the parts show is what "one surface" means.
double tieMismatch(const UvMap& map, int kL = SplitShirt::kLeftEdge,
                   int kR = SplitShirt::kRightEdge, int y0 = 25, int y1 = 105) {
  double worst = 0.0;
  for (int y = y0; y < y1; ++y) {
    const cv::Vec2d step = uvAt(map, kR, y) - uvAt(map, kL, y);
    const cv::Vec2d rate =
        0.125 * (uvAt(map, kL, y) - uvAt(map, kL - 4, y) + uvAt(map, kR + 4, y) - uvAt(map, kR, y));
    worst = std::max(worst, cv::norm(step - rate * (kR - kL)));
  }
  return worst;
}

Mesh builtMesh(const cv::Mat1b& luma, const cv::Mat1b& mask) {
  Mesh mesh;
  EXPECT_TRUE(MeshBuilder(MeshOptions{}).build(luma, mask, mesh).ok());
  return mesh;
}

TEST(PoissonMapper, TextureContinuesAcrossTheGapBetweenParts) {
  const SplitShirt s = splitShirt();
  for (PoissonBoundary mode : {PoissonBoundary::MeshEdges, PoissonBoundary::Free}) {
    SCOPED_TRACE(mode == PoissonBoundary::MeshEdges ? "mesh edges" : "free");
    PoissonOptions options;
    options.boundary = mode;
    Mesh partsMesh = builtMesh(s.tied, s.parts), wholeMesh = builtMesh(s.shirt, s.whole);
    UvMap parts, whole;
    ASSERT_TRUE(PoissonMapper(options).compute(s.tied, s.parts, partsMesh, parts).ok());
    ASSERT_TRUE(PoissonMapper(options).compute(s.shirt, s.whole, wholeMesh, whole).ok());
    // Both parts are covered and mapped, the tie is not.
    EXPECT_EQ(cv::countNonZero(parts.coverage), cv::countNonZero(s.parts));
    EXPECT_TRUE(cv::checkRange(parts.uv));
    // Mesh edges pin every part to eq. 7 about the flat layout (at most sqrt(1 + k1^2) - 1 =
    // 0.17 px at k1 = 0.6); the free parts are centred on it. Either way the step across the
    // tie is the one-surface step within half a pixel: a 32-texel checker lines up to 1/64 of
    // a cell, well under what shows.
    const double mismatch = tieMismatch(parts);
    EXPECT_LT(mismatch, 0.5) << mismatch;
    std::printf("tie mismatch (%s): %.4f px (one surface: %.4f)\n",
                mode == PoissonBoundary::MeshEdges ? "mesh edges" : "free", mismatch,
                tieMismatch(whole));
  }
}

TEST(PoissonMapper, FreePartsAreCentredOnTheFlatLayout) {
  // A strong stretch (k1 = 2 on a 42-level zigzag) that a single anchor pixel would integrate
  // into px of drift across each part.
  SplitShirt s = splitShirt();
  zigzag(s.tied);
  PoissonOptions options;
  options.boundary = PoissonBoundary::Free;
  options.k1 = 2.0;
  Mesh none;
  UvMap map;
  SolveReport report;
  ASSERT_TRUE(PoissonMapper(options).compute(s.tied, s.parts, none, map, &report).ok());
  EXPECT_EQ(report.unknowns, cv::countNonZero(s.parts) - 2);  // an anchor per part
  const cv::Rect bbox = cv::boundingRect(s.parts);
  cv::Vec2d sum[2] = {{0, 0}, {0, 0}};
  int count[2] = {0, 0};
  double spread = 0.0;
  for (int y = bbox.y; y < bbox.br().y; ++y)
    for (int x = bbox.x; x < bbox.br().x; ++x) {
      if (!s.parts(y, x)) continue;
      const cv::Vec2d d = uvAt(map, x, y) - cv::Vec2d(x - bbox.x, y - bbox.y);
      const int part = x > 108;
      sum[part] += d;
      ++count[part];
      spread = std::max(spread, cv::norm(d));
    }
  EXPECT_GT(spread, 1.0);  // the stretch is real
  for (int part = 0; part < 2; ++part) {
    EXPECT_LT(cv::norm(sum[part] / count[part]), 1e-6) << "part " << part;
  }
}

TEST(SpringMapper, TextureContinuesAcrossTheGapBetweenParts) {
  // The lattice spans the box, the tie included: springs there (flat normals, at the outside
  // weight) carry the coordinates across the gap, so the parts are one network and need no
  // gauge of their own. A frontally lit Lambertian cylinder whose shading the normals follow,
  // with a flat dark tie down its middle.
  const cv::Size size(200, 120);
  const double cx = (size.width - 1) / 2.0, r = 90.0;
  cv::Mat1b luma(size, uchar(30)), whole(size, uchar(0));
  for (int y = 10; y < 110; ++y)
    for (int x = 0; x < size.width; ++x) {
      const double dx = (x - cx) / r;
      if (std::abs(dx) >= 1.0) continue;
      whole(y, x) = 255;
      luma(y, x) = cv::saturate_cast<uchar>(220 * (0.3 + 0.7 * std::sqrt(1.0 - dx * dx)));
    }
  const cv::Mat1b shirt = luma.clone();
  cv::Mat1b parts = whole.clone();
  const cv::Rect tie(92, 0, 16, size.height);
  parts(tie).setTo(0);
  luma(tie).setTo(40);
  SpringOptions options;
  options.shape.light = {0, 0, 1};
  Mesh partsMesh = builtMesh(luma, parts), wholeMesh = builtMesh(shirt, whole);
  UvMap split, one;
  ASSERT_TRUE(SpringMapper(options, PoissonOptions()).compute(luma, parts, partsMesh, split).ok());
  ASSERT_TRUE(SpringMapper(options, PoissonOptions()).compute(shirt, whole, wholeMesh, one).ok());
  EXPECT_EQ(cv::countNonZero(split.coverage), cv::countNonZero(parts));
  const double mismatch = tieMismatch(split, tie.x - 1, tie.br().x, 20, 100);
  const double reference = tieMismatch(one, tie.x - 1, tie.br().x, 20, 100);
  std::printf("spring tie mismatch: %.4f px (one surface: %.4f)\n", mismatch, reference);
  EXPECT_LT(mismatch, 0.5) << mismatch;
}

}  // namespace
}  // namespace retexture
