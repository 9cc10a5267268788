// SPDX-License-Identifier: GPL-3.0-or-later
// PoissonSystem: Dirichlet pixel selection and assembly of L d = b (see the header for the maths).
#include "mapping/poisson_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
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
// Lower: the matrix stores its lower triangle only (see assemble()).
using Solver = Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower, Preconditioner>;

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

  luma_ = luma;  // a header: differences are read from the frame when needed
  index_.create(bbox_.size());
  const cv::Mat1b region = mask(bbox_);
  for (int i = 0; i < bbox_.height; ++i) {
    const uchar* in = region.ptr(i);
    int* index = index_.ptr<int>(i);
    for (int j = 0; j < bbox_.width; ++j) index[j] = in[j] ? 0 : kOutside;
  }

  if (options.boundary == PoissonBoundary::MeshEdges) {
    Status s = markMeshEdges(mesh);
    if (!s) return s;
  }
  anchorFreeParts(region);
  assemble();
  return Status::success();
}

cv::Vec2d PoissonSystem::fixedValue(int i, int j) const {
  // eq. 7 with the backward differences read from the frame (the left / upper neighbour may lie
  // outside the region); 0 on the frame's first column / row.
  const int x = bbox_.x + j, y = bbox_.y + i;
  const uchar* row = luma_.ptr(y);
  const int dx = x > 0 ? row[x] - row[x - 1] : 0;
  const int dy = y > 0 ? row[x] - luma_(y - 1, x) : 0;
  return {lut1_[dx + 255], lut1_[dy + 255]};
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

  // Unclipped and left to right, so that the pixels of an edge do not depend on the bbox or on the
  // edge's direction (the same pixels cv::line draws). Only edges that leave the frame far (a
  // lost node) are clipped to the bbox, so that they cannot cost millions of steps.
  const cv::Rect sane(-bbox_.x - luma_.cols, -bbox_.y - luma_.rows, 3 * luma_.cols, 3 * luma_.rows);
  auto toBbox = [&](const cv::Point2f& p, cv::Point& q) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) return false;
    const double x = std::clamp(p.x - bbox_.x, -1e7f, 1e7f),
                 y = std::clamp(p.y - bbox_.y, -1e7f, 1e7f);
    q = cv::Point(cvRound(x), cvRound(y));
    return true;
  };
  for (const auto& [a, b] : edges) {
    cv::Point pa, pb;
    if (!toBbox(mesh.positions[a], pa) || !toBbox(mesh.positions[b], pb)) continue;
    cv::LineIterator it = sane.contains(pa) && sane.contains(pb)
                              ? cv::LineIterator(pa, pb, 8, true)
                              : cv::LineIterator(bbox_.size(), pa, pb, 8, true);
    for (int n = 0; n < it.count; ++n, ++it) {
      const cv::Point p = it.pos();
      if (p.x >= 0 && p.y >= 0 && p.x < bbox_.width && p.y < bbox_.height &&
          index_(p.y, p.x) != kOutside)
        index_(p.y, p.x) = kFixed;
    }
  }
  return Status::success();
}

void PoissonSystem::anchorFreeParts(const cv::Mat1b& region) {
  // A 4-connected part of the region without a Dirichlet pixel would make L singular; pin the
  // pixel nearest its centroid (the whole region's single anchor in Free mode).
  cv::Mat1i& labels = parts_;
  cv::Mat stats, centroids;
  anchors_.clear();
  anchorShift_.clear();
  const int parts = cv::connectedComponentsWithStats(region, labels, stats, centroids, 4, CV_32S);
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
    if (!pinned[l]) {
      index_(where[l].y, where[l].x) = kFixed;
      anchors_.emplace_back(where[l], l);
    }
  if (anchors_.empty()) parts_.release();  // only centring reads the labels
}

