// SPDX-License-Identifier: GPL-3.0-or-later
// Tests of the stabiliser's fast parts: the RANSAC homography, the smoother and its solver.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "mesh/mesh.hpp"
#include "tracking/mesh_stabilizer.hpp"
#include "tracking/motion_smoother.hpp"
#include "tracking/patch_sampler.hpp"
#include "tracking/screened_solver.hpp"

namespace retexture {
namespace {

cv::Point2f map(const cv::Matx33d& h, cv::Point2f p) {
  const cv::Vec3d q = h * cv::Vec3d(p.x, p.y, 1.0);
  return cv::Point2f(static_cast<float>(q[0] / q[2]), static_cast<float>(q[1] / q[2]));
}

struct Grid {
  std::vector<cv::Point2f> pos;
  std::vector<cv::Vec3i> tris;
};

Grid grid(int w, int h, float step) {
  Grid g;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) g.pos.emplace_back(60 + step * x, 40 + step * y);
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x) {
      const int a = y * w + x;
      g.tris.emplace_back(a, a + 1, a + w);
      g.tris.emplace_back(a + 1, a + w + 1, a + w);
    }
  return g;
}

TEST(FitHomography, RecoversTheModelDespiteOutliers) {
  const Grid g = grid(20, 20, 25.f);
  const cv::Matx33d truth(1.03, 0.04, 5.0, -0.03, 0.98, -4.0, 6e-5, -4e-5, 1.0);
  std::vector<cv::Point2f> to(g.pos.size());
  cv::RNG rng(7);
  int outliers = 0;
  for (size_t i = 0; i < g.pos.size(); ++i) {
    to[i] = map(truth, g.pos[i]) + cv::Point2f(rng.gaussian(0.2), rng.gaussian(0.2));
    if (rng.uniform(0.0, 1.0) < 0.3) {  // 30% gross outliers
      to[i] += cv::Point2f(rng.uniform(-30.f, 30.f), rng.uniform(-30.f, 30.f));
      ++outliers;
    }
  }
  ASSERT_GT(outliers, 80);
  cv::Matx33d h;
  ASSERT_TRUE(MotionSmoother::fitHomography(g.pos, to, 1.5, h));
  double worst = 0.0;
  for (const cv::Point2f& p : g.pos) worst = std::max(worst, cv::norm(map(h, p) - map(truth, p)));
  EXPECT_LT(worst, 0.15);
  // Deterministic: the same input gives the same model.
  cv::Matx33d again;
  ASSERT_TRUE(MotionSmoother::fitHomography(g.pos, to, 1.5, again));
  EXPECT_EQ(cv::norm(h - again), 0.0);
  // As good as OpenCV's own fit, measured against the truth.
  const cv::Matx33d cvH(cv::findHomography(g.pos, to, cv::RANSAC, 1.5));
  double cvWorst = 0.0;
  for (const cv::Point2f& p : g.pos)
    cvWorst = std::max(cvWorst, cv::norm(map(cvH, p) - map(truth, p)));
  EXPECT_LT(worst, 1.5 * cvWorst + 0.02);
}

TEST(FitHomography, FourPointModelsMatchOpenCV) {
  cv::RNG rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    cv::Point2f src[4], dst[4];
    for (int k = 0; k < 4; ++k) {
      src[k] = cv::Point2f(rng.uniform(0.f, 1280.f), rng.uniform(0.f, 720.f));
      dst[k] = src[k] + cv::Point2f(rng.uniform(-40.f, 40.f), rng.uniform(-40.f, 40.f));
    }
    const cv::Matx33d reference(cv::getPerspectiveTransform(src, dst));
    cv::Matx33d m;
    ASSERT_TRUE(MotionSmoother::fourPoint(src, dst, m));
    for (int k = 0; k < 4; ++k) EXPECT_LT(cv::norm(map(m, src[k]) - dst[k]), 1e-3) << trial;
    // The same model: equal images of points far from the four.
    for (const cv::Point2f p : {cv::Point2f(0, 0), cv::Point2f(1280, 720), cv::Point2f(640, 0)})
      EXPECT_LT(cv::norm(map(m, p) - map(reference, p)), 1e-2 * (1 + cv::norm(map(reference, p))))
          << trial;
  }
  // Three collinear points: no model.
  const cv::Point2f line[4] = {{0, 0}, {10, 10}, {20, 20}, {0, 30}};
  cv::Matx33d m;
  EXPECT_FALSE(MotionSmoother::fourPoint(line, line, m));
}

