// SPDX-License-Identifier: GPL-3.0-or-later
// LoopClosure: palindrome order and the closing error.
#include "metrics/loop_closure.hpp"

#include <limits>

namespace retexture::metrics {

std::vector<int> LoopClosure::palindrome(int n) {
  std::vector<int> order;
  for (int i = 0; i < n; ++i) order.push_back(i);
  for (int i = n - 2; i >= 0; --i) order.push_back(i);
  return order;
}

double LoopClosure::meanAbsDiff(const cv::Mat& a, const cv::Mat& b, const cv::Mat1b& mask) {
  if (a.size() != b.size() || a.type() != b.type() || a.empty())
    return std::numeric_limits<double>::quiet_NaN();
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  const cv::Scalar m = mask.empty() ? cv::mean(diff) : cv::mean(diff, mask);
  double sum = 0;
  for (int c = 0; c < a.channels(); ++c) sum += m[c];
  return sum / a.channels();
}

}  // namespace retexture::metrics
