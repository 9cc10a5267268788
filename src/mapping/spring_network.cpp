// SPDX-License-Identifier: GPL-3.0-or-later
// SpringNetwork: lattice springs, rest lengths through the normals, Gauss-Newton normal equations.
#include "mapping/spring_network.hpp"

#include <algorithm>
#include <cmath>

namespace retexture {

namespace {

// Surface length of the screen vector d on the plane with normal n (orthographic: the depth
// change along d is -(n_x d_x + n_y d_y) / n_z).
double surfaceLength(cv::Vec2d d, const cv::Vec3d& n) {
  const double dz = (n[0] * d[0] + n[1] * d[1]) / std::max(n[2], 1e-3);
  return std::sqrt(d.dot(d) + dz * dz);
}

// Levenberg-Marquardt damping of the Gauss-Newton steps (relative to the diagonal) and a floor
// that fixes the gauge (the energy does not see a rigid move of the texture).
constexpr double kDamping = 1e-3;
constexpr double kGauge = 1e-6;
// The fine lattice's steps by Jacobi-preconditioned conjugate gradients, started from zero: the
// coarse stage leaves little to do, and a sparse Cholesky of 20k unknowns cost ten times more
// (1280x720 cloth key frame: about 200 ms per factorisation).
constexpr int kCgIterations = 80;
constexpr double kCgTolerance = 1e-3;

}  // namespace

void SpringNetwork::setLattice(int rows, int cols) {
  rows_ = std::max(rows, 1);
  cols_ = std::max(cols, 1);
  springs_.clear();
  for (int r = 0; r < rows_; ++r)
    for (int c = 0; c < cols_; ++c) {
      const int i = index(r, c);
      if (c + 1 < cols_) springs_.push_back({i, index(r, c + 1), 0.0, 1.0});
      if (r + 1 < rows_) springs_.push_back({i, index(r + 1, c), 0.0, 1.0});
      if (r + 1 < rows_ && c + 1 < cols_) springs_.push_back({i, index(r + 1, c + 1), 0.0, 1.0});
      if (r + 1 < rows_ && c > 0) springs_.push_back({i, index(r + 1, c - 1), 0.0, 1.0});
    }
  buildPattern();
}

void SpringNetwork::buildPattern() {
  const int n = nodes();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(n) * 9 * 4);
  auto block = [&](int a, int b) {
    for (int k = 0; k < 2; ++k)
      for (int l = 0; l < 2; ++l) t.emplace_back(2 * a + k, 2 * b + l, 0.0);
  };
  for (int a = 0; a < n; ++a) block(a, a);
  for (const Spring& s : springs_) {
    block(s.a, s.b);
    block(s.b, s.a);
  }
  hessian_.resize(2 * n, 2 * n);
  hessian_.setFromTriplets(t.begin(), t.end());
  hessian_.makeCompressed();
  gradient_.setZero(2 * n);
  blockStart_.assign(static_cast<size_t>(n), {});
  const int* outer = hessian_.outerIndexPtr();
  const int* inner = hessian_.innerIndexPtr();
  for (int b = 0; b < n; ++b)
    for (int p = outer[2 * b]; p < outer[2 * b + 1]; ++p)
      if (inner[p] % 2 == 0) blockStart_[inner[p] / 2].push_back({b, p});
}

void SpringNetwork::setRestLengths(const std::vector<cv::Point2f>& screen,
                                   const std::vector<cv::Vec3d>& n,
                                   const std::vector<uint8_t>& inside, double outsideWeight) {
  for (Spring& s : springs_) {
    const cv::Vec2d d(screen[s.b].x - screen[s.a].x, screen[s.b].y - screen[s.a].y);
    cv::Vec3d nij = n[s.a] + n[s.b];
    const double len = cv::norm(nij);
    nij = len > 1e-9 ? nij / len : cv::Vec3d(0, 0, 1);
    s.rest = surfaceLength(d, nij);
    s.weight = inside[s.a] && inside[s.b] ? 1.0 : outsideWeight;
  }
}

void SpringNetwork::addBlock(int a, int b, double w, const cv::Matx22d& m) {
  double* v = hessian_.valuePtr();
  const int* outer = hessian_.outerIndexPtr();
  for (const auto& [node, p] : blockStart_[a]) {
    if (node != b) continue;
    const int q = outer[2 * b + 1] + (p - outer[2 * b]);
    v[p] += w * m(0, 0);
    v[p + 1] += w * m(1, 0);
    v[q] += w * m(0, 1);
    v[q + 1] += w * m(1, 1);
    return;
  }
}

