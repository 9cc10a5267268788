// SPDX-License-Identifier: GPL-3.0-or-later
// Gmm: k-means initialised mixture with full covariances, evaluated with log-sum-exp.
#include "visibility/gmm.hpp"

#include <algorithm>
#include <cmath>

#include "region/pinned_rng.hpp"

namespace retexture {

bool Gmm::fit(const cv::Mat1f& samples, int components, double regularisation) {
  components_.clear();
  const int n = samples.rows;
  if (n < 2 || samples.cols != 3) return false;
  const int k = std::max(1, std::min({components, n / 2, 16}));  // negLogLikelihood holds 16
  cv::Mat1i labels;
  cv::Mat1f centres;
  {
    const PinnedRng pinned;  // k-means++ draws from cv::theRNG(): the model is reproducible
    cv::kmeans(samples, k, labels,
               cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.25), 1,
               cv::KMEANS_PP_CENTERS, centres);
  }

  std::vector<cv::Vec3d> sum(k, cv::Vec3d::all(0.0));
  std::vector<cv::Matx33d> outer(k, cv::Matx33d::zeros());
  std::vector<int> count(k, 0);
  for (int i = 0; i < n; ++i) {
    const float* s = samples[i];
    const cv::Vec3d c(s[0], s[1], s[2]);
    const int j = labels(i);
    sum[j] += c;
    outer[j] += c * c.t();
    ++count[j];
  }
  for (int j = 0; j < k; ++j) {
    if (count[j] < 2) continue;
    Component comp;
    comp.mean = sum[j] * (1.0 / count[j]);
    cv::Matx33d cov = outer[j] * (1.0 / count[j]) - comp.mean * comp.mean.t();
    for (int d = 0; d < 3; ++d) cov(d, d) += regularisation;
    const double det = cv::determinant(cov);
    if (!(det > 0.0)) continue;
    comp.inverse = cov.inv(cv::DECOMP_CHOLESKY);
    const double weight = static_cast<double>(count[j]) / n;
    comp.logScale = std::log(weight) - 0.5 * (std::log(det) + 3.0 * std::log(2.0 * CV_PI));
    components_.push_back(comp);
  }
  return !components_.empty();
}

double Gmm::negLogLikelihood(const cv::Vec3d& colour) const {
  if (components_.empty()) return 0.0;
  double terms[16];
  double best = -1e300;
  const int k = std::min(components(), 16);
  for (int j = 0; j < k; ++j) {
    const Component& c = components_[j];
    const cv::Vec3d d = colour - c.mean;
    const double mahalanobis = d.dot(c.inverse * d);
    terms[j] = c.logScale - 0.5 * mahalanobis;
    best = std::max(best, terms[j]);
  }
  double sum = 0.0;
  for (int j = 0; j < k; ++j) sum += std::exp(terms[j] - best);
  return -(best + std::log(sum));
}

}  // namespace retexture
