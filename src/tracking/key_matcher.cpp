// SPDX-License-Identifier: GPL-3.0-or-later
// KeyMatcher: finds the key region in a frame by ORB features and a RANSAC homography.
#include "tracking/key_matcher.hpp"

#include <cmath>
#include <opencv2/calib3d.hpp>

namespace retexture {

KeyMatcher::KeyMatcher(const KeyMatchOptions& options)
    : options_(options),
      // A low FAST threshold and a 19 px patch: cloth has little contrast, and a small region
      // would lose most of its features to ORB's default 31 px border.
      orb_(cv::ORB::create(options.features, 1.2f, 8, 19, 0, 2, cv::ORB::HARRIS_SCORE, 19, 7)),
      matcher_(cv::DescriptorMatcher::create(cv::DescriptorMatcher::BRUTEFORCE_HAMMING)) {}

void KeyMatcher::setKey(const cv::Mat1b& keyLuma, const cv::Mat1b& region) {
  keyPoints_.clear();
  keyDescriptors_.release();
  orb_->detectAndCompute(keyLuma, region, keyPoints_, keyDescriptors_);
  keyArea_ = cv::countNonZero(region);
}

bool KeyMatcher::match(const cv::Mat1b& luma, cv::Matx33d& homography, int* inliers) {
  if (inliers) *inliers = 0;
  if (!ready()) return false;
  framePoints_.clear();
  orb_->detectAndCompute(luma, cv::noArray(), framePoints_, frameDescriptors_);
  if (framePoints_.size() < static_cast<size_t>(options_.minInliers)) return false;
  matcher_->knnMatch(keyDescriptors_, frameDescriptors_, matches_, 2);
  std::vector<cv::Point2f> from, to;
  for (const std::vector<cv::DMatch>& m : matches_)
    if (m.size() == 2 && m[0].distance < options_.ratio * m[1].distance) {
      from.push_back(keyPoints_[m[0].queryIdx].pt);
      to.push_back(framePoints_[m[0].trainIdx].pt);
    }
  if (from.size() < static_cast<size_t>(options_.minInliers)) return false;
  std::vector<uint8_t> mask;
  const cv::Mat h = cv::findHomography(from, to, cv::RANSAC, options_.ransacPx, mask);
  if (h.empty()) return false;
  int count = 0;
  for (uint8_t m : mask) count += m != 0;
  if (inliers) *inliers = count;
  if (count < options_.minInliers) return false;
  homography = cv::Matx33d(h);
  // The region's scale under h, from the Jacobian's determinant at the key features' centroid:
  // a degenerate or mirrored fit is a false match.
  cv::Point2f c(0.f, 0.f);
  for (const cv::Point2f& p : from) c += p;
  c *= 1.f / static_cast<float>(from.size());
  const cv::Matx33d& m = homography;
  const double w = m(2, 0) * c.x + m(2, 1) * c.y + m(2, 2);
  const double det = cv::determinant(m) / (w * w * w);
  const double s2 = options_.maxScale * options_.maxScale;
  return det > 1.0 / s2 && det < s2;
}

}  // namespace retexture
