// SPDX-License-Identifier: GPL-3.0-or-later
// MotionSmoother: a robust global homography plus a smooth, confidence-weighted local residual.
#include "tracking/motion_smoother.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/calib3d.hpp>

namespace retexture {
namespace {

bool isInlier(const cv::Matx33d& h, cv::Point2f p, cv::Point2f q, double threshold2) {
  const double w = h(2, 0) * p.x + h(2, 1) * p.y + h(2, 2);
  if (!(w > 1e-9)) return false;  // behind the camera, or degenerate
  const double dx = (h(0, 0) * p.x + h(0, 1) * p.y + h(0, 2)) / w - q.x;
  const double dy = (h(1, 0) * p.x + h(1, 1) * p.y + h(1, 2)) / w - q.y;
  return dx * dx + dy * dy < threshold2;
}

// Similarity that moves the centroid to 0 and the RMS distance to sqrt(2) (Hartley), so that the
// normal equations below are well conditioned at pixel scale.
cv::Matx33d normaliser(const std::vector<cv::Point2f>& p, const std::vector<int>& use) {
  double mx = 0, my = 0;
  for (int i : use) {
    mx += p[i].x;
    my += p[i].y;
  }
  mx /= use.size();
  my /= use.size();
  double d2 = 0;
  for (int i : use) d2 += (p[i].x - mx) * (p[i].x - mx) + (p[i].y - my) * (p[i].y - my);
  const double s = std::sqrt(2.0 * use.size() / std::max(d2, 1e-12));
  return cv::Matx33d(s, 0, -s * mx, 0, s, -s * my, 0, 0, 1);
}

// Normal equations of rows ru = (x, y, 1, 0, 0, 0, -xu, -yu), rv = (0, 0, 0, x, y, 1, -xv, -yv)
// with weight k and right-hand sides bu, bv: the shape shared by the algebraic fit of a homography
// (h22 = 1) and by the Gauss-Newton step of its reprojection error. Accumulated from the few
// distinct products those rows have.
class NormalEquations {
 public:
  void add(double x, double y, double u, double v, double k, double bu, double bv) {
    const double xx = k * x * x, xy = k * x * y, yy = k * y * y, kx = k * x, ky = k * y;
    s_[0] += xx, s_[1] += xy, s_[2] += yy, s_[3] += kx, s_[4] += ky, s_[5] += k;
    const double w = u * u + v * v;
    s_[6] += u * xx, s_[7] += u * xy, s_[8] += u * yy, s_[9] += u * kx, s_[10] += u * ky;
    s_[11] += v * xx, s_[12] += v * xy, s_[13] += v * yy, s_[14] += v * kx, s_[15] += v * ky;
    s_[16] += w * xx, s_[17] += w * xy, s_[18] += w * yy;
    const double c = u * bu + v * bv;
    b_[0] += kx * bu, b_[1] += ky * bu, b_[2] += k * bu;
    b_[3] += kx * bv, b_[4] += ky * bv, b_[5] += k * bv;
    b_[6] -= kx * c, b_[7] -= ky * c;
  }
  bool solve(Eigen::Matrix<double, 8, 1>& x) const {
    const double* s = s_;
    Eigen::Matrix<double, 8, 8> a;
    // clang-format off
    a << s[0],   s[1],   s[3],  0,      0,      0,      -s[6],  -s[7],
         s[1],   s[2],   s[4],  0,      0,      0,      -s[7],  -s[8],
         s[3],   s[4],   s[5],  0,      0,      0,      -s[9],  -s[10],
         0,      0,      0,     s[0],   s[1],   s[3],   -s[11], -s[12],
         0,      0,      0,     s[1],   s[2],   s[4],   -s[12], -s[13],
         0,      0,      0,     s[3],   s[4],   s[5],   -s[14], -s[15],
         -s[6],  -s[7],  -s[9], -s[11], -s[12], -s[14], s[16],  s[17],
         -s[7],  -s[8], -s[10], -s[12], -s[13], -s[15], s[17],  s[18];
    // clang-format on
    const Eigen::LLT<Eigen::Matrix<double, 8, 8>> llt(a);
    if (llt.info() != Eigen::Success) return false;
    x = llt.solve(Eigen::Map<const Eigen::Matrix<double, 8, 1>>(b_));
    return x.allFinite();
  }