void PoissonSystem::centreAnchoredParts(Rhs& x) {
  anchorShift_.clear();
  if (anchors_.empty()) return;
  // slot: label -> its anchor's index, -1 for a pinned part.
  std::vector<int> slot(static_cast<size_t>(anchors_.back().second) + 1, -1);
  for (size_t a = 0; a < anchors_.size(); ++a) slot[anchors_[a].second] = static_cast<int>(a);
  // f(anchor, i, j, unknown index or kFixed) over the pixels of the anchored parts.
  auto forAnchored = [&](auto&& f) {
    for (int i = 0; i < bbox_.height; ++i) {
      const int* label = parts_[i];
      const int* index = index_[i];
      for (int j = 0; j < bbox_.width; ++j) {
        const int l = label[j];
        if (l > 0 && l < static_cast<int>(slot.size()) && slot[l] >= 0) f(slot[l], i, j, index[j]);
      }
    }
  };
  std::vector<cv::Vec2d> shift(anchors_.size(), cv::Vec2d(0.0, 0.0));
  std::vector<int> count(anchors_.size(), 0);
  forAnchored([&](int a, int i, int j, int k) {
    shift[a] -= k >= 0 ? cv::Vec2d(x(k, 0), x(k, 1)) : fixedValue(i, j);
    ++count[a];
  });
  for (size_t a = 0; a < anchors_.size(); ++a) {
    shift[a] = count[a] > 1 ? shift[a] / count[a] : cv::Vec2d(0.0, 0.0);
    const cv::Point p = anchors_[a].first;
    if (count[a] > 1) anchorShift_[p.y * bbox_.width + p.x] = shift[a];
  }
  forAnchored([&](int a, int, int, int k) {
    if (k < 0) return;
    x(k, 0) += shift[a][0];
    x(k, 1) += shift[a][1];
  });
}

void PoissonSystem::assemble() {
  int n = 0;
  for (int i = 0; i < bbox_.height; ++i) {
    int* index = index_.ptr<int>(i);
    for (int j = 0; j < bbox_.width; ++j)
      if (index[j] >= 0) index[j] = n++;
  }
  rhs_.resize(n, 2);
  matrix_.resize(n, n);
  matrix_.resizeNonZeros(3 * static_cast<Eigen::Index>(n));
  int* outer = matrix_.outerIndexPtr();
  int* inner = matrix_.innerIndexPtr();
  double* value = matrix_.valuePtr();
  int nnz = 0;
  absNorm2_[0] = absNorm2_[1] = 0.0;

  // Only the lower triangle is stored: without OpenMP, Eigen's symmetric product reads it once per
  // CG iteration, which beats the full matrix (half the memory traffic and first-touch pages).
  // Unknowns are numbered in scan order, so column k holds k < right < down, written in order
  // directly, with no triplet sort.
  const int w = bbox_.width, h = bbox_.height;
  for (int i = 0; i < h; ++i) {
    const int* index = index_.ptr<int>(i);
    const int* up = i > 0 ? index_.ptr<int>(i - 1) : nullptr;
    const int* down = i + 1 < h ? index_.ptr<int>(i + 1) : nullptr;
    // Frame rows, shifted so that [j] is bbox column j; the row above exists wherever up does.
    const int y = bbox_.y + i;
    const uchar* row = luma_.ptr(y) + bbox_.x;
    const uchar* rowUp = luma_.ptr(y > 0 ? y - 1 : y) + bbox_.x;
    const uchar* rowDown = down ? luma_.ptr(y + 1) + bbox_.x : nullptr;
    for (int j = 0; j < w; ++j) {
      const int k = index[j];
      if (k < 0) continue;
      // b in displacement form; flat = (L u0)_p, what the u0 / v0 layout adds to it in the û / v̂
      // form (b_û = b + L u0).
      double bu = 0.0, bv = 0.0, flatU = 0.0, flatV = 0.0;
      int degree = 0;
      outer[k] = nnz;
      // One neighbour q at bbox (qi, qj), i.e. flat layout (u0, v0) = (qj, qi): sign +1 for the
      // edge q -> p, -1 for p -> q; d = the edge's luma step; tu / tv = the du / dv tables.
      auto couple = [&](int q, int qi, int qj, int d, const double* tu, const double* tv,
                        double sign) {
        if (q == kOutside) return;
        ++degree;
        bu += sign * tu[d + 255];
        bv += sign * tv[d + 255];
        if (q == kFixed) {
          const cv::Vec2d f = fixedValue(qi, qj);
          bu += f[0];
          bv += f[1];
        } else {
          flatU -= qj;
          flatV -= qi;
          if (q > k) {
            inner[nnz] = q;
            value[nnz++] = -1.0;
          }
        }
      };
      // Horizontal edges carry (k1, k2) of I_x, vertical ones (k2, k1) of I_y (eq. 2-5).
      const int diagonal = nnz++;
      if (up) couple(up[j], i - 1, j, row[j] - rowUp[j], lut2_, lut1_, 1.0);
      if (j > 0) couple(index[j - 1], i, j - 1, row[j] - row[j - 1], lut1_, lut2_, 1.0);
      if (j + 1 < w) couple(index[j + 1], i, j + 1, row[j + 1] - row[j], lut1_, lut2_, -1.0);
      if (down) couple(down[j], i + 1, j, rowDown[j] - row[j], lut2_, lut1_, -1.0);
      inner[diagonal] = k;
      value[diagonal] = degree;
      flatU += degree * j;
      flatV += degree * i;
      rhs_(k, 0) = bu;
      rhs_(k, 1) = bv;
      absNorm2_[0] += (bu + flatU) * (bu + flatU);
      absNorm2_[1] += (bv + flatV) * (bv + flatV);
    }
  }
  outer[n] = nnz;
  matrix_.resizeNonZeros(nnz);
}

