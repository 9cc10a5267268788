// SPDX-License-Identifier: GPL-3.0-or-later
// MotionSmoother: a robust global homography plus a smooth, confidence-weighted local residual.
#include "tracking/motion_smoother.hpp"

#include <algorithm>
#include <opencv2/calib3d.hpp>

namespace retexture {
namespace {

cv::Point2f apply(const cv::Matx33d& h, cv::Point2f p) {
  const double x = h(0, 0) * p.x + h(0, 1) * p.y + h(0, 2);
  const double y = h(1, 0) * p.x + h(1, 1) * p.y + h(1, 2);
  const double w = h(2, 0) * p.x + h(2, 1) * p.y + h(2, 2);
  return cv::Point2f(static_cast<float>(x / w), static_cast<float>(y / w));
}

}  // namespace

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
}

bool MotionSmoother::smooth(const std::vector<cv::Point2f>& previous,
                            std::vector<cv::Point2f>& current,
                            const std::vector<float>& confidence) {
  const int n = static_cast<int>(previous.size());
  if (n != nodes_ || current.size() != previous.size()) return false;
  std::vector<cv::Point2f> from, to;
  for (int i = 0; i < n; ++i)
    if (confidence[i] > 0.f) {
      from.push_back(previous[i]);
      to.push_back(current[i]);
    }
  if (from.size() < 6) return false;
  cv::Mat h = cv::findHomography(from, to, cv::RANSAC, options_.ransacThreshold);
  if (h.empty()) {
    const cv::Mat a =
        cv::estimateAffine2D(from, to, cv::noArray(), cv::RANSAC, options_.ransacThreshold);
    if (a.empty()) return false;
    h = cv::Mat::eye(3, 3, CV_64F);
    a.copyTo(h.rowRange(0, 2));
  }
  const cv::Matx33d H(h);

  triplets_.clear();
  Eigen::VectorXd bx = Eigen::VectorXd::Zero(n), by = Eigen::VectorXd::Zero(n);
  std::vector<cv::Point2f> model(n);
  for (int i = 0; i < n; ++i) {
    model[i] = apply(H, previous[i]);
    const double c = confidence[i];
    // A tiny ridge keeps the system definite where a whole patch has no confident node.
    triplets_.emplace_back(i, i, c + 1e-6);
    if (c > 0.0) {
      bx[i] = c * (current[i].x - model[i].x);
      by[i] = c * (current[i].y - model[i].y);
    }
  }
  const double lambda = options_.stiffness;
  for (const auto& [a, b] : edges_) {
    triplets_.emplace_back(a, a, lambda);
    triplets_.emplace_back(b, b, lambda);
    triplets_.emplace_back(a, b, -lambda);
    triplets_.emplace_back(b, a, -lambda);
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(triplets_.begin(), triplets_.end());
  solver_.compute(A);
  if (solver_.info() != Eigen::Success) return false;
  const Eigen::VectorXd rx = solver_.solve(bx), ry = solver_.solve(by);
  for (int i = 0; i < n; ++i)
    current[i] = model[i] + cv::Point2f(static_cast<float>(rx[i]), static_cast<float>(ry[i]));
  return true;
}

}  // namespace retexture
