// SPDX-License-Identifier: GPL-3.0-or-later
// ClipDecoder: decodes the input's video (uridecodebin -> videoconvert -> I420 appsink) into a
// ClipFrameStore, keeping each frame's timestamps and the stream's rate and colorimetry.
#pragma once

#include <gst/video/video.h>

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "clip_frame_store.hpp"
#include "retexture/status.hpp"

namespace retexture_clip {

class ClipDecoder {
 public:
  // Called after each frame with the frames decoded and the estimated total (0: unknown);
  // returning false stops the decode with `stopStatus` of the callback's choice.
  using Progress = std::function<bool(uint64_t done, uint64_t estimatedTotal)>;

  struct Options {
    size_t memoryBudget = size_t(1) << 30;  // bytes of frames kept in memory
    std::string spillDir;                   // empty: $TMPDIR or /tmp
  };

  // `input` is a path or a URI.
  static std::string uriOf(const std::string& input);

  ClipDecoder() = default;
  retexture::Status decode(const std::string& input, const Options& options,
                           const Progress& progress = {});

  ClipFrameStore& frames() { return *store_; }
  const GstVideoInfo& info() const { return info_; }  // size, rate, colorimetry of the input
  const std::vector<GstClockTime>& pts() const { return pts_; }  // running time of each frame
  const std::vector<GstClockTime>& durations() const { return durations_; }
  bool hasAudio() const { return hasAudio_; }

 private:
  static void onPadAdded(GstElement* decodebin, GstPad* pad, ClipDecoder* self);
  static void onNoMorePads(GstElement* decodebin, ClipDecoder* self);
  retexture::Status addSample(GstSample* sample, const Options& options);
  uint64_t estimateTotal(GstElement* pipeline) const;

  GstElement* convert_ = nullptr;  // owned by the pipeline
  GstVideoInfo info_{};
  std::unique_ptr<ClipFrameStore> store_;
  std::vector<GstClockTime> pts_;
  std::vector<GstClockTime> durations_;
  // Set from the decoder's streaming thread.
  std::atomic<bool> hasAudio_{false};
  std::atomic<bool> hasVideo_{false};
  std::atomic<bool> noMorePads_{false};
};

}  // namespace retexture_clip
