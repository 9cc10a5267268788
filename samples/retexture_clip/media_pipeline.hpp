// SPDX-License-Identifier: GPL-3.0-or-later
// MediaPipeline: an owned GStreamer pipeline with its bus turned into retexture::Status values.
#pragma once

#include <gst/gst.h>

#include <string>

#include "retexture/status.hpp"

namespace retexture_clip {

class MediaPipeline {
 public:
  MediaPipeline() = default;
  ~MediaPipeline();  // stops (NULL state) and frees the pipeline
  MediaPipeline(const MediaPipeline&) = delete;
  MediaPipeline& operator=(const MediaPipeline&) = delete;

  // gst_parse_launch; `what` names the pipeline in messages ("the decoder").
  retexture::Status parse(const std::string& description, const std::string& what);
  GstElement* get() const { return pipeline_; }
  // A named element of the pipeline (a new reference: unref it), or nullptr.
  GstElement* element(const char* name) const;

  retexture::Status play();
  // The first error posted on the bus since the last call, or success. Does not block.
  retexture::Status poll();
  // Waits for end-of-stream; an error, or `timeoutSeconds` without EOS, is an error Status.
  retexture::Status waitEos(double timeoutSeconds);
  void stop();

  // Links `pad` to a new fakesink in `bin`: a stream nobody wants, which unlinked would stop
  // its demuxer.
  static void drain(GstElement* bin, GstPad* pad);

 private:
  retexture::Status errorOf(GstMessage* message) const;

  GstElement* pipeline_ = nullptr;
  std::string what_;
};

}  // namespace retexture_clip
