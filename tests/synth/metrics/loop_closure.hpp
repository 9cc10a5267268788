// SPDX-License-Identifier: GPL-3.0-or-later
// LoopClosure: for clips without ground truth, play 0..N..0 and compare frame 0's two outputs.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace retexture::metrics {

class LoopClosure {
 public:
  // Frame indices 0, 1, ..., n-1, n-2, ..., 0 (2n - 1 entries).
  static std::vector<int> palindrome(int n);
  // Mean absolute difference per channel (8-bit levels), optionally only where mask != 0.
  static double meanAbsDiff(const cv::Mat& a, const cv::Mat& b,
                            const cv::Mat1b& mask = cv::Mat1b());
};

}  // namespace retexture::metrics
