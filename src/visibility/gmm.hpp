// SPDX-License-Identifier: GPL-3.0-or-later
// Gmm: a full-covariance Gaussian mixture over 3-channel colours (GrabCut's colour model).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace retexture {

class Gmm {
 public:
  // samples: N x 3, CV_32F. k-means clusters, each with its own mean and full covariance
  // (plus `regularisation` on the diagonal, in squared colour units). Deterministic: k-means
  // runs on a fixed seed. Returns false (and stays empty) with fewer than 2 samples.
  bool fit(const cv::Mat1f& samples, int components, double regularisation);

  // -log p(colour); only the differences between two mixtures matter to the cut.
  double negLogLikelihood(const cv::Vec3d& colour) const;

  bool empty() const { return components_.empty(); }
  int components() const { return static_cast<int>(components_.size()); }

 private:
  struct Component {
    cv::Vec3d mean;
    cv::Matx33d inverse;
    double logScale = 0.0;  // log(weight) - 0.5 log det(2 pi Sigma)
  };
  std::vector<Component> components_;
};

}  // namespace retexture