// CG on the du and dv columns, one per core (the matrix is shared read-only; the diagonal
// preconditioner is O(n) to set up, so each column analyses its own); initial guess 0, i.e. û = u0.
Status PoissonSystem::solve(const PoissonOptions& options, Rhs& x, SolveReport& report) const {
  x.resize(unknowns(), 2);  // each column is written (or zeroed) by its own thread: first touch
  struct Column {
    int iterations = 0;
    double residual = 0.0;
    bool converged = true;
    bool outOfMemory = false;
  } column[2];
  cv::parallel_for_(cv::Range(0, 2), [&](const cv::Range& range) {
    for (int c = range.start; c < range.end; ++c) {
      Column& out = column[c];
      try {
        const double bn = rhs_.col(c).norm();
        if (bn == 0.0) {  // flat image: d = 0 exactly
          x.col(c).setZero();
          continue;
        }
        Solver cg;
        cg.setMaxIterations(std::max(1, options.maxIterations));
        // Eigen stops at |r| <= tol |b| of the system it is given; scale so that it stops at the
        // relative residual of the û system, options.tolerance * |b_û|.
        const double bAbs = absNorm2_[c] > 0.0 ? std::sqrt(absNorm2_[c]) : bn;
        cg.setTolerance(options.tolerance * bAbs / bn);
        cg.compute(matrix_);
        x.col(c) = cg.solveWithGuess(rhs_.col(c), Eigen::VectorXd::Zero(rhs_.rows()));
        out.iterations = static_cast<int>(cg.iterations());
        out.converged = cg.info() == Eigen::Success;
        out.residual =
            (matrix_.selfadjointView<Eigen::Lower>() * x.col(c) - rhs_.col(c)).norm() / bAbs;
      } catch (const std::bad_alloc&) {
        out.outOfMemory = true;
      }
    }
  });
  for (const Column& c : column) {
    if (c.outOfMemory) throw std::bad_alloc();
    report.iterations = std::max(report.iterations, c.iterations);
    report.residual = std::max(report.residual, c.residual);
  }
  for (const Column& c : column)
    if (!c.converged)
      return Status::error("Poisson mapping: conjugate gradients did not converge in " +
                           std::to_string(c.iterations) + " iterations (relative residual " +
                           std::to_string(c.residual) + ", tolerance " +
                           std::to_string(options.tolerance) + ")");
  return Status::success();
}

}  // namespace retexture
