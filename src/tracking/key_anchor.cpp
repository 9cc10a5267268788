// SPDX-License-Identifier: GPL-3.0-or-later
// KeyAnchor: pulls tracked nodes onto the key frame's appearance, so that drift cannot accumulate.
#include "tracking/key_anchor.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace retexture {
namespace {

cv::Mat1b downTo(const cv::Mat1b& img, int level) {
  cv::Mat1b out = img;
  for (int l = 0; l < level; ++l) cv::pyrDown(out, out);
  return out;
}

}  // namespace

cv::Mat1b KeyAnchor::highPass(const cv::Mat1b& luma) const {
  cv::Mat1f f, blur;
  luma.convertTo(f, CV_32F);
  cv::GaussianBlur(f, blur, cv::Size(0, 0), options_.highPassSigma);
  cv::Mat1b out;
  // Gain 3 spreads low-contrast weave over more levels before the 8-bit LK sees it.
  cv::Mat1f d = f - blur;
  d.convertTo(out, CV_8U, 3.0, 128.0);
  return out;
}

void KeyAnchor::setKey(const cv::Mat1b& keyLuma, const cv::Mat1b& region,
                       const std::vector<cv::Point2f>& keyPositions) {
  const int level = options_.level;
  const float s = 1.f / static_cast<float>(1 << level);
  keyHighPass_ = highPass(downTo(keyLuma, level));
  cv::Mat1b regionSmall;
  cv::resize(region, regionSmall, keyHighPass_.size(), 0, 0, cv::INTER_AREA);
  keyIdentity_.box = cv::Rect(cv::Point(), keyHighPass_.size());
  keyIdentity_.uv.create(keyHighPass_.size());
  for (int y = 0; y < keyIdentity_.uv.rows; ++y)
    for (int x = 0; x < keyIdentity_.uv.cols; ++x)
      keyIdentity_.uv(y, x) = cv::Vec2f(static_cast<float>(x), static_cast<float>(y));
  keyIdentity_.coverage = regionSmall;
  keyPositions_.resize(keyPositions.size());
  for (size_t i = 0; i < keyPositions.size(); ++i) keyPositions_[i] = keyPositions[i] * s;
}

int KeyAnchor::refine(const cv::Mat1b& currentLuma, const std::vector<cv::Vec3i>& triangles,
                      std::vector<cv::Point2f>& positions, std::vector<uint8_t>* corrected) {
  if (corrected) corrected->assign(positions.size(), 0);
  if (!ready() || positions.size() != keyPositions_.size()) return 0;
  const int level = options_.level;
  const float s = 1.f / static_cast<float>(1 << level);
  current_ = downTo(currentLuma, level);
  scaled_.resize(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) scaled_[i] = positions[i] * s;

  // The key frame's appearance where the mesh says it is now.
  warper_.warp(keyIdentity_, keyPositions_, scaled_, triangles, current_.size(), warped_);
  if (warped_.empty()) return 0;
  const int margin = options_.window;
  const cv::Rect box = (cv::Rect(warped_.box.tl() - cv::Point(margin, margin),
                                 warped_.box.br() + cv::Point(margin, margin))) &
                       cv::Rect(cv::Point(), current_.size());
  currentHighPass_ = highPass(current_(box));
  predicted_ = currentHighPass_.clone();
  cv::Mat1b keyed;
  cv::remap(keyHighPass_, keyed, warped_.uv, cv::noArray(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  // Outside the key region the prediction is the current frame itself: no residual there.
  const cv::Point o = warped_.box.tl() - box.tl();
  for (int y = 0; y < keyed.rows; ++y) {
    const uint8_t* k = keyed[y];
    const uint8_t* c = warped_.coverage[y];
    uint8_t* p = predicted_[y + o.y] + o.x;
    for (int x = 0; x < keyed.cols; ++x)
      p[x] = static_cast<uint8_t>((k[x] * c[x] + p[x] * (255 - c[x]) + 127) / 255);
  }

  for (cv::Point2f& p : scaled_) p -= cv::Point2f(box.tl());
  found_ = scaled_;
  const cv::Size window(options_.window, options_.window);
  const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 20, 0.005);
  cv::calcOpticalFlowPyrLK(predicted_, currentHighPass_, scaled_, found_, status_, error_, window,
                           1, criteria, cv::OPTFLOW_USE_INITIAL_FLOW, options_.minEigen);
  const float limit = static_cast<float>(options_.maxCorrection) * s;
  int count = 0;
  for (size_t i = 0; i < positions.size(); ++i) {
    if (!status_[i]) continue;
    const cv::Point2f d = found_[i] - scaled_[i];
    if (!(std::sqrt(d.dot(d)) <= limit)) continue;
    positions[i] += d * static_cast<float>(1 << level);
    if (corrected) (*corrected)[i] = 1;
    ++count;
  }
  return count;
}

}  // namespace retexture
