// SPDX-License-Identifier: GPL-3.0-or-later
// NodeRepair: moves unstable nodes by the inverse-distance-weighted motion of stable neighbours.
#include "tracking/node_repair.hpp"

#include <cmath>
#include <opencv2/calib3d.hpp>

namespace retexture {

int NodeRepair::followGlobalModel(const std::vector<cv::Point2f>& previous,
                                  std::vector<cv::Point2f>& current,
                                  const std::vector<uint8_t>& stable) {
  std::vector<cv::Point2f> from, to;
  for (size_t i = 0; i < previous.size(); ++i)
    if (stable[i]) {
      from.push_back(previous[i]);
      to.push_back(current[i]);
    }
  cv::Mat model;
  if (from.size() >= 3) model = cv::estimateAffinePartial2D(from, to, cv::noArray(), cv::RANSAC);
  int moved = 0;
  for (size_t i = 0; i < previous.size(); ++i) {
    if (stable[i]) continue;
    ++moved;
    if (model.empty()) {
      current[i] = previous[i];
      continue;
    }
    const double* a = model.ptr<double>(0);
    const double* b = model.ptr<double>(1);
    const cv::Point2f p = previous[i];
    current[i] = cv::Point2f(static_cast<float>(a[0] * p.x + a[1] * p.y + a[2]),
                             static_cast<float>(b[0] * p.x + b[1] * p.y + b[2]));
  }
  return moved;
}

bool NodeRepair::idwMotion(int i, const std::vector<cv::Point2f>& previous,
                           const std::vector<cv::Point2f>& current, const std::vector<uint8_t>& use,
                           NodeRings::Ring ring, cv::Point2f& motion) {
  double wx = 0.0, wy = 0.0, wsum = 0.0;
  for (int j : ring) {
    if (!use[j]) continue;
    const cv::Point2f d = previous[j] - previous[i];
    const double dist = std::max(1e-3, std::sqrt(static_cast<double>(d.dot(d))));
    const cv::Point2f t = current[j] - previous[j];
    wx += t.x / dist;
    wy += t.y / dist;
    wsum += 1.0 / dist;
  }
  if (wsum <= 0.0) return false;
  motion = cv::Point2f(static_cast<float>(wx / wsum), static_cast<float>(wy / wsum));
  return true;
}

int NodeRepair::repair(const std::vector<cv::Point2f>& previous, std::vector<cv::Point2f>& current,
                       std::vector<uint8_t>& stable, const NodeRings& rings) {
  const int n = static_cast<int>(previous.size());
  int repaired = 0;
  std::vector<int> pending;
  for (int i = 0; i < n; ++i)
    if (!stable[i]) pending.push_back(i);
  if (pending.empty()) return 0;

  // Propagate: each round repairs the nodes with the most stable neighbours.
  std::vector<int> counts, next;
  std::vector<std::pair<int, cv::Point2f>> moves;
  while (!pending.empty()) {
    int best = 0;
    counts.assign(pending.size(), 0);
    for (size_t k = 0; k < pending.size(); ++k) {
      for (int j : rings.ring(pending[k])) counts[k] += stable[j] ? 1 : 0;
      best = std::max(best, counts[k]);
    }
    if (best == 0) break;
    next.clear();
    moves.clear();
    for (size_t k = 0; k < pending.size(); ++k) {
      cv::Point2f motion;
      if (counts[k] == best &&
          idwMotion(pending[k], previous, current, stable, rings.ring(pending[k]), motion))
        moves.emplace_back(pending[k], motion);
      else
        next.push_back(pending[k]);
    }
    // Apply after the round so that nodes of one round do not feed each other.
    for (const auto& [i, motion] : moves) {
      current[i] = previous[i] + motion;
      stable[i] = 1;
      ++repaired;
    }
    pending.swap(next);
  }

  // Last resort: a robust global similarity over the stable nodes.
  if (!pending.empty()) {
    std::vector<uint8_t> keep = stable;
    repaired += followGlobalModel(previous, current, keep);
    for (int i : pending) stable[i] = 1;
  }
  return repaired;
}

}  // namespace retexture
