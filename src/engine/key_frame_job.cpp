// SPDX-License-Identifier: GPL-3.0-or-later
// KeyFrameJob: one key frame built on a thread of its own.
#include "engine/key_frame_job.hpp"

#include "engine/key_frame_builder.hpp"
#include "render/frame_luma.hpp"

namespace retexture {

KeyFrameJob::KeyFrameJob(const FrameView& frame, const KeyFrameInputs& inputs, uint64_t frameIndex)
    : inputs_(inputs), result_(std::make_unique<KeyFrame>(inputs_)), frameIndex_(frameIndex) {
  frame_.store(frame);
  // The thread owns nothing: it reads frame_ and inputs_ and writes result_, all of which the
  // streaming thread leaves alone until done() (release/acquire orders the writes before it).
  thread_ = std::thread([this] {
    KeyFrameBuilder::build(inputs_, frame_.view(), *result_, &cancel_);
    // Frames keep coming while one is registered: a few passes bring the caught-up frame within
    // a frame or two of the newest, so that LK on the streaming thread has little to bridge.
    for (int pass = 0; pass < kCatchUpPasses && result_->status; ++pass) {
      if (cancel_.load(std::memory_order_relaxed)) break;
      cv::Mat1b latest;
      uint64_t index = 0;
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        latest = latest_;
        index = latestIndex_;
        latest_ = cv::Mat1b();
      }
      if (latest.empty()) break;
      KeyFrameBuilder::catchUp(inputs_, latest, index, *result_);
      if (!result_->caughtUp) break;
    }
    done_.store(true, std::memory_order_release);
  });
}

KeyFrameJob::~KeyFrameJob() {
  cancel();
  if (thread_.joinable()) thread_.join();
}

void KeyFrameJob::offer(const FrameView& frame, uint64_t index) {
  cv::Mat1b copy;
  FrameLuma::luma(frame, scratch_).copyTo(copy);  // scratch_: streaming thread only
  const std::lock_guard<std::mutex> lock(mutex_);
  latest_ = copy;
  latestIndex_ = index;
}

KeyFrame& KeyFrameJob::result() {
  if (thread_.joinable()) thread_.join();
  return *result_;
}

}  // namespace retexture
