// SPDX-License-Identifier: GPL-3.0-or-later
// KeyFrameJob: one key frame built on a thread of its own, from a copy of the frame, while the
// streaming thread passes frames through (key-frame-mode=async).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>

#include "engine/frame_hold.hpp"
#include "engine/key_frame.hpp"

namespace retexture {

class KeyFrameJob {
 public:
  // Copies the frame's planes and starts building. frameIndex: the key frame's, for the report.
  KeyFrameJob(const FrameView& frame, const KeyFrameInputs& inputs, uint64_t frameIndex);
  // Cancels and waits for the thread: a job never outlives its engine.
  ~KeyFrameJob();
  KeyFrameJob(const KeyFrameJob&) = delete;
  KeyFrameJob& operator=(const KeyFrameJob&) = delete;

  // The build has finished (successfully or not): result() may be read, without waiting.
  bool done() const { return done_.load(std::memory_order_acquire); }
  // Asks the build to stop at its next stage; done() follows soon after.
  void cancel() { cancel_.store(true, std::memory_order_relaxed); }
  // After done(): the key frame, to be moved from. The thread has been joined.
  KeyFrame& result();
  uint64_t frameIndex() const { return frameIndex_; }
  // A frame that passed meanwhile (its luma is copied). When the key frame is built, the job
  // registers the newest one offered to it, so that the streaming thread only tracks on.
  void offer(const FrameView& frame, uint64_t index);

 private:
  static constexpr int kCatchUpPasses = 2;
  FrameHold frame_;
  KeyFrameInputs inputs_;
  std::unique_ptr<KeyFrame> result_;
  uint64_t frameIndex_ = 0;
  std::atomic<bool> done_{false}, cancel_{false};
  std::mutex mutex_;  // guards latest_ and latestIndex_
  cv::Mat1b latest_, scratch_;
  uint64_t latestIndex_ = 0;
  std::thread thread_;  // last: it starts once everything it reads is in place
};

}  // namespace retexture
