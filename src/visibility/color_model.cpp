// SPDX-License-Identifier: GPL-3.0-or-later
// ColorModel: sample the region and its surrounding band, fit two GMMs, tabulate their costs.
#include "visibility/color_model.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "visibility/gmm.hpp"

namespace retexture {
namespace {

// Up to maxSamples pixels of `image` where `mask` is set, on a regular stride (deterministic).
cv::Mat1f samplesOf(const cv::Mat3b& image, const cv::Mat1b& mask, int maxSamples) {
  const int total = cv::countNonZero(mask);
  const int stride = std::max(1, (total + maxSamples - 1) / std::max(maxSamples, 1));
  std::vector<float> values;
  values.reserve(3 * static_cast<size_t>(total / stride + 1));
  int seen = 0;
  for (int y = 0; y < mask.rows; ++y) {
    const uint8_t* m = mask[y];
    const cv::Vec3b* p = image[y];
    for (int x = 0; x < mask.cols; ++x) {
      if (!m[x] || seen++ % stride) continue;
      for (int c = 0; c < 3; ++c) values.push_back(p[x][c]);
    }
  }
  return cv::Mat1f(static_cast<int>(values.size() / 3), 3, values.data()).clone();
}

// 1 / (2 mean |I_p - I_q|^2) over the 4 forward 8-neighbours of every pixel in `mask`.
double contrastBeta(const cv::Mat3b& image, const cv::Mat1b& mask) {
  const int dx[4] = {1, -1, 0, 1}, dy[4] = {0, 1, 1, 1};
  double sum = 0.0;
  int64_t pairs = 0;
  for (int y = 0; y + 1 < mask.rows; ++y) {
    for (int x = 1; x + 1 < mask.cols; ++x) {
      if (!mask(y, x)) continue;
      const cv::Vec3b& p = image(y, x);
      for (int k = 0; k < 4; ++k) {
        const cv::Vec3b& q = image(y + dy[k], x + dx[k]);
        const int a = p[0] - q[0], b = p[1] - q[1], c = p[2] - q[2];
        sum += a * a + b * b + c * c;
        ++pairs;
      }
    }
  }
  return sum > 0.0 ? 0.5 * pairs / sum : 0.0;
}

}  // namespace

Status ColorModel::learn(const cv::Mat3b& image, const cv::Mat1b& region,
                         const ColorModelOptions& options) {
  fg_.clear();
  bg_.clear();
  beta_ = 0.0;
  if (image.empty() || image.size() != region.size())
    return Status::error("colour model needs an image and a region mask of the same size");
  try {
    const cv::Mat1b fgMask = region != 0;
    // Distance transforms instead of a large elliptic dilation: a few ms at 720p, once.
    const float r = static_cast<float>(std::max(options.bandWidth, 1));
    cv::Mat1f outside, inside;
    cv::distanceTransform(~fgMask, outside, cv::DIST_L2, cv::DIST_MASK_5);
    cv::distanceTransform(fgMask, inside, cv::DIST_L2, cv::DIST_MASK_5);
    const cv::Mat1b bgMask = (fgMask == 0) & (outside <= r);
    const cv::Mat1b ring = bgMask | (fgMask & (inside <= r));
    // Evaluated at bin centres: the bin's own spread (w^2 / 12 per channel) joins the covariance.
    constexpr double kBinVariance = (256.0 / (1 << kBinBits)) * (256.0 / (1 << kBinBits)) / 12.0;
    const double reg = options.regularisation + kBinVariance;
    Gmm fg, bg;
    if (!fg.fit(samplesOf(image, fgMask, options.maxSamples), options.components, reg))
      return Status::error("colour model: the region has too few pixels");
    if (!bg.fit(samplesOf(image, bgMask, options.maxSamples), options.components, reg))
      return Status::error("colour model: no background around the region (it fills the frame)");
    beta_ = contrastBeta(image, ring);

    // Bin centres: bin b of a channel covers values [b * w, (b + 1) * w).
    constexpr int kLevels = 1 << kBinBits;
    constexpr double kWidth = 256.0 / kLevels;
    fg_.resize(kBins);
    bg_.resize(kBins);
    const float cap = static_cast<float>(options.maxCost);
    for (int a = 0; a < kLevels; ++a) {
      for (int b = 0; b < kLevels; ++b) {
        for (int c = 0; c < kLevels; ++c) {
          const cv::Vec3d colour((a + 0.5) * kWidth - 0.5, (b + 0.5) * kWidth - 0.5,
                                 (c + 0.5) * kWidth - 0.5);
          const int bin = (a << (2 * kBinBits)) | (b << kBinBits) | c;
          fg_[bin] = std::clamp(static_cast<float>(fg.negLogLikelihood(colour)), 0.f, cap);
          bg_[bin] = std::clamp(static_cast<float>(bg.negLogLikelihood(colour)), 0.f, cap);
        }
      }
    }
    return Status::success();
  } catch (const std::exception& e) {  // cv::Exception or bad_alloc
    fg_.clear();
    bg_.clear();
    return Status::error(std::string("colour model: ") + e.what());
  }
}

}  // namespace retexture
