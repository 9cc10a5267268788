// SPDX-License-Identifier: GPL-3.0-or-later
// PoissonSystem: Dirichlet pixel selection and assembly of L d = b (see the header for the maths).
#include "mapping/poisson_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/IterativeLinearSolvers>
#include <opencv2/imgproc.hpp>

namespace retexture {

namespace {

// sqrt(1 + t^2) - 1 without the cancellation of the naive form (targets are often ~1e-6).
double excess(double t) {
  const double t2 = t * t;
  return t2 / (std::sqrt(1.0 + t2) + 1.0);
}

using Preconditioner = Eigen::DiagonalPreconditioner<double>;
using Solver = Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                                        Preconditioner>;

std::string sizeText(const cv::Size& s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

}  // namespace

Status PoissonSystem::build(const cv::Mat1b& luma, const cv::Mat1b& mask, const Mesh& mesh,
                            const PoissonOptions& options) {
  if (mask.empty()) return Status::error("Poisson mapping: the region mask is empty");
  if (luma.type() != CV_8UC1 || mask.type() != CV_8UC1)
    return Status::error("Poisson mapping: luma and mask must be 8-bit single-channel images");
  if (luma.size() != mask.size())
    return Status::error("Poisson mapping: luma is " + sizeText(luma.size()) + " but the mask is " +
                         sizeText(mask.size()));
  if (options.boundary == PoissonBoundary::MeshEdges && mesh.empty())
    return Status::error("Poisson mapping: the mesh is empty, but mesh-edge boundaries need one");
  bbox_ = cv::boundingRect(mask);
  if (bbox_.empty()) return Status::error("Poisson mapping: the region mask has no pixel set");

  for (int d = -255; d <= 255; ++d) {
    lut1_[d + 255] = excess(options.k1 * d / 255.0);
    lut2_[d + 255] = excess(options.k2 * d / 255.0);
  }

  // Backward differences at every bbox pixel; the pixel left of (above) the bbox is read from the
  // frame, so eq. 7 sees the true gradient on the outline too.
  region_ = mask(bbox_) != 0;
  dx_.create(bbox_.size());
  dy_.create(bbox_.size());
  index_.create(bbox_.size());
  fixed_ = cv::Mat2d(bbox_.size(), cv::Vec2d(0.0, 0.0));
  for (int i = 0; i < bbox_.height; ++i) {
    const int y = bbox_.y + i;
    const uchar* row = luma.ptr(y);
    const uchar* above = luma.ptr(y > 0 ? y - 1 : y);
    const uchar* in = region_.ptr(i);
    short* dx = dx_.ptr<short>(i);
    short* dy = dy_.ptr<short>(i);
    int* index = index_.ptr<int>(i);
    for (int j = 0; j < bbox_.width; ++j) {
      const int x = bbox_.x + j;
      dx[j] = static_cast<short>(row[x] - row[x > 0 ? x - 1 : x]);
      dy[j] = static_cast<short>(row[x] - above[x]);
      index[j] = in[j] ? 0 : kOutside;
    }
  }

  if (options.boundary == PoissonBoundary::MeshEdges) {
    Status s = markMeshEdges(mesh);
    if (!s) return s;
  }
  anchorFreeParts();
  assemble();
  return Status::success();
}

void PoissonSystem::fix(int i, int j) {
  index_(i, j) = kFixed;
  fixed_(i, j) = cv::Vec2d(lut1_[dx_(i, j) + 255], lut1_[dy_(i, j) + 255]);  // eq. 7
}

Status PoissonSystem::markMeshEdges(const Mesh& mesh) {
  const int nodes = static_cast<int>(mesh.positions.size());
  std::vector<std::pair<int, int>> edges;
  edges.reserve(mesh.triangles.size() * 3);
  for (const cv::Vec3i& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      int a = t[k], b = t[(k + 1) % 3];
      if (a < 0 || b < 0 || a >= nodes || b >= nodes)
        return Status::error("Poisson mapping: a mesh triangle refers to a node out of range");
      if (a > b) std::swap(a, b);
      edges.emplace_back(a, b);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  const cv::Point origin = bbox_.tl();
  for (const auto& [a, b] : edges) {
    const cv::Point2f& pa = mesh.positions[a];
    const cv::Point2f& pb = mesh.positions[b];
    cv::LineIterator it(bbox_.size(), cv::Point(cvRound(pa.x), cvRound(pa.y)) - origin,
                        cv::Point(cvRound(pb.x), cvRound(pb.y)) - origin, 8);
    for (int n = 0; n < it.count; ++n, ++it) {
      const cv::Point p = it.pos();
      if (index_(p.y, p.x) != kOutside) fix(p.y, p.x);
    }
  }
  return Status::success();
}

void PoissonSystem::anchorFreeParts() {
  // A 4-connected part of the region without a Dirichlet pixel would make L singular; pin the
  // pixel nearest its centroid (the whole region's single anchor in Free mode).
  cv::Mat1i labels;
  cv::Mat stats, centroids;
  const int parts = cv::connectedComponentsWithStats(region_, labels, stats, centroids, 4, CV_32S);
  std::vector<uchar> pinned(parts, 0);
  std::vector<double> best(parts, std::numeric_limits<double>::infinity());
  std::vector<cv::Point> where(parts);
  for (int i = 0; i < bbox_.height; ++i) {
    const int* label = labels.ptr<int>(i);
    const int* index = index_.ptr<int>(i);
    for (int j = 0; j < bbox_.width; ++j) {
      const int l = label[j];
      if (l == 0 || pinned[l]) continue;
      if (index[j] == kFixed) {
        pinned[l] = 1;
        continue;
      }
      const double ex = j - centroids.at<double>(l, 0), ey = i - centroids.at<double>(l, 1);
      const double d2 = ex * ex + ey * ey;
      if (d2 < best[l]) {
        best[l] = d2;
        where[l] = cv::Point(j, i);
      }
    }
  }
  for (int l = 1; l < parts; ++l)
    if (!pinned[l]) fix(where[l].y, where[l].x);
}

void PoissonSystem::assemble() {
  int n = 0;
  for (int i = 0; i < bbox_.height; ++i) {
    int* index = index_.ptr<int>(i);
    for (int j = 0; j < bbox_.width; ++j)
      if (index[j] >= 0) index[j] = n++;
  }
  rhs_.setZero(n, 2);
  matrix_.resize(n, n);
  matrix_.reserve(5 * static_cast<Eigen::Index>(n));

  const int w = bbox_.width, h = bbox_.height;
  // Unknowns are numbered in scan order, so up < left < self < right < down: every column can be
  // written in order with the low-level insertBack, with no triplet sort.
  for (int i = 0; i < h; ++i) {
    const int* index = index_.ptr<int>(i);
    const int* up = i > 0 ? index_.ptr<int>(i - 1) : nullptr;
    const int* down = i + 1 < h ? index_.ptr<int>(i + 1) : nullptr;
    const short* dx = dx_.ptr<short>(i);
    const short* dy = dy_.ptr<short>(i);
    const short* dyDown = down ? dy_.ptr<short>(i + 1) : nullptr;
    for (int j = 0; j < w; ++j) {
      const int k = index[j];
      if (k < 0) continue;
      double bu = 0.0, bv = 0.0;
      int degree = 0;
      // Adds the neighbour q's coupling; sign +1 for an edge into this pixel, -1 out of it.
      auto neighbour = [&](int q, int qi, int qj, double tu, double tv, double sign) {
        if (q == kOutside) return;
        ++degree;
        bu += sign * tu;
        bv += sign * tv;
        if (q == kFixed) {
          const cv::Vec2d& f = fixed_(qi, qj);
          bu += f[0];
          bv += f[1];
        }
      };
      if (up) neighbour(up[j], i - 1, j, lut2_[dy[j] + 255], lut1_[dy[j] + 255], 1.0);
      if (j > 0) neighbour(index[j - 1], i, j - 1, lut1_[dx[j] + 255], lut2_[dx[j] + 255], 1.0);
      if (j + 1 < w)
        neighbour(index[j + 1], i, j + 1, lut1_[dx[j + 1] + 255], lut2_[dx[j + 1] + 255], -1.0);
      if (down)
        neighbour(down[j], i + 1, j, lut2_[dyDown[j] + 255], lut1_[dyDown[j] + 255], -1.0);
      matrix_.startVec(k);
      if (up && up[j] >= 0) matrix_.insertBack(up[j], k) = -1.0;
      if (j > 0 && index[j - 1] >= 0) matrix_.insertBack(index[j - 1], k) = -1.0;
      matrix_.insertBack(k, k) = degree;
      if (j + 1 < w && index[j + 1] >= 0) matrix_.insertBack(index[j + 1], k) = -1.0;
      if (down && down[j] >= 0) matrix_.insertBack(down[j], k) = -1.0;
      rhs_(k, 0) = bu;
      rhs_(k, 1) = bv;
    }
  }
  matrix_.finalize();
}

// CG on both displacement columns with one analysed matrix; the initial guess 0 is û = u0.
Status PoissonSystem::solve(const PoissonOptions& options, Rhs& x, SolveReport& report) const {
  const Eigen::SparseMatrix<double>& a = matrix_;
  Solver cg;
  cg.setTolerance(options.tolerance);
  cg.setMaxIterations(std::max(1, options.maxIterations));
  cg.compute(a);
  if (cg.info() != Eigen::Success)
    return Status::error("Poisson mapping: the preconditioner could not be computed");
  x.setZero(unknowns(), 2);
  for (int c = 0; c < 2; ++c) {
    const Eigen::VectorXd b = rhs_.col(c);
    Eigen::VectorXd xc = cg.solveWithGuess(b, Eigen::VectorXd::Zero(b.size()));
    report.iterations = std::max(report.iterations, static_cast<int>(cg.iterations()));
    if (cg.info() != Eigen::Success)
      return Status::error("Poisson mapping: conjugate gradients did not converge in " +
                           std::to_string(cg.iterations()) + " iterations (residual " +
                           std::to_string(cg.error()) + ", tolerance " +
                           std::to_string(options.tolerance) + ")");
    const double bn = b.norm();
    if (bn > 0.0) report.residual = std::max(report.residual, (a * xc - b).norm() / bn);
    x.col(c) = xc;
  }
  return Status::success();
}

cv::Mat2d PoissonSystem::displacement(const Rhs& x) const {
  cv::Mat2d out(bbox_.size(), cv::Vec2d(0.0, 0.0));
  for (int i = 0; i < bbox_.height; ++i) {
    const int* index = index_.ptr<int>(i);
    cv::Vec2d* row = out.ptr<cv::Vec2d>(i);
    const cv::Vec2d* fixed = fixed_.ptr<cv::Vec2d>(i);
    for (int j = 0; j < bbox_.width; ++j) {
      if (index[j] >= 0)
        row[j] = cv::Vec2d(x(index[j], 0), x(index[j], 1));
      else if (index[j] == kFixed)
        row[j] = fixed[j];
    }
  }
  return out;
}

}  // namespace retexture
