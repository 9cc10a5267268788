// SPDX-License-Identifier: GPL-3.0-or-later
// DriftMeter: per-frame statistics and their clip summary.
#include "metrics/drift_meter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace retexture::metrics {

namespace {
const double kNan = std::numeric_limits<double>::quiet_NaN();

double quantile(std::vector<float>& v, double q) {
  if (v.empty()) return kNan;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

double meanOf(const std::vector<FrameMetrics>& f, double FrameMetrics::*field, size_t from) {
  double sum = 0;
  int n = 0;
  for (size_t i = from; i < f.size(); ++i) {
    if (std::isnan(f[i].*field)) continue;
    sum += f[i].*field;
    ++n;
  }
  return n ? sum / n : kNan;
}
}  // namespace

void DriftMeter::measureOccluder(const synth::ClipFrame& truth, const DecodedFrame& decoded,
                                 FrameMetrics& m) const {
  int occluded = 0, textured = 0;
  for (int y = 0; !truth.occluder.empty() && y < truth.occluder.rows; ++y)
    for (int x = 0; x < truth.occluder.cols; ++x) {
      if (!truth.occluder(y, x)) continue;
      ++occluded;
      textured += decoded.alpha(y, x) >= 0.5f;
    }
  m.occluderPixels = occluded;
  m.occluderTextured = occluded >= FrameMetrics::kMinPixels ? double(textured) / occluded : kNan;
}

FrameMetrics DriftMeter::add(const synth::ClipFrame& truth, const DecodedFrame& decoded) {
  const bool first = frames_.empty();
  cv::Mat1b use;
  cv::bitwise_and(truth.mask, decoded.valid, use);
  SurfaceLookup current;
  current.build(truth.gt, use, decoded.coord);
  if (first) key_ = current;
  returning_.add(truth.gt, truth.mask);

  drift_.clear();
  jitter_.clear();
  change_.create(use.size());
  change_.setTo(cv::Scalar::all(0));
  returned_.clear();
  int region = 0, inter = 0, uni = 0;
  for (int y = 0; y < use.rows; ++y) {
    for (int x = 0; x < use.cols; ++x) {
      const bool inMask = truth.mask(y, x) != 0;
      const bool shown = decoded.alpha(y, x) >= 0.5f;
      region += inMask;
      inter += inMask && shown;
      uni += inMask || shown;
      if (!use(y, x)) continue;
      const cv::Vec2f c = decoded.coord(y, x);
      cv::Vec2f ref;
      if (key_.lookup(truth.gt(y, x), ref)) {
        drift_.push_back(static_cast<float>(cv::norm(c - ref)));
        if (returning_.returned(truth.gt(y, x))) returned_.push_back(drift_.back());
      }
      if (!first && previous_.lookup(truth.gt(y, x), ref)) {
        jitter_.push_back(static_cast<float>(cv::norm(c - ref)));
        const cv::Vec2f d = c - ref;
        change_(y, x) = cv::Vec3f(d[0], d[1], 1.f);
      }
    }
  }
  FrameMetrics m;
  m.index = truth.index;
  m.iou = uni ? double(inter) / uni : 1.0;
  m.measured = region ? double(drift_.size()) / region : 0.0;
  m.driftMedian = quantile(drift_, 0.5);
  m.driftP90 = quantile(drift_, 0.9);
  m.jitter = first ? kNan : quantile(jitter_, 0.5);
  m.jitterSmooth = first ? kNan : smoothedJitter();
  m.returnedPixels = static_cast<int>(returned_.size());
  const bool enough = m.returnedPixels >= FrameMetrics::kMinPixels;
  m.returnedMedian = enough ? quantile(returned_, 0.5) : kNan;
  m.returnedP90 = enough ? quantile(returned_, 0.9) : kNan;
  measureOccluder(truth, decoded, m);
  frames_.push_back(m);
  previous_ = std::move(current);
  return m;
}

double DriftMeter::smoothedJitter() {
  cv::Mat3f sum;
  cv::boxFilter(change_, sum, -1, cv::Size(5, 5), cv::Point(-1, -1), false, cv::BORDER_CONSTANT);
  jitter_.clear();
  for (int y = 0; y < sum.rows; ++y)
    for (int x = 0; x < sum.cols; ++x) {
      const cv::Vec3f& s = sum(y, x);
      if (change_(y, x)[2] > 0.f && s[2] >= 13.f) jitter_.push_back(std::hypot(s[0], s[1]) / s[2]);
    }
  return quantile(jitter_, 0.5);
}

ClipMetrics DriftMeter::summary() const {
  ClipMetrics s;
  s.frames = frames_;
  if (frames_.empty()) return s;
  const size_t from = frames_.size() > 1 ? 1 : 0;
  s.driftMedianMean = meanOf(frames_, &FrameMetrics::driftMedian, from);
  s.driftP90Mean = meanOf(frames_, &FrameMetrics::driftP90, from);
  s.driftMedianLast = frames_.back().driftMedian;
  s.driftP90Last = frames_.back().driftP90;
  s.jitterMean = meanOf(frames_, &FrameMetrics::jitter, from);
  s.jitterSmoothMean = meanOf(frames_, &FrameMetrics::jitterSmooth, from);
  s.measuredMean = meanOf(frames_, &FrameMetrics::measured, from);
  s.iouMean = meanOf(frames_, &FrameMetrics::iou, 0);
  s.iouMin = 1.0;
  for (const auto& f : frames_) s.iouMin = std::min(s.iouMin, f.iou);
  s.occluderTexturedMean = meanOf(frames_, &FrameMetrics::occluderTextured, 0);
  s.returnedMedianMean = meanOf(frames_, &FrameMetrics::returnedMedian, from);
  s.returnedP90Mean = meanOf(frames_, &FrameMetrics::returnedP90, from);
  s.occluderTexturedMax = s.returnedMedianMax = s.returnedMedianLast = kNan;
  for (const auto& f : frames_) {
    if (std::isfinite(f.occluderTextured)) {
      ++s.occludedFrames;
      s.occluderTexturedMax = std::isfinite(s.occluderTexturedMax)
                                  ? std::max(s.occluderTexturedMax, f.occluderTextured)
                                  : f.occluderTextured;
    }
    if (std::isfinite(f.returnedMedian)) {
      ++s.returnedFrames;
      s.returnedMedianLast = f.returnedMedian;
      s.returnedMedianMax = std::isfinite(s.returnedMedianMax)
                                ? std::max(s.returnedMedianMax, f.returnedMedian)
                                : f.returnedMedian;
    }
  }
  return s;
}

}  // namespace retexture::metrics
