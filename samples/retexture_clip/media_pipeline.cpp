// SPDX-License-Identifier: GPL-3.0-or-later
// MediaPipeline: parse, play, poll the bus for errors, wait for EOS, stop.
#include "media_pipeline.hpp"

namespace retexture_clip {

using retexture::Status;

MediaPipeline::~MediaPipeline() {
  stop();
  if (pipeline_) gst_object_unref(pipeline_);
}

Status MediaPipeline::parse(const std::string& description, const std::string& what) {
  what_ = what;
  GError* error = nullptr;
  pipeline_ = gst_parse_launch(description.c_str(), &error);
  if (error) {
    // A missing element (e.g. no x264enc installed) is reported here.
    const std::string message = what + ": " + error->message;
    g_error_free(error);
    if (pipeline_) gst_object_unref(pipeline_);
    pipeline_ = nullptr;
    return Status::error(message, retexture::StatusCode::Internal);
  }
  return Status::success();
}

GstElement* MediaPipeline::element(const char* name) const {
  return pipeline_ ? gst_bin_get_by_name(GST_BIN(pipeline_), name) : nullptr;
}

Status MediaPipeline::play() {
  if (gst_element_set_state(pipeline_, GST_STATE_PLAYING) == GST_STATE_CHANGE_FAILURE) {
    if (Status st = poll(); !st) return st;
    return Status::error(what_ + " could not start", retexture::StatusCode::Internal);
  }
  return Status::success();
}

Status MediaPipeline::errorOf(GstMessage* message) const {
  GError* error = nullptr;
  gchar* debug = nullptr;
  gst_message_parse_error(message, &error, &debug);
  // The debug string (source file, element path) would bury the one line a user needs.
  const std::string text = error ? error->message : "unknown error";
  const bool missing = error && (error->domain == GST_RESOURCE_ERROR);
  if (error) g_error_free(error);
  g_free(debug);
  return Status::error(what_ + ": " + text,
                       missing ? retexture::StatusCode::NotFound : retexture::StatusCode::Invalid);
}

Status MediaPipeline::poll() {
  if (!pipeline_) return Status::success();
  GstBus* bus = gst_element_get_bus(pipeline_);
  GstMessage* message = gst_bus_pop_filtered(bus, GST_MESSAGE_ERROR);
  gst_object_unref(bus);
  if (!message) return Status::success();
  Status st = errorOf(message);
  gst_message_unref(message);
  return st;
}

Status MediaPipeline::waitEos(double timeoutSeconds) {
  GstBus* bus = gst_element_get_bus(pipeline_);
  GstMessage* message =
      gst_bus_timed_pop_filtered(bus, static_cast<GstClockTime>(timeoutSeconds * GST_SECOND),
                                 static_cast<GstMessageType>(GST_MESSAGE_EOS | GST_MESSAGE_ERROR));
  gst_object_unref(bus);
  if (!message)
    return Status::error(what_ + ": no end of stream after " +
                             std::to_string(static_cast<int>(timeoutSeconds)) + " s",
                         retexture::StatusCode::Internal);
  Status st = GST_MESSAGE_TYPE(message) == GST_MESSAGE_ERROR ? errorOf(message) : Status::success();
  gst_message_unref(message);
  return st;
}

void MediaPipeline::drain(GstElement* bin, GstPad* pad) {
  GstElement* sink = gst_element_factory_make("fakesink", nullptr);
  g_object_set(sink, "sync", FALSE, "async", FALSE, nullptr);
  gst_bin_add(GST_BIN(bin), sink);
  gst_element_sync_state_with_parent(sink);
  GstPad* sinkPad = gst_element_get_static_pad(sink, "sink");
  gst_pad_link(pad, sinkPad);
  gst_object_unref(sinkPad);
}

void MediaPipeline::stop() {
  if (pipeline_) gst_element_set_state(pipeline_, GST_STATE_NULL);
}

}  // namespace retexture_clip