TEST(FitHomography, FailsWithoutEnoughPoints) {
  const std::vector<cv::Point2f> three = {{0, 0}, {10, 0}, {0, 10}};
  cv::Matx33d h;
  EXPECT_FALSE(MotionSmoother::fitHomography(three, three, 1.5, h));
}

// The least-squares fit keeps every point: with noise it is OpenCV's least-squares fit (method 0,
// Levenberg-Marquardt polished), and one outlier pulls it, as it should for a smooth model.
TEST(FitLeastSquares, MatchesOpenCVsLeastSquaresFit) {
  const cv::Matx33d truth(1.02, 0.03, 12.0, -0.02, 0.98, -7.0, 2e-5, -1e-5, 1.0);
  std::vector<cv::Point2f> from, to;
  cv::RNG rng(3);
  for (int i = 0; i < 300; ++i) {
    from.emplace_back(rng.uniform(0.f, 640.f), rng.uniform(0.f, 480.f));
    to.push_back(map(truth, from.back()) + cv::Point2f(rng.gaussian(0.7), rng.gaussian(0.7)));
  }
  cv::Matx33d h;
  ASSERT_TRUE(MotionSmoother::fitLeastSquares(from, to, h));
  const cv::Matx33d cvH(cv::findHomography(from, to, 0));
  double worst = 0.0;
  for (const cv::Point2f& p : from) worst = std::max(worst, cv::norm(map(h, p) - map(cvH, p)));
  EXPECT_LT(worst, 0.02);
  to[0] += cv::Point2f(200.f, 0.f);
  ASSERT_TRUE(MotionSmoother::fitLeastSquares(from, to, h));
  EXPECT_GT(cv::norm(map(h, from[0]) - map(truth, from[0])), 0.3);
  const std::vector<cv::Point2f> three = {{0, 0}, {10, 0}, {0, 10}};
  EXPECT_FALSE(MotionSmoother::fitLeastSquares(three, three, h));
}

std::vector<std::pair<int, int>> edgesOf(const Grid& g) {
  std::set<std::pair<int, int>> edges;
  for (const cv::Vec3i& t : g.tris)
    for (int k = 0; k < 3; ++k)
      edges.emplace(std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3]));
  return {edges.begin(), edges.end()};
}

// (lambda L + diag(c + ridge)) x = b, dense.
std::vector<cv::Point2d> denseScreened(const std::vector<std::pair<int, int>>& edges,
                                       const std::vector<float>& c,
                                       const std::vector<cv::Point2d>& b, double lambda) {
  const int n = static_cast<int>(c.size());
  cv::Mat1d a = cv::Mat1d::zeros(n, n), rhs(n, 2), x;
  for (const auto& [i, j] : edges) {
    a(i, i) += lambda;
    a(j, j) += lambda;
    a(i, j) -= lambda;
    a(j, i) -= lambda;
  }
  for (int i = 0; i < n; ++i) {
    a(i, i) += c[i] + ScreenedSolver::kRidge;
    rhs(i, 0) = b[i].x;
    rhs(i, 1) = b[i].y;
  }
  cv::solve(a, rhs, x, cv::DECOMP_CHOLESKY);
  std::vector<cv::Point2d> out(n);
  for (int i = 0; i < n; ++i) out[i] = cv::Point2d(x(i, 0), x(i, 1));
  return out;
}

