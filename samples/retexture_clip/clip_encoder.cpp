// SPDX-License-Identifier: GPL-3.0-or-later
// ClipEncoder: appsrc -> x264enc -> mp4mux (+ the input's audio through parsebin) or -> pngenc.
#include "clip_encoder.hpp"

#include <gst/app/gstappsrc.h>

#include <algorithm>
#include <chrono>
#include <cstring>

namespace retexture_clip {

using retexture::FrameView;
using retexture::PixelFormat;
using retexture::Status;

namespace {

GstVideoFormat gstFormat(PixelFormat format) {
  switch (format) {
    case PixelFormat::I420:
      return GST_VIDEO_FORMAT_I420;
    case PixelFormat::NV12:
      return GST_VIDEO_FORMAT_NV12;
    case PixelFormat::YUY2:
      return GST_VIDEO_FORMAT_YUY2;
    case PixelFormat::BGR:
      return GST_VIDEO_FORMAT_BGR;
    case PixelFormat::RGB:
      return GST_VIDEO_FORMAT_RGB;
    case PixelFormat::BGRx:
      return GST_VIDEO_FORMAT_BGRx;
    case PixelFormat::RGBx:
      return GST_VIDEO_FORMAT_RGBx;
    case PixelFormat::BGRA:
      return GST_VIDEO_FORMAT_BGRA;
    case PixelFormat::RGBA:
      return GST_VIDEO_FORMAT_RGBA;
    case PixelFormat::GRAY8:
      return GST_VIDEO_FORMAT_GRAY8;
  }
  return GST_VIDEO_FORMAT_UNKNOWN;
}

// Copies `src` into a mapped frame of the same format and size, row by row (strides differ).
void copyInto(const FrameView& src, GstVideoFrame& dst) {
  size_t rowBytes[GST_VIDEO_MAX_PLANES] = {};
  int rows[GST_VIDEO_MAX_PLANES] = {};
  for (guint c = 0; c < GST_VIDEO_FRAME_N_COMPONENTS(&dst); ++c) {
    const guint p = GST_VIDEO_FRAME_COMP_PLANE(&dst, c);
    rowBytes[p] =
        std::max<size_t>(rowBytes[p], static_cast<size_t>(GST_VIDEO_FRAME_COMP_WIDTH(&dst, c)) *
                                          GST_VIDEO_FRAME_COMP_PSTRIDE(&dst, c));
    rows[p] = std::max(rows[p], GST_VIDEO_FRAME_COMP_HEIGHT(&dst, c));
  }
  for (guint p = 0; p < GST_VIDEO_FRAME_N_PLANES(&dst) && p < 3; ++p) {
    auto* out = static_cast<uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(&dst, p));
    const int outStride = GST_VIDEO_FRAME_PLANE_STRIDE(&dst, p);
    for (int y = 0; y < rows[p]; ++y)
      std::memcpy(out + static_cast<size_t>(y) * outStride,
                  src.data[p] + static_cast<size_t>(y) * src.stride[p], rowBytes[p]);
  }
}

}  // namespace

ClipEncoder::~ClipEncoder() {
  pipeline_.stop();
  if (appsrc_) gst_object_unref(appsrc_);
  if (mux_) gst_object_unref(mux_);
}

Status ClipEncoder::open(const Options& options, const GstVideoInfo& input,
                         std::vector<GstClockTime> pts, std::vector<GstClockTime> durations) {
  input_ = input;
  pts_ = std::move(pts);
  durations_ = std::move(durations);
  // block=true with a few frames of room: the engine waits for the encoder, not RAM.
  const std::string source =
      "appsrc name=src format=time block=true max-bytes=" +
      std::to_string(std::max<gsize>(4 * GST_VIDEO_INFO_SIZE(&input), 1 << 20)) +
      " ! queue ! videoconvert ! ";
  const std::string tail = options.pngSequence
                               ? "pngenc ! multifilesink name=out"
                               : "video/x-raw,format=I420 ! x264enc name=enc pass=qual quantizer=" +
                                     std::to_string(options.quality) +
                                     " speed-preset=" + options.x264Preset +
                                     " ! h264parse ! mp4mux name=mux ! filesink name=out";
  if (Status st = pipeline_.parse(source + tail, "cannot encode " + options.location); !st)
    return st;
  appsrc_ = pipeline_.element("src");
  mux_ = pipeline_.element("mux");
  GstElement* out = pipeline_.element("out");
  g_object_set(out, "location", options.location.c_str(), nullptr);
  gst_object_unref(out);
  if (!options.pngSequence && !options.audioFrom.empty())
    if (Status st = addAudioSource(options.audioFrom); !st) return st;
  if (Status st = pipeline_.play(); !st) return st;
  return options.pngSequence || options.audioFrom.empty() ? Status::success() : waitForAudio();
}

