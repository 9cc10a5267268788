// SPDX-License-Identifier: GPL-3.0-or-later
// KeyAnchor: pulls tracked nodes onto the key frame's appearance, so that drift cannot accumulate.
#include "tracking/key_anchor.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "render/frame_buffer.hpp"
#include "tracking/band_pass.hpp"

namespace retexture {
namespace {

cv::Mat1b downTo(const cv::Mat1b& img, int level) {
  cv::Mat1b out = img;
  for (int l = 0; l < level; ++l) cv::pyrDown(out, out);
  return out;
}

}  // namespace

bool KeyAnchor::solve(int n, Eigen::VectorXd& cx, Eigen::VectorXd& cy) {
  triplets_.clear();
  Eigen::VectorXd bx = Eigen::VectorXd::Zero(n), by = Eigen::VectorXd::Zero(n);
  for (const Observation& o : observations_) {
    if (o.weight <= 0.0) continue;
    const double w = 1.0 / o.count;
    for (int a = 0; a < o.count; ++a) {
      for (int b = 0; b < o.count; ++b)
        triplets_.emplace_back(o.nodes[a], o.nodes[b], o.weight * w * w);
      bx[o.nodes[a]] += o.weight * w * o.d.x;
      by[o.nodes[a]] += o.weight * w * o.d.y;
    }
  }
  const double lambda = 0.01, mu = 1e-4;
  for (const cv::Vec3i& t : triangles_)
    for (int k = 0; k < 3; ++k) {
      const int i = t[k], j = t[(k + 1) % 3];
      triplets_.emplace_back(i, i, lambda);
      triplets_.emplace_back(j, j, lambda);
      triplets_.emplace_back(i, j, -lambda);
      triplets_.emplace_back(j, i, -lambda);
    }
  for (int i = 0; i < n; ++i) triplets_.emplace_back(i, i, mu);
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(triplets_.begin(), triplets_.end());
  // Every entry lies on the mesh's edges or diagonal, so the pattern (and its ordering) only
  // changes with the mesh.
  if (!patternReady_) {
    solver_->analyzePattern(A);
    patternReady_ = true;
  }
  solver_->factorize(A);
  if (solver_->info() != Eigen::Success) return false;
  cx = solver_->solve(bx);
  cy = solver_->solve(by);
  return true;
}

void KeyAnchor::setKey(const cv::Mat1b& keyLuma, const cv::Mat1b& region,
                       const std::vector<cv::Point2f>& keyPositions,
                       const std::vector<uint8_t>& onBoundary,
                       const std::vector<cv::Vec3i>& triangles) {
  const int level = options_.level;
  const cv::Mat1b keySmall = downTo(keyLuma, level);
  cv::Mat1b regionSmall;
  cv::resize(region, regionSmall, keySmall.size(), 0, 0, cv::INTER_AREA);
  maskedHighPass(keySmall, regionSmall, options_.highPassSigma, keyHighPass_);
  keyIdentity_.box = cv::Rect(cv::Point(), keyHighPass_.size());
  keyIdentity_.uv.create(keyHighPass_.size());
  for (int y = 0; y < keyIdentity_.uv.rows; ++y)
    for (int x = 0; x < keyIdentity_.uv.cols; ++x)
      keyIdentity_.uv(y, x) = cv::Vec2f(static_cast<float>(x), static_cast<float>(y));
  keyIdentity_.coverage = regionSmall;
  setMesh(keyPositions, onBoundary, triangles);
  // One pass on the key frame itself (it measures nothing to correct) sizes the buffers and
  // analyses the solver's pattern here, aside, instead of in the first anchored frame (21 ms
  // instead of 6 at 720p).
  std::vector<cv::Point2f> positions = keyPositions;
  refine(keyLuma, positions);
}

void KeyAnchor::setMesh(const std::vector<cv::Point2f>& keyPositions,
                        const std::vector<uint8_t>& onBoundary,
                        const std::vector<cv::Vec3i>& triangles) {
  triangles_ = triangles;
  patternReady_ = false;
  nodeProbes_.clear();
  for (size_t i = 0; i < keyPositions.size(); ++i)
    if (i >= onBoundary.size() || !onBoundary[i]) nodeProbes_.push_back(static_cast<int>(i));
  touchesBoundary_.assign(triangles.size(), 0);
  for (size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const size_t i = static_cast<size_t>(triangles[t][k]);
      if (i < onBoundary.size() && onBoundary[i]) touchesBoundary_[t] = 1;
    }
  const float s = 1.f / static_cast<float>(1 << options_.level);
  keyPositions_.resize(keyPositions.size());
  for (size_t i = 0; i < keyPositions.size(); ++i) keyPositions_[i] = keyPositions[i] * s;
}

int KeyAnchor::refine(const cv::Mat1b& currentLuma, std::vector<cv::Point2f>& positions) {
  if (!ready() || positions.size() != keyPositions_.size()) return 0;
  const int level = options_.level;
  const float s = 1.f / static_cast<float>(1 << level);
  current_ = downTo(currentLuma, level);
  scaled_.resize(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) scaled_[i] = positions[i] * s;

  // The key frame's appearance where the mesh says it is now.
  warper_.warp(keyIdentity_, keyPositions_, scaled_, triangles_, current_.size(), warped_);
  if (warped_.empty()) return 0;
  const int margin = options_.window;
  const cv::Rect box = (cv::Rect(warped_.box.tl() - cv::Point(margin, margin),
                                 warped_.box.br() + cv::Point(margin, margin))) &
                       cv::Rect(cv::Point(), current_.size());
  // Both images are high-passed over the region where the mesh puts it, so that neither shows
  // the outline's contrast with the background.
  const cv::Point o = warped_.box.tl() - box.tl();
  // Views of kept buffers (the box moves every frame; each was an allocation per anchored frame).
  // Not the two images LK reads: its pyramid's border would take the stale pixels beyond a view.
  regionMask_ = FrameBuffer::viewOf(buffers_[0], box.size());
  keyed_ = FrameBuffer::viewOf(buffers_[1], warped_.uv.size());
  regionMask_.setTo(0);
  warped_.coverage.copyTo(regionMask_(cv::Rect(o, warped_.coverage.size())));
  maskedHighPass(current_(box), regionMask_, options_.highPassSigma, currentHighPass_, highPass_);
  currentHighPass_.copyTo(predicted_);
  cv::remap(keyHighPass_, keyed_, warped_.uv, cv::noArray(), cv::INTER_LINEAR,
            cv::BORDER_REPLICATE);
  const cv::Mat1b& keyed = keyed_;
  // Outside the key region the prediction is the current frame itself: no residual there.
  for (int y = 0; y < keyed.rows; ++y) {
    const uint8_t* k = keyed[y];
    const uint8_t* c = warped_.coverage[y];
    uint8_t* p = predicted_[y + o.y] + o.x;
    for (int x = 0; x < keyed.cols; ++x)
      p[x] = static_cast<uint8_t>((k[x] * c[x] + p[x] * (255 - c[x]) + 127) / 255);
  }

  // Probes: interior nodes, then the centroids of the triangles on the outline. Interior
  // centroids would only repeat their nodes' windows (and cost 2/3 of the LK time).
  const size_t nodeCount = nodeProbes_.size();
  probes_.clear();
  for (int i : nodeProbes_) probes_.push_back(scaled_[i] - cv::Point2f(box.tl()));
  probeTriangles_.clear();
  for (size_t t = 0; t < triangles_.size(); ++t) {
    const cv::Vec3i& tri = triangles_[t];
    if (!touchesBoundary_[t]) continue;
    probeTriangles_.push_back(static_cast<int>(t));
    probes_.push_back((scaled_[tri[0]] + scaled_[tri[1]] + scaled_[tri[2]]) * (1.f / 3.f) -
                      cv::Point2f(box.tl()));
  }
  found_ = probes_;
  const cv::Size window(options_.window, options_.window);
  // One level: what is left to correct is small (maxCorrection) at the working level already.
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.005);
  cv::calcOpticalFlowPyrLK(predicted_, currentHighPass_, probes_, found_, status_, error_, window,
                           0, criteria, cv::OPTFLOW_USE_INITIAL_FLOW, options_.minEigen);

