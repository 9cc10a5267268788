// SPDX-License-Identifier: GPL-3.0-or-later
// KeyMatcher: finds the key region in a frame by ORB features and a RANSAC homography.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <vector>

namespace retexture {

struct KeyMatchOptions {
  int features = 1500;    // ORB features in the key region and in the frame
  double ratio = 0.8;     // Lowe's ratio test
  double ransacPx = 4.0;  // full-resolution px
  int minInliers = 15;    // fewer: no match
  double maxScale = 2.5;  // a homography that scales the region more than this is wrong
};

// Recovery after a loss must put the texture back where it was on the surface, so it registers
// the frame to the key frame rather than starting again: the key region's features, matched in
// the frame, give a homography that maps the key mesh into the frame, and the dense registration
// refines it from there.
class KeyMatcher {
 public:
  explicit KeyMatcher(const KeyMatchOptions& options = {});

  void setKey(const cv::Mat1b& keyLuma, const cv::Mat1b& region);
  bool ready() const { return keyPoints_.size() >= static_cast<size_t>(options_.minInliers); }

  // key -> frame homography; false if the region was not found.
  bool match(const cv::Mat1b& luma, cv::Matx33d& homography, int* inliers = nullptr);

 private:
  KeyMatchOptions options_;
  cv::Ptr<cv::ORB> orb_;
  cv::Ptr<cv::DescriptorMatcher> matcher_;
  std::vector<cv::KeyPoint> keyPoints_, framePoints_;
  cv::Mat keyDescriptors_, frameDescriptors_;
  double keyArea_ = 0.0;
  std::vector<std::vector<cv::DMatch>> matches_;
};

}  // namespace retexture
