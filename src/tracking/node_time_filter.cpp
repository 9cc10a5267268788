// SPDX-License-Identifier: GPL-3.0-or-later
// NodeTimeFilter: RotoTexture's eq. 4 on the tracked mesh nodes, the frame's global motion and
// the nodes' own motion about it filtered apart.
#include "tracking/node_time_filter.hpp"

#include <algorithm>

#include "tracking/motion_smoother.hpp"

namespace retexture {

bool NodeTimeFilter::fitGlobal(const std::vector<cv::Point2f>& key,
                               const std::vector<cv::Point2f>& positions, cv::Matx33d& global) {
  if (key.size() != positions.size() || key.size() < 8) return false;
  // Least squares on every node, not RANSAC: the model must move smoothly from frame to frame.
  // A robust fit jumps when its inlier set changes (on a folding cloth many nodes sit near the
  // threshold), and the filter would then take that jump for the nodes' own motion
  // (measured on cloth-plain: jitter 0.155 px with the tracker's RANSAC fit, 0.104 with this).
  return MotionSmoother::fitLeastSquares(key, positions, global);
}

void NodeTimeFilter::index(const NodeFrame* f, std::unordered_map<int, size_t>& out) {
  out.clear();
  if (!f || !f->ids || !f->positions) return;
  const size_t n = std::min(f->ids->size(), f->positions->size());
  for (size_t k = 0; k < n; ++k) out[(*f->ids)[k]] = k;
}

void NodeTimeFilter::smooth(const NodeFrame* prev, const NodeFrame& cur, const NodeFrame* next,
                            const std::vector<cv::Point2f>& keyPositions, double w, double nodeW,
                            std::vector<cv::Point2f>& out) {
  out = *cur.positions;
  index(prev, prevIndex_);
  index(next, nextIndex_);
  const bool split = cur.hasGlobal && (!prev || prev->hasGlobal) && (!next || next->hasGlobal);
  const float hw = static_cast<float>(0.5 * w);
  const float hn = static_cast<float>(0.5 * (split ? nodeW : w));
  const size_t n = std::min({out.size(), cur.ids->size(), keyPositions.size()});
  for (size_t i = 0; i < n; ++i) {
    const int id = (*cur.ids)[i];
    const cv::Point2f p = out[i], k = keyPositions[i];
    // Model (global prediction) and measured position of this node in frame f, or p's own.
    const cv::Point2f gc = split ? MotionSmoother::apply(cur.global, k) : p;
    auto side = [&](const NodeFrame* f, const std::unordered_map<int, size_t>& at, cv::Point2f& g,
                    cv::Point2f& q) {
      const auto it = f ? at.find(id) : at.end();
      if (it == at.end()) {
        g = gc, q = p;
        return;
      }
      q = (*f->positions)[it->second];
      g = split ? MotionSmoother::apply(f->global, k) : q;
    };
    cv::Point2f ga, a, gb, b;
    side(prev, prevIndex_, ga, a);
    side(next, nextIndex_, gb, b);
    const cv::Point2f globalLaplacian = ga - 2.f * gc + gb;
    const cv::Point2f residualLaplacian = (a - ga) - 2.f * (p - gc) + (b - gb);
    out[i] = p + hw * globalLaplacian + hn * residualLaplacian;
  }
}

}  // namespace retexture