 private:
  double s_[19] = {};
  double b_[8] = {};
};

using Params = Eigen::Matrix<double, 8, 1>;  // h00..h21 of a homography with h22 = 1

// The correspondences in `use`, normalised by t1 (from) and t2 (to): (x, y) -> (u, v).
void normalise(const std::vector<cv::Point2f>& from, const std::vector<cv::Point2f>& to,
               const std::vector<int>& use, const cv::Matx33d& t1, const cv::Matx33d& t2,
               std::vector<cv::Vec4d>& pq) {
  pq.resize(use.size());
  for (size_t k = 0; k < use.size(); ++k) {
    const cv::Point2f p = from[use[k]], q = to[use[k]];
    pq[k] = cv::Vec4d(t1(0, 0) * p.x + t1(0, 2), t1(1, 1) * p.y + t1(1, 2),
                      t2(0, 0) * q.x + t2(0, 2), t2(1, 1) * q.y + t2(1, 2));
  }
}

// The algebraic least-squares fit of normalised correspondences.
bool algebraicFit(const std::vector<cv::Vec4d>& pq, Params& x) {
  NormalEquations algebraic;
  for (const cv::Vec4d& e : pq) algebraic.add(e[0], e[1], e[2], e[3], 1.0, e[2], e[3]);
  return algebraic.solve(x);
}

// One Gauss-Newton step on the reprojection error, what cv::findHomography's Levenberg-Marquardt
// polish minimises. From a fit of a near-rigid motion one step gets within noise of the minimum.
bool gaussNewtonStep(const std::vector<cv::Vec4d>& pq, Params& x) {
  NormalEquations gn;
  for (const cv::Vec4d& e : pq) {
    const double w = x(6) * e[0] + x(7) * e[1] + 1.0;
    if (!(std::abs(w) > 1e-9)) continue;
    const double u = (x(0) * e[0] + x(1) * e[1] + x(2)) / w;
    const double v = (x(3) * e[0] + x(4) * e[1] + x(5)) / w;
    // Rows scaled by 1/w: weight 1/w^2, and right-hand sides w * error give J^T e.
    gn.add(e[0], e[1], u, v, 1.0 / (w * w), w * (e[2] - u), w * (e[3] - v));
  }
  Params dx;
  if (!gn.solve(dx)) return false;
  x += dx;
  return true;
}

// h scaled to h22 = 1; false when h22 is (nearly) 0.
bool unitScale(cv::Matx33d& h) {
  if (!(std::abs(h(2, 2)) > 1e-12)) return false;
  h *= 1.0 / h(2, 2);
  return true;
}

// Pixel homography <-> parameters in the frame normalised by t1 and t2.
bool toPixels(const Params& x, const cv::Matx33d& t1, const cv::Matx33d& t2, cv::Matx33d& h) {
  const cv::Matx33d hn(x(0), x(1), x(2), x(3), x(4), x(5), x(6), x(7), 1.0);
  h = t2.inv() * hn * t1;
  return unitScale(h);
}
bool toParams(const cv::Matx33d& h, const cv::Matx33d& t1, const cv::Matx33d& t2, Params& x) {
  cv::Matx33d hn = t2 * h * t1.inv();
  if (!unitScale(hn)) return false;
  x << hn(0, 0), hn(0, 1), hn(0, 2), hn(1, 0), hn(1, 1), hn(1, 2), hn(2, 0), hn(2, 1);
  return true;
}

// The homography taking the unit square's corners (0,0), (1,0), (1,1), (0,1) to q[0..3]
// (Heckbert's square-to-quad). False for a degenerate quad.
bool squareTo(const cv::Point2f* q, cv::Matx33d& m) {
  const double x0 = q[0].x, y0 = q[0].y, x1 = q[1].x, y1 = q[1].y;  // in double before any
  const double x2 = q[2].x, y2 = q[2].y, x3 = q[3].x, y3 = q[3].y;  // arithmetic
  const double sx = x0 - x1 + x2 - x3, sy = y0 - y1 + y2 - y3;
  const double dx1 = x1 - x2, dx2 = x3 - x2, dy1 = y1 - y2, dy2 = y3 - y2;
  const double det = dx1 * dy2 - dx2 * dy1;
  if (!(std::abs(det) > 1e-9)) return false;
  const double g = (sx * dy2 - dx2 * sy) / det, h = (dx1 * sy - sx * dy1) / det;
  m = cv::Matx33d(x1 - x0 + g * x1, x3 - x0 + h * x3, x0, y1 - y0 + g * y1, y3 - y0 + h * y3, y0, g,
                  h, 1.0);
  return true;
}

}  // namespace

bool MotionSmoother::fourPoint(const cv::Point2f* src, const cv::Point2f* dst, cv::Matx33d& m) {
  cv::Matx33d a, b;
  if (!squareTo(src, a) || !squareTo(dst, b)) return false;
  bool invertible = false;
  const cv::Matx33d inverse = a.inv(cv::DECOMP_LU, &invertible);
  if (!invertible) return false;
  m = b * inverse;
  return unitScale(m);
}

// Hand-written rather than cv::findHomography: that one ran up to 2000 rounds and a
// Levenberg-Marquardt polish, over half of the stabiliser's budget at 720p. Here the points are
// mesh nodes moving nearly rigidly between two frames, so few rounds and a linear refit suffice.
cv::Point2f MotionSmoother::apply(const cv::Matx33d& h, cv::Point2f p) {
  const double x = h(0, 0) * p.x + h(0, 1) * p.y + h(0, 2);
  const double y = h(1, 0) * p.x + h(1, 1) * p.y + h(1, 2);
  const double w = h(2, 0) * p.x + h(2, 1) * p.y + h(2, 2);
  return cv::Point2f(static_cast<float>(x / w), static_cast<float>(y / w));
}

bool MotionSmoother::fitLeastSquares(const std::vector<cv::Point2f>& from,
                                     const std::vector<cv::Point2f>& to, cv::Matx33d& h) {
  if (from.size() < 4 || to.size() != from.size()) return false;
  std::vector<int> use(from.size());
  std::iota(use.begin(), use.end(), 0);
  const cv::Matx33d t1 = normaliser(from, use), t2 = normaliser(to, use);
  std::vector<cv::Vec4d> pq;
  normalise(from, to, use, t1, t2, pq);
  Params x;
  if (!algebraicFit(pq, x)) return false;
  gaussNewtonStep(pq, x);  // a failed step keeps the algebraic fit
  return toPixels(x, t1, t2, h);
}

bool MotionSmoother::fitHomography(const std::vector<cv::Point2f>& from,
                                   const std::vector<cv::Point2f>& to, double threshold,
                                   cv::Matx33d& h) {
  const int n = static_cast<int>(from.size());
  if (n < 4 || to.size() != from.size()) return false;
  const double threshold2 = threshold * threshold;
  // Hypotheses are scored on an even subset: enough to tell a good model from a bad one, and the
  // refits below see every point.
  const int scored = std::min(n, 128);
  const int maxRounds = 200;
  const double logFail = std::log(1.0 - 0.995);  // confidence that one sample is all inliers
  cv::RNG rng(0x9e3779b9u);                      // fixed seed: the same input gives the same model
  int bestCount = 0, rounds = maxRounds;
  cv::Matx33d best;
  for (int round = 0; round < rounds; ++round) {
    int idx[4];
    for (int k = 0; k < 4; ++k) {
      do idx[k] = rng.uniform(0, n);
      while (std::find(idx, idx + k, idx[k]) != idx + k);
    }
    cv::Point2f src[4], dst[4];
    for (int k = 0; k < 4; ++k) {
      src[k] = from[idx[k]];
      dst[k] = to[idx[k]];
    }
    cv::Matx33d m;
    if (!fourPoint(src, dst, m)) continue;
    int count = 0;
    for (int k = 0; k < scored; ++k) {
      const int i = k * n / scored;
      count += isInlier(m, from[i], to[i], threshold2);
    }
    if (count <= bestCount) continue;
    bestCount = count;
    best = m;
    const double w = static_cast<double>(count) / scored;
    const double p = 1.0 - w * w * w * w;
    rounds =
        p <= 1e-12 ? 0 : std::min(maxRounds, static_cast<int>(std::ceil(logFail / std::log(p))));
  }
  if (bestCount < 4) return false;
  // The 4-point model is noisy far from its points: refit it algebraically on its inliers among
  // the scored subset, then take one Gauss-Newton step from there on all of the refit's inliers.
  // Both in the frame normalised on the subset's inliers: conditioning needs only roughly
  // centred points of unit scale, and the whole set's centroid and scale are close to those.
  std::vector<int> use;
  use.reserve(n);
  for (int k = 0; k < scored; ++k) {
    const int i = k * n / scored;
    if (isInlier(best, from[i], to[i], threshold2)) use.push_back(i);
  }
  if (use.size() < 4) {
    h = best;
    return true;
  }
  const cv::Matx33d t1 = normaliser(from, use), t2 = normaliser(to, use);
  std::vector<cv::Vec4d> pq;
  normalise(from, to, use, t1, t2, pq);
  Params x;
  cv::Matx33d refit;
  if (algebraicFit(pq, x) && toPixels(x, t1, t2, refit))
    best = refit;
  else if (!toParams(best, t1, t2, x)) {
    h = best;
    return true;
  }
  use.clear();
  for (int i = 0; i < n; ++i)
    if (isInlier(best, from[i], to[i], threshold2)) use.push_back(i);
  normalise(from, to, use, t1, t2, pq);
  if (use.size() >= 4 && gaussNewtonStep(pq, x) && toPixels(x, t1, t2, refit)) best = refit;
  h = best;
  return true;
}

void MotionSmoother::setOptions(const SmootherOptions& options) {
  const bool rebuild = options.stiffness != options_.stiffness;
  options_ = options;
  if (rebuild) solver_.setGraph(edges_, nodes_, options_.stiffness);
}

void MotionSmoother::setMesh(const std::vector<cv::Vec3i>& triangles, int nodes) {
  nodes_ = nodes;
  edges_.clear();
  for (const cv::Vec3i& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      edges_.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges_.begin(), edges_.end());
  edges_.erase(std::unique(edges_.begin(), edges_.end()), edges_.end());
  solver_.setGraph(edges_, nodes_, options_.stiffness);
}

bool MotionSmoother::smooth(const std::vector<cv::Point2f>& previous,
                            std::vector<cv::Point2f>& current,
                            const std::vector<float>& confidence) {
  const int n = static_cast<int>(previous.size());
  if (n != nodes_ || current.size() != previous.size() || confidence.size() != previous.size())
    return false;
  from_.clear();
  to_.clear();
  for (int i = 0; i < n; ++i)
    if (confidence[i] > 0.f) {
      from_.push_back(previous[i]);
      to_.push_back(current[i]);
    }
  if (from_.size() < 6) return false;
  cv::Matx33d h;
  if (!fitHomography(from_, to_, options_.ransacThreshold, h)) {
    const cv::Mat a =
        cv::estimateAffine2D(from_, to_, cv::noArray(), cv::RANSAC, options_.ransacThreshold);
    if (a.empty()) return false;
    h = cv::Matx33d::eye();
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 3; ++c) h(r, c) = a.at<double>(r, c);
  }

  rhs_.resize(n);
  model_.resize(n);
  for (int i = 0; i < n; ++i) {
    model_[i] = apply(h, previous[i]);
    const double c = confidence[i];
    rhs_[i] = c > 0.0 ? c * cv::Point2d(current[i] - model_[i]) : cv::Point2d(0, 0);
  }
  if (!solver_.solve(confidence, rhs_, residual_, &lastSolve_)) return false;
  for (int i = 0; i < n; ++i) current[i] = model_[i] + cv::Point2f(residual_[i]);
  return true;
}

}  // namespace retexture