Status ClipEncoder::addAudioSource(const std::string& uri) {
  GError* error = nullptr;
  GstElement* source = gst_element_make_from_uri(GST_URI_SRC, uri.c_str(), nullptr, &error);
  if (!source) {
    const std::string message = "cannot read the audio of " + uri + ": " +
                                (error ? error->message : "no source for this URI");
    if (error) g_error_free(error);
    return Status::error(message, retexture::StatusCode::NotFound);
  }
  GstElement* parsebin = gst_element_factory_make("parsebin", nullptr);
  if (!parsebin) {
    gst_object_unref(source);
    return Status::error("the GStreamer element parsebin is missing",
                         retexture::StatusCode::Internal);
  }
  gst_bin_add_many(GST_BIN(pipeline_.get()), source, parsebin, nullptr);
  gst_element_link(source, parsebin);
  g_signal_connect(parsebin, "pad-added", G_CALLBACK(onAudioPad), this);
  g_signal_connect(parsebin, "no-more-pads", G_CALLBACK(onNoMorePads), this);
  return Status::success();
}

// No video may reach the muxer before its audio pad exists: mp4mux takes no new pads once it
// has started. Called only when the decoder saw an audio stream.
Status ClipEncoder::waitForAudio() {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  std::unique_lock<std::mutex> lock(mutex_);
  while (!noMorePads_) {
    if (std::chrono::steady_clock::now() > deadline)
      return Status::error("cannot read the input's audio stream (no streams after 20 s)");
    padsDone_.wait_for(lock, std::chrono::milliseconds(50));
    lock.unlock();
    Status st = pipeline_.poll();
    lock.lock();
    if (!st) return st;
  }
  return Status::success();
}

void ClipEncoder::onNoMorePads(GstElement*, ClipEncoder* self) {
  std::lock_guard<std::mutex> lock(self->mutex_);
  self->noMorePads_ = true;
  self->padsDone_.notify_all();
}

void ClipEncoder::onAudioPad(GstElement*, GstPad* pad, ClipEncoder* self) {
  GstCaps* caps = gst_pad_get_current_caps(pad);
  if (!caps) caps = gst_pad_query_caps(pad, nullptr);
  const bool audio =
      g_str_has_prefix(gst_structure_get_name(gst_caps_get_structure(caps, 0)), "audio/");
  const bool first = audio && self->audio_ == Audio::None;
  if (!first || !self->linkAudio(pad, caps)) MediaPipeline::drain(self->pipeline_.get(), pad);
  gst_caps_unref(caps);
  // parsebin exposes all its pads at once and its no-more-pads does not come in every version:
  // the first audio pad, linked or not, ends the wait.
  if (first) onNoMorePads(nullptr, self);
}

// A bin of `description` (one chain) in the pipeline, in its state, or nullptr.
GstElement* ClipEncoder::addChain(const char* description) {
  GError* error = nullptr;
  GstElement* chain = gst_parse_bin_from_description(description, TRUE, &error);
  if (error) g_error_free(error);
  if (!chain) return nullptr;
  gst_bin_add(GST_BIN(pipeline_.get()), chain);
  gst_element_sync_state_with_parent(chain);
  return chain;
}

bool ClipEncoder::linkPads(GstElement* from, const char* fromPad, GstPad* to) {
  GstPad* pad = gst_element_get_static_pad(from, fromPad);
  const bool ok = pad && gst_pad_link(pad, to) == GST_PAD_LINK_OK;
  if (pad) gst_object_unref(pad);
  return ok;
}

