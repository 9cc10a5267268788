// SPDX-License-Identifier: GPL-3.0-or-later
// RetextureState: the element's C++ state, kept out of the GObject instance struct.
#pragma once

#include <gst/video/video.h>

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "retexture/engine.hpp"

struct RetextureState {
  // Written by set_property and the "reinit" signal, read by the streaming thread: GST_OBJECT_LOCK.
  retexture::EngineConfig config;  // pending; the engine sees it at the next frame
  std::string rectText;            // region-rect / region-color as the user wrote them
  std::string colorText;
  std::string refused;  // why the last region value was refused (kept for the "no region" warning)
  bool dirty = false;   // config changed since the engine last saw it
  bool reinitRequested = false;
  bool resyncRequested = false;  // FLUSH_STOP: the next frame does not follow the last one
  unsigned statsInterval = 0;

  // Streaming thread (and start/stop) only.
  std::unique_ptr<retexture::Engine> engine;  // null while there is no region
  bool keyTaken = false;  // the engine has been given frames (the key frame was reached)
  bool sawBuffer = false;
  retexture::EngineState lastState = retexture::EngineState::WaitingForKeyFrame;
  uint64_t frameNumber = 0;  // of the current buffer, in the stream (from the segment)
  uint64_t counted = 0;      // buffers since the segment, for streams without timestamps
  uint64_t buffers = 0;      // since start, for the EOS report
  bool warnedEmpty = false;  // warnings are posted once, until reinit or a new config
  bool warnedError = false;
  // The engine's one-frame look-ahead (spring-per-frame with temporal-smoothing): the times of
  // the buffer that went in last, whose result leaves with the next buffer or at EOS. Not valid
  // after a flush or a passed-through buffer: the engine's held result is then dropped.
  struct HeldTimes {
    bool valid = false;
    GstClockTime pts = GST_CLOCK_TIME_NONE, dts = GST_CLOCK_TIME_NONE;
    GstClockTime duration = GST_CLOCK_TIME_NONE;
  } held;
  // Read by latency queries on any thread: frames held (0 or 1) and one frame's duration.
  std::atomic<int> latencyFrames{0};
  std::atomic<GstClockTime> frameDuration{GST_CLOCK_TIME_NONE};
  // key-frame-mode=auto: whether upstream is live (latency query), asked at the first buffer.
  bool liveKnown = false;
  bool live = false;
  bool asyncKey = false;  // the engine's config has key-frame-mode=async
  std::string lastWarning;
  uint64_t framesSinceStats = 0;
};