  // Least squares: sum over probes w_p |B_p c - d_p|^2 + lambda sum over edges |c_i - c_j|^2
  // + mu |c|^2, solved twice: the second time with Tukey weights from the first residuals, so that
  // probes on occluders, specular spots or background caught in the region do not pull the mesh.
  const int n = static_cast<int>(positions.size());
  const float limit = static_cast<float>(options_.maxCorrection) * s;
  observations_.clear();
  for (size_t p = 0; p < probes_.size(); ++p) {
    if (!status_[p]) continue;
    const cv::Point2f d = found_[p] - probes_[p];
    if (!(std::sqrt(d.dot(d)) <= limit)) continue;
    Observation o;
    o.d = d;
    if (p < nodeCount) {
      o.nodes = cv::Vec3i(nodeProbes_[p], nodeProbes_[p], nodeProbes_[p]);
      o.count = 1;
    } else {
      o.nodes = triangles_[probeTriangles_[p - nodeCount]];
      o.count = 3;
    }
    observations_.push_back(o);
  }
  const int used = static_cast<int>(observations_.size());
  if (used == 0) return 0;
  Eigen::VectorXd cx, cy;
  if (!solve(n, cx, cy)) return 0;
  const double tau = 0.5 * s + 0.25;  // px at the working level
  for (Observation& o : observations_) {
    cv::Point2d fit(0, 0);
    for (int k = 0; k < o.count; ++k) fit += cv::Point2d(cx[o.nodes[k]], cy[o.nodes[k]]);
    fit *= 1.0 / o.count;
    const cv::Point2d r = cv::Point2d(o.d) - fit;
    const double u = std::sqrt(r.dot(r)) / tau;
    o.weight = u < 1.0 ? (1.0 - u * u) * (1.0 - u * u) : 0.0;
  }
  if (!solve(n, cx, cy)) return 0;
  // Damped: a frame's measurement is noisy, and the next frame measures again.
  const float up = static_cast<float>(1 << level) * 0.8f;
  for (int i = 0; i < n; ++i) {
    const cv::Point2f c(static_cast<float>(cx[i]), static_cast<float>(cy[i]));
    if (!(std::sqrt(c.dot(c)) <= limit)) continue;
    positions[i] += c * up;
  }
  return used;
}

}  // namespace retexture
