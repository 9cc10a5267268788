// SPDX-License-Identifier: GPL-3.0-or-later
// retexture-spring-solver-bench: the spring network's fine stage by our Eigen Gauss-Newton and by
// Ceres Solver on the same springs (issue 17: use Ceres, or Eigen if it measures faster).
#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "mapping/spring_network.hpp"

namespace {

using retexture::SpringAnchor;
using retexture::SpringNetwork;
using Clock = std::chrono::steady_clock;

// The fine (6 px) lattice over a 1280x720 frame's cloth-sized region, folded: normals of the
// height field h = A sin(2 pi x / L) cos(2 pi y / M), so rest lengths vary across the lattice.
struct Scene {
  SpringNetwork net;
  std::vector<cv::Vec2d> start;
  std::vector<SpringAnchor> anchors;
};

Scene makeScene(int rows, int cols, double spacing) {
  Scene s;
  s.net.setLattice(rows, cols);
  std::vector<cv::Point2f> screen;
  std::vector<cv::Vec3d> normals;
  const double a = 40.0, l = 180.0, m = 260.0, pi = 3.14159265358979;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const double x = c * spacing, y = r * spacing;
      const double hx = a * 2 * pi / l * std::cos(2 * pi * x / l) * std::cos(2 * pi * y / m);
      const double hy = -a * 2 * pi / m * std::sin(2 * pi * x / l) * std::sin(2 * pi * y / m);
      cv::Vec3d n(-hx, -hy, 1.0);
      normals.push_back(n / cv::norm(n));
      screen.emplace_back(static_cast<float>(x), static_cast<float>(y));
      s.start.emplace_back(x, y);
    }
  s.net.setRestLengths(screen, normals, std::vector<uint8_t>(screen.size(), 1), 0.1);
  // The centre node held (the gauge), as a feature point would.
  SpringAnchor hold;
  hold.node[0] = s.net.index(rows / 2, cols / 2);
  hold.w[0] = 1.0;
  hold.target = s.start[hold.node[0]];
  hold.weight = 50.0;
  s.anchors.push_back(hold);
  return s;
}

struct SpringResidual {
  double rest, sqrtWeight;
  template <typename T>
  bool operator()(const T* a, const T* b, T* r) const {
    const T dx = a[0] - b[0], dy = a[1] - b[1];
    r[0] = sqrtWeight * (ceres::sqrt(dx * dx + dy * dy + T(1e-18)) - rest);
    return true;
  }
};

struct AnchorResidual {
  double x, y, sqrtWeight;
  template <typename T>
  bool operator()(const T* u, T* r) const {
    r[0] = sqrtWeight * (u[0] - x);
    r[1] = sqrtWeight * (u[1] - y);
    return true;
  }
};

double ms(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Ceres on the same energy: one residual per spring, autodiff, `iterations` trust-region steps.
double solveCeres(const Scene& s, ceres::LinearSolverType solver, int iterations,
                  std::vector<cv::Vec2d>& u, double& setupMs) {
  const Clock::time_point t0 = Clock::now();
  ceres::Problem problem;
  for (const SpringNetwork::Spring& sp : s.net.springs())
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SpringResidual, 1, 2, 2>(
                                 new SpringResidual{sp.rest, std::sqrt(sp.weight)}),
                             nullptr, u[sp.a].val, u[sp.b].val);
  for (const SpringAnchor& a : s.anchors)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<AnchorResidual, 2, 2>(
                                 new AnchorResidual{a.target[0], a.target[1], std::sqrt(a.weight)}),
                             nullptr, u[a.node[0]].val);
  setupMs = ms(t0);
  ceres::Solver::Options o;
  o.linear_solver_type = solver;
  o.max_num_iterations = iterations;
  o.num_threads = 2;
  o.function_tolerance = o.gradient_tolerance = o.parameter_tolerance = 0.0;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  return 2.0 * summary.final_cost;  // Ceres' cost is half the sum of squares
}

}  // namespace

int main() {
  const int rows = 100, cols = 120, iterations = 5;  // 600 x 714 px at 6 px: 12,000 nodes
  std::printf("spring network, fine stage: %d x %d nodes, %d iterations, 2 threads\n\n", rows, cols,
              iterations);
  std::printf("| solver | setup ms | solve ms | energy before | energy after |\n");
  std::printf("| --- | ---: | ---: | ---: | ---: |\n");
  for (int run = 0; run < 3; ++run) {
    Scene s = makeScene(rows, cols, 6.0);
    const double before = s.net.energy(s.start, s.anchors);
    Clock::time_point t;
    // Ours at the engine's 5 steps, and longer: what energy Ceres' 5 steps reach, and when.
    for (int steps : {iterations, 4 * iterations}) {
      std::vector<cv::Vec2d> u = s.start;
      t = Clock::now();
      const double e = s.net.solve(u, s.anchors, steps);
      std::printf("| Eigen Gauss-Newton + Jacobi CG (ours), %d steps | 0 | %.1f | %.1f | %.1f |\n",
                  steps, ms(t), before, e);
    }
    const std::pair<const char*, ceres::LinearSolverType> solvers[] = {
        {"Ceres, SPARSE_NORMAL_CHOLESKY", ceres::SPARSE_NORMAL_CHOLESKY},
        {"Ceres, CGNR (Jacobi)", ceres::CGNR}};
    for (const auto& [name, type] : solvers) {
      std::vector<cv::Vec2d> c = s.start;
      double setup = 0.0;
      t = Clock::now();
      const double ce = solveCeres(s, type, iterations, c, setup);
      std::printf("| %s, %d steps | %.1f | %.1f | %.1f | %.1f |\n", name, iterations, setup,
                  ms(t) - setup, before, ce);
    }
  }
  return 0;
}
