// SPDX-License-Identifier: GPL-3.0-or-later
// UvMethod: timing, key-frame UV and reference compositing for UV-map methods.
#include "metrics/uv_method.hpp"

#include <chrono>
#include <opencv2/imgproc.hpp>

namespace retexture::metrics {

Status UvMethod::start(const MethodContext& context) {
  context_ = context;
  started_ = false;
  return Status::success();
}

cv::Mat2f UvMethod::keyUv(const cv::Mat1b& mask) const {
  const cv::Moments m = cv::moments(mask, true);
  const double cx = m.m00 > 0 ? m.m10 / m.m00 : mask.cols / 2.0;
  const double cy = m.m00 > 0 ? m.m01 / m.m00 : mask.rows / 2.0;
  const double half = context_.texture->size() / 2.0;
  cv::Mat2f uv(mask.size());
  for (int y = 0; y < uv.rows; ++y)
    for (int x = 0; x < uv.cols; ++x)
      uv(y, x) = cv::Vec2f(static_cast<float>(x - cx + half), static_cast<float>(y - cy + half));
  return uv;
}

Status UvMethod::process(const synth::ClipFrame& frame, cv::Mat3b& coarse, cv::Mat3b& fine,
                         FrameStats& stats) {
  if (!context_.texture) return Status::error(name() + ": not started");
  const auto t0 = std::chrono::steady_clock::now();
  Status st;
  try {
    st = track(frame, !started_, uv_, alpha_);
  } catch (const cv::Exception& e) {
    st = Status::error(name() + ": " + e.what());
  }
  const auto t1 = std::chrono::steady_clock::now();
  if (!st) return st;
  stats = FrameStats();
  stats.state = EngineState::Tracking;
  stats.event = started_ ? FrameEvent::None : FrameEvent::Initialised;
  stats.frameIndex = static_cast<uint64_t>(frame.index);
  stats.modified = true;
  stats.us.total = std::chrono::duration_cast<std::chrono::microseconds>(t1 - t0).count();
  if (!started_) stats.us.init = stats.us.total;
  started_ = true;
  coarse = frame.image.clone();
  CoordinateTexture::paint(context_.texture->coarse(), uv_, alpha_, coarse);
  if (context_.measure) {
    fine = frame.image.clone();
    CoordinateTexture::paint(context_.texture->fine(), uv_, alpha_, fine);
  }
  return Status::success();
}

}  // namespace retexture::metrics
