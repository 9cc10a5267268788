// SPDX-License-Identifier: GPL-3.0-or-later
// ClipEncoder: frames pushed through appsrc into H.264 in MP4 (with the input's audio copied
// through) or into a PNG sequence, at the input's timestamps.
#pragma once

#include <gst/gst.h>
#include <gst/video/video.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <string>
#include <vector>

#include "media_pipeline.hpp"
#include "retexture/frame_view.hpp"
#include "retexture/status.hpp"

namespace retexture_clip {

class ClipEncoder {
 public:
  struct Options {
    std::string location;  // a file, or a multifilesink pattern for a PNG sequence
    bool pngSequence = false;
    std::string audioFrom;  // URI whose first audio stream goes into the MP4; empty: no audio
    std::string x264Preset = "medium";
    int quality = 20;  // x264 constant-quality quantizer, 0-51, lower is better
  };
  enum class Audio { None, Copied, Reencoded };

  ClipEncoder() = default;
  ~ClipEncoder();
  ClipEncoder(const ClipEncoder&) = delete;
  ClipEncoder& operator=(const ClipEncoder&) = delete;

  // `input` gives the rate, pixel aspect and colorimetry; `pts`/`durations` one entry per frame.
  retexture::Status open(const Options& options, const GstVideoInfo& input,
                         std::vector<GstClockTime> pts, std::vector<GstClockTime> durations);
  retexture::Status push(uint64_t index, const retexture::FrameView& frame);
  // Sends end-of-stream and waits until the file is complete.
  retexture::Status finish();

  Audio audio() const { return audio_; }
  const std::string& audioCaps() const { return audioCaps_; }  // what the input's audio was

 private:
  static void onAudioPad(GstElement* parsebin, GstPad* pad, ClipEncoder* self);
  static void onNoMorePads(GstElement* parsebin, ClipEncoder* self);
  retexture::Status addAudioSource(const std::string& uri);
  retexture::Status waitForAudio();
  static void onDecodedAudio(GstElement* decodebin, GstPad* pad, GstElement* tail);
  GstElement* addChain(const char* description);
  static bool linkPads(GstElement* from, const char* fromPad, GstPad* to);
  bool linkAudio(GstPad* pad, GstCaps* caps);
  retexture::Status setCaps(const retexture::FrameView& frame);

  MediaPipeline pipeline_;
  GstElement* appsrc_ = nullptr;
  GstElement* mux_ = nullptr;
  GstVideoInfo input_{};
  GstVideoInfo info_{};  // of the pushed frames
  bool capsSet_ = false;
  std::vector<GstClockTime> pts_;
  std::vector<GstClockTime> durations_;

  std::mutex mutex_;
  std::condition_variable padsDone_;
  bool noMorePads_ = false;
  std::atomic<Audio> audio_{Audio::None};
  std::string audioCaps_;
};

}  // namespace retexture_clip