void SpringNetwork::assemble(const std::vector<cv::Vec2d>& u,
                             const std::vector<SpringAnchor>& anchors) {
  std::fill(hessian_.valuePtr(), hessian_.valuePtr() + hessian_.nonZeros(), 0.0);
  gradient_.setZero();
  for (const Spring& s : springs_) {
    const cv::Vec2d d = u[s.a] - u[s.b];
    const double len = std::sqrt(d.dot(d));
    if (!(len > 1e-9)) continue;
    const cv::Vec2d e = d / len;
    const double r = len - s.rest;
    const cv::Matx22d ee(e[0] * e[0], e[0] * e[1], e[1] * e[0], e[1] * e[1]);
    addBlock(s.a, s.a, s.weight, ee);
    addBlock(s.b, s.b, s.weight, ee);
    addBlock(s.a, s.b, -s.weight, ee);
    addBlock(s.b, s.a, -s.weight, ee);
    gradient_[2 * s.a] += s.weight * r * e[0];
    gradient_[2 * s.a + 1] += s.weight * r * e[1];
    gradient_[2 * s.b] -= s.weight * r * e[0];
    gradient_[2 * s.b + 1] -= s.weight * r * e[1];
  }
  const cv::Matx22d eye = cv::Matx22d::eye();
  for (const SpringAnchor& a : anchors) {
    cv::Vec2d r = -a.target;
    for (int k = 0; k < 4; ++k) r += a.w[k] * u[a.node[k]];
    for (int k = 0; k < 4; ++k) {
      if (a.w[k] == 0.0) continue;
      for (int l = 0; l < 4; ++l)
        if (a.w[l] != 0.0) addBlock(a.node[k], a.node[l], a.weight * a.w[k] * a.w[l], eye);
      gradient_[2 * a.node[k]] += a.weight * a.w[k] * r[0];
      gradient_[2 * a.node[k] + 1] += a.weight * a.w[k] * r[1];
    }
  }
}

double SpringNetwork::energy(const std::vector<cv::Vec2d>& u,
                             const std::vector<SpringAnchor>& anchors) const {
  double e = 0.0;
  for (const Spring& s : springs_) {
    const double r = cv::norm(u[s.a] - u[s.b]) - s.rest;
    e += s.weight * r * r;
  }
  for (const SpringAnchor& a : anchors) {
    cv::Vec2d r = -a.target;
    for (int k = 0; k < 4; ++k) r += a.w[k] * u[a.node[k]];
    e += a.weight * r.dot(r);
  }
  return e;
}

double SpringNetwork::solve(std::vector<cv::Vec2d>& u, const std::vector<SpringAnchor>& anchors,
                            int iterations, const Eigen::SparseMatrix<double>* basis) {
  using Sparse = Eigen::SparseMatrix<double>;
  Eigen::SimplicialLDLT<Sparse> coarse;
  bool coarseAnalysed = false;
  for (int it = 0; it < iterations; ++it) {
    assemble(u, anchors);
    Sparse h = basis ? Sparse(basis->transpose() * hessian_ * *basis) : hessian_;
    Eigen::VectorXd g = basis ? Eigen::VectorXd(basis->transpose() * gradient_) : gradient_;
    for (int k = 0; k < h.rows(); ++k) h.coeffRef(k, k) += kDamping * h.coeff(k, k) + kGauge;
    Eigen::VectorXd step;
    if (basis) {
      if (!coarseAnalysed) {
        coarse.analyzePattern(h);
        coarseAnalysed = true;
      }
      coarse.factorize(h);
      if (coarse.info() != Eigen::Success) break;
      step = coarse.solve(-g);
    } else {
      Eigen::ConjugateGradient<Sparse, Eigen::Lower | Eigen::Upper> cg;
      cg.setMaxIterations(kCgIterations);
      cg.setTolerance(kCgTolerance);
      cg.compute(h);
      step = cg.solve(-g);
      if (cg.info() == Eigen::NumericalIssue) break;
    }
    const Eigen::VectorXd du = basis ? Eigen::VectorXd(*basis * step) : step;
    for (size_t i = 0; i < u.size(); ++i) u[i] += cv::Vec2d(du[2 * i], du[2 * i + 1]);
  }
  return energy(u, anchors);
}

}  // namespace retexture
