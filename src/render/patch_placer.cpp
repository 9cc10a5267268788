// SPDX-License-Identifier: GPL-3.0-or-later
// PatchPlacer: one patch's swatch place, seam and colour correction, onto the canvas.
#include "render/patch_placer.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace retexture {

PatchPlacer::PatchPlacer(double tolerance, double reconcile)
    : tolerance_(tolerance), reconcile_(reconcile) {}

void PatchPlacer::setSwatch(const cv::Mat3b& swatch, int side) {
  swatch_ = swatch;
  side_ = side;
  matcher_.setSwatch(swatch, side);
}

Status PatchPlacer::place(cv::Point at, int id, cv::RNG& rng, QuiltCanvas& canvas,
                          PatchPlacement& placed) {
  const cv::Mat3b& swatch = swatch_;
  const int side = side_;
  canvas.gather(at, side, window_);
  const cv::Mat3b& old = window_.colour;
  const cv::Mat1b& state = window_.state;
  const cv::Rect inner(1, 1, side, side);
  cv::compare(state(inner), SeamCut::kFilled, overlap_, cv::CMP_EQ);
  cv::Point from;
  if (cv::countNonZero(overlap_) == 0) {
    from =
        cv::Point(rng.uniform(0, swatch.cols - side + 1), rng.uniform(0, swatch.rows - side + 1));
  } else {
    from = choose(old(inner), overlap_, rng);
  }
  placed = {at, from};
  const cv::Mat3b patch = swatch(cv::Rect(from, cv::Size(side, side)));
  Status st = cut_.cut(old, state, patch, take_);
  if (!st) return st;
  if (reconcile_ > 0.0) {
    reconcile(patch, take_, corrected_);
    canvas.scatter(window_, corrected_, take_, id);
  } else {
    canvas.scatter(window_, patch, take_, id);
  }
  return Status::success();
}

void PatchPlacer::reconcile(const cv::Mat3b& patch, const cv::Mat1b& take, cv::Mat3b& out) {
  const cv::Mat3b& old = window_.colour;
  const cv::Mat1b& state = window_.state;
  // Where the patch meets kept texture (overlap cells within 1 px of the seam, either side),
  // the colour mismatch old - new; spread smoothly over the patch by normalised convolution.
  const int side = patch.rows;
  cv::Mat1b kept;
  cv::compare(state(cv::Rect(1, 1, side, side)), SeamCut::kFilled, kept, cv::CMP_EQ);
  cv::Mat1b away = kept & ~take, seam;
  cv::dilate(away, seam, cv::Mat());
  cv::Mat1b near;
  cv::dilate(take, near, cv::Mat());
  seam &= near & kept;
  cv::Mat3f mismatch;
  cv::subtract(old(cv::Rect(1, 1, side, side)), patch, mismatch, seam, CV_32F);
  mismatch.setTo(cv::Scalar::all(0), ~seam);
  cv::Mat1f weight;
  seam.convertTo(weight, CV_32F, 1.0 / 255.0);
  const double sigma = reconcile_;
  cv::GaussianBlur(mismatch, mismatch, cv::Size(), sigma, sigma, cv::BORDER_CONSTANT);
  cv::GaussianBlur(weight, weight, cv::Size(), sigma, sigma, cv::BORDER_CONSTANT);
  out.create(patch.size());
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      const float w = weight(y, x);
      const cv::Vec3f c = w > 1e-4f ? mismatch(y, x) / w : cv::Vec3f();
      const cv::Vec3b p = patch(y, x);
      out(y, x) = cv::Vec3b(cv::saturate_cast<uint8_t>(p[0] + c[0]),
                            cv::saturate_cast<uint8_t>(p[1] + c[1]),
                            cv::saturate_cast<uint8_t>(p[2] + c[2]));
    }
  }
}

cv::Point PatchPlacer::choose(const cv::Mat3b& templ, const cv::Mat1b& overlap, cv::RNG& rng) {
  matcher_.match(templ, overlap, cost_);
  double best = 0.0;
  cv::minMaxLoc(cost_, &best);
  // Near-exact matches (a regular pattern's periods) all qualify: one level per channel and
  // pixel of slack, which also absorbs the FFT's rounding.
  const double slack = 3.0 * cv::countNonZero(overlap);
  const float limit = static_cast<float>(std::max(best, 0.0) * (1.0 + tolerance_) + slack);
  candidates_.clear();
  for (int y = 0; y < cost_.rows; ++y) {
    const float* row = cost_[y];
    for (int x = 0; x < cost_.cols; ++x)
      if (row[x] <= limit) candidates_.emplace_back(x, y);
  }
  if (candidates_.empty()) {  // cannot happen (the best is within); keep the best anyway
    cv::Point at;
    cv::minMaxLoc(cost_, nullptr, nullptr, &at);
    return at;
  }
  return candidates_[rng.uniform(0, static_cast<int>(candidates_.size()))];
}

}  // namespace retexture