// The exact minimiser of sum c_i |r_i - m_i|^2 + lambda sum_edges |r_i - r_j|^2, from a dense
// solve, for comparison with the smoother's sparse one.
std::vector<cv::Point2f> denseSolution(const Grid& g, const std::vector<cv::Point2f>& model,
                                       const std::vector<cv::Point2f>& measured,
                                       const std::vector<float>& c, double lambda) {
  const int n = static_cast<int>(g.pos.size());
  std::vector<cv::Point2d> b(n);
  for (int i = 0; i < n; ++i) b[i] = c[i] * cv::Point2d(measured[i] - model[i]);
  const std::vector<cv::Point2d> r = denseScreened(edgesOf(g), c, b, lambda);
  std::vector<cv::Point2f> out(n);
  for (int i = 0; i < n; ++i) out[i] = model[i] + cv::Point2f(r[i]);
  return out;
}

TEST(MotionSmoother, EveryFrameMatchesADenseSolve) {
  // The pattern is analysed once in setMesh; frames with different confidences must each give
  // the exact minimiser. A pure translation makes the homography exact, so only the solve is
  // compared.
  const Grid g = grid(9, 8, 30.f);
  const int n = static_cast<int>(g.pos.size());
  MotionSmoother smoother;
  smoother.setMesh(g.tris, n);
  cv::RNG rng(11);
  for (int frame = 0; frame < 3; ++frame) {
    const cv::Point2f shift(2.f + frame, -1.f);
    std::vector<cv::Point2f> model(n), measured(n);
    std::vector<float> c(n);
    for (int i = 0; i < n; ++i) {
      model[i] = g.pos[i] + shift;
      // A smooth bulge on most nodes, garbage on a few unreliable ones.
      const float bulge = 2.f * std::sin(0.02f * g.pos[i].x + frame);
      measured[i] = model[i] + cv::Point2f(bulge, 0.f);
      c[i] = rng.uniform(0.0, 1.0) < 0.15 ? 0.f : (i % 9 == 0 ? 0.05f : 1.f);
      if (c[i] == 0.f) measured[i] += cv::Point2f(rng.uniform(-9.f, 9.f), rng.uniform(-9.f, 9.f));
    }
    std::vector<cv::Point2f> current = measured;
    // RANSAC may absorb part of the bulge into the homography: compare against the dense solve
    // about the homography the smoother itself fits.
    std::vector<cv::Point2f> rf, rt;
    for (int i = 0; i < n; ++i)
      if (c[i] > 0.f) rf.push_back(g.pos[i]), rt.push_back(measured[i]);
    cv::Matx33d h;
    ASSERT_TRUE(MotionSmoother::fitHomography(rf, rt, SmootherOptions().ransacThreshold, h));
    std::vector<cv::Point2f> fitted(n);
    for (int i = 0; i < n; ++i) fitted[i] = map(h, g.pos[i]);
    const std::vector<cv::Point2f> expected =
        denseSolution(g, fitted, measured, c, SmootherOptions().stiffness);
    ASSERT_TRUE(smoother.smooth(g.pos, current, c));
    for (int i = 0; i < n; ++i) EXPECT_LT(cv::norm(current[i] - expected[i]), 1e-3) << i;
  }
}

double maxError(const std::vector<cv::Point2d>& a, const std::vector<cv::Point2d>& b) {
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, cv::norm(a[i] - b[i]));
  return worst;
}

