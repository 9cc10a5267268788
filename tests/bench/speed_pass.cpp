// SPDX-License-Identifier: GPL-3.0-or-later
// SpeedPass: the per-frame work of `retexture-bench --speed`.
#include "speed_pass.hpp"

#include <algorithm>
#include <chrono>
#include <opencv2/imgproc.hpp>

#include "alloc_counter.hpp"
#include "engine_method.hpp"

namespace retexture::bench {

SpeedPass::SpeedPass(const EngineConfig& config, const cv::Mat3b& keyFrame)
    : config_(config), key_(keyFrame) {}

Status SpeedPass::start() {
  engine_ = std::make_unique<Engine>(config_);
  floor_ = std::make_unique<Engine>(config_);
  if (!engine_->valid()) return engine_->error();
  if (!floor_->valid()) return floor_->error();
  dis_ = cv::DISOpticalFlow::create(cv::DISOpticalFlow::PRESET_FAST);
  return Status::success();
}

void SpeedPass::add(const cv::Mat3b& frame) {
  frame.copyTo(work_);
  cv::cvtColor(frame, gray_, cv::COLOR_BGR2GRAY);
  engineFrame();
  floorFrame();
  flowFrame();
  cv::swap(gray_, previousGray_);
  ++index_;
}

void SpeedPass::engineFrame() {
  FrameView v = EngineMethod::viewOf(work_);
  const bool counted = index_ > 0;
  if (counted) {
    AllocCounter::reset();
    AllocCounter::arm();
  }
  const FrameStats s = engine_->process(v);
  if (counted) {
    AllocCounter::disarm();
    const uint64_t n = AllocCounter::allocations();
    allocSum_ += n;
    allocMax_ = std::max(allocMax_, n);
    allocBytes_ += static_cast<double>(AllocCounter::bytes());
    const bool tracked = s.state == EngineState::Tracking && s.event == FrameEvent::None;
    untracked_ += !tracked;
    if (tracked) {
      nodeSum_ += s.nodes;
      ++nodeFrames_;
    }
  }
  timing_.add(s);
  const double total = s.us.total / 1000.0;
  if (index_ == 0) keyMs_ = total;
  maxAllMs_ = std::max(maxAllMs_, total);
}

void SpeedPass::floorFrame() {
  key_.copyTo(floorWork_);
  FrameView v = EngineMethod::viewOf(floorWork_);
  const FrameStats s = floor_->process(v);
  if (index_ == 0 || s.state != EngineState::Tracking || !s.modified) return;
  floorSum_ += (s.us.warp + s.us.composite) / 1000.0;
  ++floorFrames_;
}

void SpeedPass::flowFrame() {
  if (index_ == 0) return;
  const auto t = std::chrono::steady_clock::now();
  dis_->calc(previousGray_, gray_, flow_);
  disSum_ +=
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

void SpeedPass::finish(SpeedRow& r) const {
  r.frames = index_;
  r.timing = timing_;
  r.untracked = untracked_;
  r.nodesMean = nodeFrames_ ? static_cast<double>(nodeSum_) / nodeFrames_ : -1;
  r.keyMs = keyMs_;
  r.maxAllMs = index_ ? maxAllMs_ : -1;
  r.floorMs = floorFrames_ ? floorSum_ / floorFrames_ : -1;
  r.disMs = index_ > 1 ? disSum_ / (index_ - 1) : -1;
  r.allocCounted = AllocCounter::available() && index_ > 1;
  if (r.allocCounted) {
    r.allocMean = static_cast<double>(allocSum_) / (index_ - 1);
    r.allocBytesMean = allocBytes_ / (index_ - 1);
    r.allocMax = allocMax_;
  }
}

}  // namespace retexture::bench
