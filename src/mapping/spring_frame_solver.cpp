// SPDX-License-Identifier: GPL-3.0-or-later
// SpringFrameSolver: coarse nodes carried by the mesh, quarter-resolution normals, feature
// anchors with the tapered neighbourhood of Fig. 4 (e-f), Gauss-Newton from the last frame.
#include "mapping/spring_frame_solver.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <new>
#include <opencv2/imgproc.hpp>

namespace retexture {

namespace {
constexpr int kShrink = 4;  // the frame's normals at 1/4 resolution: the lattice is 32 px
// The key frame's coarse solve gets a few more steps: every later frame starts from it.
constexpr int kKeyIterations = 5;
}  // namespace

Status SpringFrameSolver::setKey(const SpringLattice& fine, const LightModel& light,
                                 const cv::Mat1b& keyLuma, const cv::Mat1b& keyMask,
                                 const Mesh& mesh, const FrameSpringOptions& options) {
  options_ = options;
  light_ = light;
  fine_ = fine;
  coarse_.cover(fine.box, options.coarseSpacing);
  basis_ = fine_.basisFrom(coarse_);
  network_.setLattice(coarse_.rows, coarse_.cols);
  v_.resize(coarse_.u.size());
  for (size_t i = 0; i < v_.size(); ++i) v_[i] = fine_.at(coarse_.node(static_cast<int>(i)));
  vKey_ = v_;
  setMesh(mesh);
  const cv::Rect box = fine.box & cv::Rect(0, 0, keyMask.cols, keyMask.rows);
  Status st = solveOn(keyLuma, keyMask(box), box, mesh.positions,
                      std::vector<uint8_t>(mesh.positions.size(), 1), kKeyIterations);
  if (!st) {
    vKey_.clear();
    return st;
  }
  vKey_ = v_;
  return Status::success();
}

void SpringFrameSolver::setMesh(const Mesh& mesh) {
  keyPos_ = mesh.positions;
  triangles_ = mesh.triangles;
  carrier_.assign(coarse_.u.size(), -1);
  bary_.assign(coarse_.u.size(), cv::Vec3d(1, 0, 0));
  for (size_t i = 0; i < carrier_.size(); ++i) {
    const cv::Point2f q = coarse_.node(static_cast<int>(i));
    double best = -1e30;
    for (size_t t = 0; t < triangles_.size(); ++t) {
      const cv::Point2f a = keyPos_[triangles_[t][0]], b = keyPos_[triangles_[t][1]],
                        c = keyPos_[triangles_[t][2]];
      const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
      if (std::abs(det) < 1e-9) continue;
      const double l1 = ((q.x - a.x) * (c.y - a.y) - (c.x - a.x) * (q.y - a.y)) / det;
      const double l2 = ((b.x - a.x) * (q.y - a.y) - (q.x - a.x) * (b.y - a.y)) / det;
      const double worst = std::min({1.0 - l1 - l2, l1, l2});
      if (worst > best) {  // inside (worst >= 0), else the least outside: extrapolated
        best = worst;
        carrier_[i] = static_cast<int>(t);
        bary_[i] = cv::Vec3d(1.0 - l1 - l2, l1, l2);
      }
      if (best >= 0) break;
    }
  }
  // At most one feature per cell, the first node in it.
  features_.clear();
  std::map<std::pair<int, int>, int> cells;
  for (size_t n = 0; n < keyPos_.size(); ++n) {
    const auto cell =
        std::make_pair(static_cast<int>(std::floor(keyPos_[n].x / options_.featureSpacing)),
                       static_cast<int>(std::floor(keyPos_[n].y / options_.featureSpacing)));
    if (cells.emplace(cell, static_cast<int>(n)).second) features_.push_back(static_cast<int>(n));
  }
}

cv::Point2f SpringFrameSolver::nodeAt(size_t i, const std::vector<cv::Point2f>& positions) const {
  const int t = carrier_[i];
  if (t < 0 || positions.size() != keyPos_.size()) return coarse_.node(static_cast<int>(i));
  const cv::Vec3i& tri = triangles_[t];
  const cv::Vec3d& w = bary_[i];
  return cv::Point2f(static_cast<float>(w[0] * positions[tri[0]].x + w[1] * positions[tri[1]].x +
                                        w[2] * positions[tri[2]].x),
                     static_cast<float>(w[0] * positions[tri[0]].y + w[1] * positions[tri[1]].y +
                                        w[2] * positions[tri[2]].y));
}

void SpringFrameSolver::anchors(const std::vector<uint8_t>& stable,
                                std::vector<SpringAnchor>& out) const {
  out.clear();
  if (options_.temporalWeight > 0.0)
    for (size_t j = 0; j < v_.size(); ++j) {
      SpringAnchor t;
      t.node[0] = static_cast<int>(j);
      t.w[0] = 1.0;
      t.target = v_[j];
      t.weight = options_.temporalWeight;
      out.push_back(t);
    }
  const double sigma = 0.25 * options_.featureSpacing, reach = options_.featureSpacing;
  for (int k : features_) {
    if (k >= static_cast<int>(stable.size()) || !stable[k]) continue;
    SpringAnchor a;
    coarse_.weights(keyPos_[k], a.node, a.w);
    cv::Vec2d now(0, 0);
    a.target = cv::Vec2d(0, 0);
    for (int j = 0; j < 4; ++j)
      a.target += a.w[j] * vKey_[a.node[j]], now += a.w[j] * v_[a.node[j]];
    a.weight = options_.featureWeight;
    out.push_back(a);
    // Tapered neighbourhood: nearby nodes are drawn to where the feature alone would put them
    // (the last solution moved with it), with a weight falling off with distance (eq. 3).
    const cv::Vec2d shift = a.target - now;
    for (size_t j = 0; j < coarse_.u.size(); ++j) {
      const cv::Point2f q = coarse_.node(static_cast<int>(j));
      const double d = std::hypot(q.x - keyPos_[k].x, q.y - keyPos_[k].y);
      if (d > reach) continue;
      SpringAnchor n;
      n.node[0] = static_cast<int>(j);
      n.w[0] = 1.0;
      n.target = v_[j] + shift;
      n.weight = options_.featureWeight * std::exp(-d / (sigma * sigma));
      out.push_back(n);
    }
  }
}

Status SpringFrameSolver::solve(const cv::Mat1b& luma, const cv::Mat1b& coverage, cv::Rect box,
                                const std::vector<cv::Point2f>& positions,
                                const std::vector<uint8_t>& stable) {
  if (!ready()) return Status::error("spring per frame: no key frame");
  return solveOn(luma, coverage, box, positions, stable, options_.iterations);
}

Status SpringFrameSolver::solveOn(const cv::Mat1b& luma, const cv::Mat1b& coverage, cv::Rect box,
                                  const std::vector<cv::Point2f>& positions,
                                  const std::vector<uint8_t>& stable, int iterations) {
  try {
    const cv::Rect inFrame = box & cv::Rect(0, 0, luma.cols, luma.rows);
    if (inFrame.width < 2 * kShrink || inFrame.height < 2 * kShrink || coverage.empty())
      return Status::error("spring per frame: the region is too small");
    const cv::Rect cov(inFrame.tl() - box.tl(), inFrame.size());
    cv::Mat1b smallLuma, smallMask;
    const cv::Size small(inFrame.width / kShrink, inFrame.height / kShrink);
    cv::resize(luma(inFrame), smallLuma, small, 0, 0, cv::INTER_AREA);
    cv::resize(coverage(cov), smallMask, small, 0, 0, cv::INTER_AREA);
    smallMask = smallMask > 127;
    ShapeOptions shape = options_.shape;
    shape.lumaSigma = std::max(0.5, shape.lumaSigma / kShrink);
    shape.normalSigma = shape.normalSigma / kShrink;
    normals_ = NormalField(shape);
    if (Status st = normals_.compute(smallLuma, smallMask, cv::Rect(cv::Point(), small), &light_);
        !st)
      return st;
    std::vector<cv::Point2f> screen(v_.size());
    std::vector<cv::Vec3d> n(v_.size());
    std::vector<uint8_t> inside(v_.size(), 0);
    for (size_t i = 0; i < v_.size(); ++i) {
      screen[i] = nodeAt(i, positions);
      const cv::Point2f s = (screen[i] - cv::Point2f(inFrame.tl())) / static_cast<float>(kShrink);
      n[i] = cv::Vec3d(normals_.at(s));
      const int sx = static_cast<int>(s.x), sy = static_cast<int>(s.y);
      inside[i] = sx >= 0 && sy >= 0 && sx < small.width && sy < small.height && smallMask(sy, sx);
    }
    network_.setRestLengths(screen, n, inside, options_.outsideWeight);
    std::vector<SpringAnchor> a;
    anchors(stable, a);
    network_.solve(v_, a, iterations);
    return Status::success();
  } catch (const cv::Exception& e) {
    return Status::error(std::string("spring per frame: ") + e.what());
  } catch (const std::bad_alloc&) {
    return Status::error("spring per frame: out of memory");
  }
}

void SpringFrameSolver::fineFor(const std::vector<cv::Vec2d>& v, SpringLattice& out) const {
  out = fine_;
  Eigen::VectorXd d(2 * v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    d[2 * i] = v[i][0] - vKey_[i][0];
    d[2 * i + 1] = v[i][1] - vKey_[i][1];
  }
  const Eigen::VectorXd du = basis_ * d;
  for (size_t i = 0; i < out.u.size(); ++i) out.u[i] += cv::Vec2d(du[2 * i], du[2 * i + 1]);
}

}  // namespace retexture
