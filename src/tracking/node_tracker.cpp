// SPDX-License-Identifier: GPL-3.0-or-later
// NodeTracker: pyramidal Lucas-Kanade on stored pyramids, with a forward-backward check.
#include "tracking/node_tracker.hpp"

#include <cmath>
#include <opencv2/video/tracking.hpp>

namespace retexture {

void NodeTracker::pushFrame(const cv::Mat1b& luma) {
  std::swap(previous_, current_);
  // The pyramid references no caller memory, so the frame buffer may be reused afterwards.
  cv::buildOpticalFlowPyramid(luma.clone(), current_, cv::Size(options_.window, options_.window),
                              options_.levels, true);
}

void NodeTracker::reset() {
  previous_.clear();
  current_.clear();
}

std::vector<uint8_t> NodeTracker::trackable(const std::vector<cv::Point2f>& points) {
  std::vector<uint8_t> status(points.size(), 0);
  if (current_.empty() || points.empty()) return status;
  std::vector<cv::Point2f> found = points;
  const cv::Size window(options_.window, options_.window);
  cv::calcOpticalFlowPyrLK(
      current_, current_, points, found, status, errors_, window, options_.levels,
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 5, 0.1),
      cv::OPTFLOW_USE_INITIAL_FLOW);
  return status;
}

void NodeTracker::track(const std::vector<cv::Point2f>& previous, TrackResult& result) {
  const size_t n = previous.size();
  result.positions = previous;  // also the initial guess
  result.good.assign(n, 0);
  result.fbError.assign(n, 1e9f);
  result.goodCount = 0;
  if (!canTrack() || n == 0) return;

  const cv::Size window(options_.window, options_.window);
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.03);
  cv::calcOpticalFlowPyrLK(previous_, current_, previous, result.positions, statusForward_, errors_,
                           window, options_.levels, criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
  back_ = previous;
  cv::calcOpticalFlowPyrLK(current_, previous_, result.positions, back_, statusBackward_, errors_,
                           window, options_.levels, criteria, cv::OPTFLOW_USE_INITIAL_FLOW);
  const float limit = static_cast<float>(options_.fbThreshold);
  for (size_t i = 0; i < n; ++i) {
    if (!statusForward_[i] || !statusBackward_[i]) continue;
    const cv::Point2f d = back_[i] - previous[i];
    result.fbError[i] = std::sqrt(d.dot(d));
    if (result.fbError[i] <= limit) {
      result.good[i] = 1;
      ++result.goodCount;
    }
  }
}

}  // namespace retexture