TEST(ScreenedSolver, KeepsItsFactorWhileFewConfidencesChange) {
  const Grid g = grid(14, 12, 20.f);
  const int n = static_cast<int>(g.pos.size());
  const std::vector<std::pair<int, int>> edges = edgesOf(g);
  const double lambda = 4.0;
  ScreenedSolver solver;
  solver.setGraph(edges, n, lambda);
  cv::RNG rng(5);
  std::vector<float> c(n, 1.f);
  std::vector<cv::Point2d> b(n), x;
  for (int i = 0; i < n; ++i) b[i] = cv::Point2d(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
  ScreenedSolverStats stats;

  // The first solve factorises: exact.
  ASSERT_TRUE(solver.solve(c, b, x, &stats));
  EXPECT_TRUE(stats.refactored);
  EXPECT_LT(maxError(x, denseScreened(edges, c, b, lambda)), 1e-9);

  // A tenth of the nodes lose their confidence, a whole patch of them included: conjugate
  // gradients on the kept factor, within the tolerance of the exact solution.
  for (int i = 0; i < n; ++i)
    if (rng.uniform(0.0, 1.0) < 0.06 || (i % 14 < 3 && i / 14 < 3)) c[i] = 0.f;
  ASSERT_TRUE(solver.solve(c, b, x, &stats));
  EXPECT_FALSE(stats.refactored);
  EXPECT_GT(stats.iterations, 0);
  EXPECT_LE(stats.iterations, ScreenedSolver::kMaxIterations);
  EXPECT_LT(maxError(x, denseScreened(edges, c, b, lambda)), ScreenedSolver::kTolerance);

  // Boundary-like weights and a new right-hand side: still the kept factor.
  for (int i = 0; i < n; i += 13) c[i] = 0.05f;
  for (int i = 0; i < n; ++i) b[i] = cv::Point2d(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
  ASSERT_TRUE(solver.solve(c, b, x, &stats));
  EXPECT_FALSE(stats.refactored);
  EXPECT_LT(maxError(x, denseScreened(edges, c, b, lambda)), ScreenedSolver::kTolerance);

  // Most confidences changed: factorised anew, exact again.
  for (int i = 0; i < n; ++i) c[i] = rng.uniform(0.0, 1.0) < 0.7 ? 0.f : 0.5f;
  ASSERT_TRUE(solver.solve(c, b, x, &stats));
  EXPECT_TRUE(stats.refactored);
  EXPECT_LT(maxError(x, denseScreened(edges, c, b, lambda)), 1e-9);

  // The same system again: the kept factor is its own, so no iterations at all.
  ASSERT_TRUE(solver.solve(c, b, x, &stats));
  EXPECT_FALSE(stats.refactored);
  EXPECT_EQ(stats.iterations, 0);
  EXPECT_LT(maxError(x, denseScreened(edges, c, b, lambda)), 1e-9);
}

TEST(ScreenedSolver, AFactorPreparedWithTheMeshServesTheFirstSolve) {
  // A mesh edit factorises for the flags it knows; the next frame's solve only iterates.
  const Grid g = grid(10, 9, 20.f);
  const int n = static_cast<int>(g.pos.size());
  const std::vector<std::pair<int, int>> edges = edgesOf(g);
  ScreenedSolver solver;
  solver.setGraph(edges, n, 4.0);
  std::vector<float> c(n, 1.f);
  for (int i = 0; i < n; i += 7) c[i] = 0.f;
  ASSERT_TRUE(solver.factorise(c));
  EXPECT_FALSE(solver.factorise(std::vector<float>(n - 1, 1.f)));
  cv::RNG rng(8);
  std::vector<cv::Point2d> b(n), x;
  for (int i = 0; i < n; ++i) b[i] = cv::Point2d(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
  for (int i = 3; i < n; i += 11) c[i] = 0.f;  // the next frame flags a few more
  ScreenedSolverStats stats;
  ASSERT_TRUE(solver.solve(c, b, x, &stats));
  EXPECT_FALSE(stats.refactored);
  EXPECT_GT(stats.iterations, 0);
  EXPECT_LT(maxError(x, denseScreened(edges, c, b, 4.0)), ScreenedSolver::kTolerance);
}

TEST(ScreenedSolver, RefusesWhatItCannotSolve) {
  ScreenedSolver solver;
  std::vector<cv::Point2d> x;
  EXPECT_FALSE(solver.solve({1.f}, {cv::Point2d(1, 1)}, x));  // no graph
  const Grid g = grid(3, 3, 10.f);
  solver.setGraph(edgesOf(g), 9, 4.0);
  EXPECT_FALSE(solver.solve(std::vector<float>(8, 1.f), std::vector<cv::Point2d>(9), x));
  EXPECT_TRUE(solver.solve(std::vector<float>(9, 1.f), std::vector<cv::Point2d>(9), x));
  EXPECT_EQ(x.size(), 9u);
}

TEST(PatchSampler, EveryLayoutGivesTheSamePatch) {
  // One Y'CbCr picture, chroma constant over 2x2 blocks, written in each YUV layout.
  const int w = 16, h = 12;
  auto Y = [](int x, int y) { return static_cast<uint8_t>(20 + 7 * x + 11 * y); };
  auto U = [](int x, int y) { return static_cast<uint8_t>(100 + 5 * (x / 2) - 3 * (y / 2)); };
  auto V = [](int x, int y) { return static_cast<uint8_t>(140 - 4 * (x / 2) + 6 * (y / 2)); };
  std::vector<uint8_t> luma(w * h), u(w * h / 4), v(w * h / 4), uv(w * h / 2), yuy2(w * h * 2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      luma[y * w + x] = Y(x, y);
      u[(y / 2) * (w / 2) + x / 2] = U(x, y);
      v[(y / 2) * (w / 2) + x / 2] = V(x, y);
      uv[(y / 2) * w + (x / 2) * 2] = U(x, y);
      uv[(y / 2) * w + (x / 2) * 2 + 1] = V(x, y);
      yuy2[y * w * 2 + x * 2] = Y(x, y);
      yuy2[y * w * 2 + (x / 2) * 4 + 1] = U(x, y);
      yuy2[y * w * 2 + (x / 2) * 4 + 3] = V(x, y);
    }
  FrameView i420;
  i420.format = PixelFormat::I420;
  i420.width = w;
  i420.height = h;
  i420.data[0] = luma.data();
  i420.data[1] = u.data();
  i420.data[2] = v.data();
  i420.stride[0] = w;
  i420.stride[1] = i420.stride[2] = w / 2;
  FrameView nv12 = i420;
  nv12.format = PixelFormat::NV12;
  nv12.data[1] = uv.data();
  nv12.stride[1] = w;
  FrameView packed = i420;
  packed.format = PixelFormat::YUY2;
  packed.data[0] = yuy2.data();
  packed.stride[0] = 2 * w;
  FrameView gray = i420;
  gray.format = PixelFormat::GRAY8;

  const cv::Point2f at(7.2f, 5.9f);  // centre pixel (7, 6)
  const PatchSampler::Patch ref = PatchSampler::sample(i420, at);
  ASSERT_TRUE(ref.valid);
  double cb = 0, cr = 0;
  for (int dy = -2, k = 0; dy <= 2; ++dy)
    for (int dx = -2; dx <= 2; ++dx, ++k) {
      EXPECT_EQ(ref.y[k], Y(7 + dx, 6 + dy));
      cb += U(7 + dx, 6 + dy);
      cr += V(7 + dx, 6 + dy);
    }
  EXPECT_FLOAT_EQ(ref.cb, static_cast<float>(cb / 25));
  EXPECT_FLOAT_EQ(ref.cr, static_cast<float>(cr / 25));
  EXPECT_EQ(PatchSampler::difference(ref, PatchSampler::sample(nv12, at)), 0.f);
  EXPECT_EQ(PatchSampler::difference(ref, PatchSampler::sample(packed, at)), 0.f);
  const PatchSampler::Patch g = PatchSampler::sample(gray, at);
  EXPECT_EQ(g.y, ref.y);
  EXPECT_EQ(g.cb, 128.f);

  // The RGB layouts of one picture agree with each other.
  cv::Mat3b bgr(h, w);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) bgr(y, x) = cv::Vec3b(Y(x, y), U(x, y), V(x, y));
  cv::Mat3b rgb;
  cv::Mat4b bgra, rgba;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  cv::cvtColor(bgr, rgba, cv::COLOR_BGR2RGBA);
  auto view = [&](cv::Mat& m, PixelFormat f) {
    FrameView fv;
    fv.format = f;
    fv.width = w;
    fv.height = h;
    fv.data[0] = m.data;
    fv.stride[0] = static_cast<int>(m.step[0]);
    return fv;
  };
  cv::Mat mb = bgr, mr = rgb, mba = bgra, mra = rgba;
  const PatchSampler::Patch pb = PatchSampler::sample(view(mb, PixelFormat::BGR), at);
  ASSERT_TRUE(pb.valid);
  EXPECT_NE(pb.cb, 128.f);
  // Against BT.601 per pixel: luma exact, chroma means to within the per-pixel rounding.
  double meanCb = 0, meanCr = 0;
  const int cx = 7, cy = 6;  // the pixel nearest `at`
  for (int k = 0; k < PatchSampler::kSamples; ++k) {
    const int x = cx - PatchSampler::kRadius + k % (2 * PatchSampler::kRadius + 1);
    const int y = cy - PatchSampler::kRadius + k / (2 * PatchSampler::kRadius + 1);
    const cv::Vec3b c = bgr(y, x);
    const int luma = (77 * c[2] + 150 * c[1] + 29 * c[0] + 128) >> 8;
    EXPECT_EQ(pb.y[k], luma) << k;
    meanCb += (128 + (((c[0] - luma) * 144 + 128) >> 8)) / double(PatchSampler::kSamples);
    meanCr += (128 + (((c[2] - luma) * 183 + 128) >> 8)) / double(PatchSampler::kSamples);
  }
  EXPECT_NEAR(pb.cb, meanCb, 0.5);
  EXPECT_NEAR(pb.cr, meanCr, 0.5);
  EXPECT_EQ(PatchSampler::difference(pb, PatchSampler::sample(view(mr, PixelFormat::RGB), at)),
            0.f);
  EXPECT_EQ(PatchSampler::difference(pb, PatchSampler::sample(view(mba, PixelFormat::BGRA), at)),
            0.f);
  EXPECT_EQ(PatchSampler::difference(pb, PatchSampler::sample(view(mra, PixelFormat::RGBx), at)),
            0.f);
  EXPECT_FALSE(PatchSampler::sample(i420, {1.f, 6.f}).valid);  // too close to the edge
}

int folded(const std::vector<cv::Point2f>& p, const std::vector<cv::Vec3i>& tris) {
  int n = 0;
  for (const cv::Vec3i& t : tris) n += !(Mesh::signedArea(p, t) > 0.0);
  return n;
}

TEST(MeshStabilizer, UnfoldLeavesNoFoldedTriangle) {
  const Grid g = grid(6, 6, 20.f);
  ASSERT_EQ(folded(g.pos, g.tris), 0);
  const cv::Point2f shift(3.f, -2.f);
  std::vector<cv::Point2f> current(g.pos.size());
  for (size_t i = 0; i < current.size(); ++i) current[i] = g.pos[i] + shift;
  // Node 14 (interior) jumps over its right-hand neighbour.
  current[14] += cv::Point2f(45.f, 0.f);
  ASSERT_GT(folded(current, g.tris), 0);
  std::vector<uint8_t> flags(current.size(), kStable);
  EXPECT_GT(MeshStabilizer::unfold(g.pos, current, g.tris, flags), 0);
  EXPECT_EQ(folded(current, g.tris), 0);
  EXPECT_LT(cv::norm(current[14] - (g.pos[14] + shift)), 0.1);  // follows the others
  EXPECT_TRUE(flags[14] & kFlipped);
  EXPECT_EQ(flags[0], kStable);
  EXPECT_EQ(current[0], g.pos[0] + shift);  // away from the fold: untouched

  // The whole mesh mirrored: nothing to follow, and still no fold leaves.
  for (size_t i = 0; i < current.size(); ++i)
    current[i] = cv::Point2f(400.f - g.pos[i].x, g.pos[i].y);
  ASSERT_EQ(folded(current, g.tris), static_cast<int>(g.tris.size()));
  EXPECT_EQ(MeshStabilizer::unfold(g.pos, current, g.tris, flags), static_cast<int>(g.tris.size()));
  EXPECT_EQ(folded(current, g.tris), 0);

  // Nothing folded: nothing moves.
  std::vector<cv::Point2f> fine = g.pos;
  EXPECT_EQ(MeshStabilizer::unfold(g.pos, fine, g.tris, flags), 0);
  EXPECT_EQ(fine, g.pos);
}

}  // namespace
}  // namespace retexture