// The parsed stream goes into mp4mux as it is when mp4 can hold it; otherwise it is decoded and
// encoded to AAC.
bool ClipEncoder::linkAudio(GstPad* pad, GstCaps* caps) {
  gchar* text = gst_caps_to_string(caps);
  audioCaps_ = text;
  g_free(text);
  GstPad* muxPad = gst_element_request_pad_simple(mux_, "audio_%u");
  if (!muxPad) return false;
  // Intersection, not accept-caps: some demuxers' pads have no fixed caps yet (MPEG-TS), and a
  // parser in parsebin converts (ADTS to raw AAC) as the muxer asks.
  GstCaps* muxCaps = gst_pad_query_caps(muxPad, nullptr);
  const bool copy = gst_caps_can_intersect(caps, muxCaps);
  gst_caps_unref(muxCaps);
  GstElement* tail = addChain(copy ? "queue" : "audioconvert ! audioresample ! avenc_aac ! queue");
  bool linked = tail && linkPads(tail, "src", muxPad);
  if (linked && copy) {
    GstPad* in = gst_element_get_static_pad(tail, "sink");
    linked = gst_pad_link(pad, in) == GST_PAD_LINK_OK;
    gst_object_unref(in);
  } else if (linked) {
    // decodebin's audio pad appears later; inside a parsed bin it could not be ghosted.
    GstElement* decoder = gst_element_factory_make("decodebin", nullptr);
    linked = decoder != nullptr;
    if (linked) {
      gst_bin_add(GST_BIN(pipeline_.get()), decoder);
      g_signal_connect(decoder, "pad-added", G_CALLBACK(onDecodedAudio), tail);
      gst_element_sync_state_with_parent(decoder);
      GstPad* in = gst_element_get_static_pad(decoder, "sink");
      linked = gst_pad_link(pad, in) == GST_PAD_LINK_OK;
      gst_object_unref(in);
    }
  }
  if (linked) {
    audio_ = copy ? Audio::Copied : Audio::Reencoded;
  } else {
    // An unfed mux pad would hold the output back forever.
    if (GstPad* peer = gst_pad_get_peer(muxPad)) {
      gst_pad_unlink(peer, muxPad);
      gst_object_unref(peer);
    }
    gst_element_release_request_pad(mux_, muxPad);
  }
  gst_object_unref(muxPad);
  return linked;
}

void ClipEncoder::onDecodedAudio(GstElement*, GstPad* pad, GstElement* tail) {
  GstPad* in = gst_element_get_static_pad(tail, "sink");
  if (!gst_pad_is_linked(in)) gst_pad_link(pad, in);
  gst_object_unref(in);
}

Status ClipEncoder::setCaps(const FrameView& frame) {
  const GstVideoFormat format = gstFormat(frame.format);
  if (format == GST_VIDEO_FORMAT_UNKNOWN || !frame.valid())
    return Status::error("the engine gave a frame the encoder cannot take",
                         retexture::StatusCode::Internal);
  gst_video_info_set_format(&info_, format, frame.width, frame.height);
  info_.fps_n = input_.fps_n;
  info_.fps_d = input_.fps_d;
  info_.par_n = input_.par_n;
  info_.par_d = input_.par_d;
  if (GST_VIDEO_INFO_IS_YUV(&info_)) info_.colorimetry = input_.colorimetry;
  GstCaps* caps = gst_video_info_to_caps(&info_);
  gst_app_src_set_caps(GST_APP_SRC(appsrc_), caps);
  gst_caps_unref(caps);
  capsSet_ = true;
  return Status::success();
}

Status ClipEncoder::push(uint64_t index, const FrameView& frame) {
  if (!capsSet_)
    if (Status st = setCaps(frame); !st) return st;
  if (frame.width != GST_VIDEO_INFO_WIDTH(&info_) || frame.height != GST_VIDEO_INFO_HEIGHT(&info_))
    return Status::error("frame " + std::to_string(index) + " changed size",
                         retexture::StatusCode::Internal);
  GstBuffer* buffer = gst_buffer_new_allocate(nullptr, GST_VIDEO_INFO_SIZE(&info_), nullptr);
  GstVideoFrame mapped;
  if (!gst_video_frame_map(&mapped, &info_, buffer, GST_MAP_WRITE)) {
    gst_buffer_unref(buffer);
    return Status::error("cannot map an output buffer", retexture::StatusCode::Internal);
  }
  copyInto(frame, mapped);
  gst_video_frame_unmap(&mapped);
  const bool rate = input_.fps_n > 0 && input_.fps_d > 0;
  const GstClockTime byRate =
      rate ? gst_util_uint64_scale(index, GST_SECOND * input_.fps_d, input_.fps_n)
           : GST_CLOCK_TIME_NONE;
  GST_BUFFER_PTS(buffer) =
      index < pts_.size() && GST_CLOCK_TIME_IS_VALID(pts_[index]) ? pts_[index] : byRate;
  GST_BUFFER_DURATION(buffer) = index < durations_.size() ? durations_[index] : GST_CLOCK_TIME_NONE;
  if (gst_app_src_push_buffer(GST_APP_SRC(appsrc_), buffer) != GST_FLOW_OK) {
    if (Status st = pipeline_.poll(); !st) return st;
    return Status::error("the encoder stopped at frame " + std::to_string(index),
                         retexture::StatusCode::Internal);
  }
  return pipeline_.poll();
}

Status ClipEncoder::finish() {
  gst_app_src_end_of_stream(GST_APP_SRC(appsrc_));
  Status st = pipeline_.waitEos(120.0);
  pipeline_.stop();
  return st;
}

}  // namespace retexture_clip
