// SPDX-License-Identifier: GPL-3.0-or-later
// ClipDecoder: uridecodebin's video to an I420 appsink, other streams to fakesinks.
#include "clip_decoder.hpp"

#include <gst/app/gstappsink.h>
#include <unistd.h>

#include "media_pipeline.hpp"

namespace retexture_clip {

using retexture::Status;

namespace {

bool isUri(const std::string& input) {
  return gst_uri_is_valid(input.c_str()) && input.find("://") != std::string::npos;
}

retexture::FrameView viewOf(const GstVideoFrame& frame) {
  retexture::FrameView view;
  view.format = retexture::PixelFormat::I420;
  view.width = GST_VIDEO_FRAME_WIDTH(&frame);
  view.height = GST_VIDEO_FRAME_HEIGHT(&frame);
  for (int p = 0; p < 3; ++p) {
    view.data[p] = static_cast<uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(&frame, p));
    view.stride[p] = GST_VIDEO_FRAME_PLANE_STRIDE(&frame, p);
  }
  return view;
}

}  // namespace

std::string ClipDecoder::uriOf(const std::string& input) {
  if (isUri(input)) return input;
  gchar* uri = gst_filename_to_uri(input.c_str(), nullptr);
  std::string out = uri ? uri : "";
  g_free(uri);
  return out;
}

void ClipDecoder::onPadAdded(GstElement*, GstPad* pad, ClipDecoder* self) {
  GstCaps* caps = gst_pad_get_current_caps(pad);
  if (!caps) caps = gst_pad_query_caps(pad, nullptr);
  const char* media = gst_structure_get_name(gst_caps_get_structure(caps, 0));
  const bool video = g_str_has_prefix(media, "video/");
  if (g_str_has_prefix(media, "audio/")) self->hasAudio_ = true;
  gst_caps_unref(caps);
  GstPad* convertSink = gst_element_get_static_pad(self->convert_, "sink");
  if (video && !gst_pad_is_linked(convertSink)) {
    self->hasVideo_ = gst_pad_link(pad, convertSink) == GST_PAD_LINK_OK;
  } else {
    // Every other stream (audio, a second video) is drained.
    GstElement* pipeline = GST_ELEMENT(gst_element_get_parent(self->convert_));
    MediaPipeline::drain(pipeline, pad);
    gst_object_unref(pipeline);
  }
  gst_object_unref(convertSink);
}

void ClipDecoder::onNoMorePads(GstElement*, ClipDecoder* self) {
  self->noMorePads_ = true;
}

uint64_t ClipDecoder::estimateTotal(GstElement* pipeline) const {
  gint64 duration = 0;
  if (info_.fps_n <= 0 || info_.fps_d <= 0 ||
      !gst_element_query_duration(pipeline, GST_FORMAT_TIME, &duration) || duration <= 0)
    return 0;
  return gst_util_uint64_scale_round(static_cast<guint64>(duration), info_.fps_n,
                                     static_cast<guint64>(info_.fps_d) * GST_SECOND);
}

Status ClipDecoder::addSample(GstSample* sample, const Options& options) {
  GstBuffer* buffer = gst_sample_get_buffer(sample);
  if (!store_) {
    if (!gst_video_info_from_caps(&info_, gst_sample_get_caps(sample)))
      return Status::error("the decoder gave frames without a video format");
    const bool bt709 = info_.colorimetry.matrix == GST_VIDEO_COLOR_MATRIX_BT709;
    const bool full = info_.colorimetry.range == GST_VIDEO_COLOR_RANGE_0_255;
    store_ = std::make_unique<ClipFrameStore>(
        GST_VIDEO_INFO_WIDTH(&info_), GST_VIDEO_INFO_HEIGHT(&info_),
        bt709 ? retexture::YuvMatrix::Bt709 : retexture::YuvMatrix::Bt601, !full,
        options.memoryBudget, options.spillDir);
  }
  GstVideoFrame frame;
  if (!gst_video_frame_map(&frame, &info_, buffer, GST_MAP_READ))
    return Status::error("cannot map decoded frame " + std::to_string(pts_.size()),
                         retexture::StatusCode::Internal);
  Status st = store_->add(viewOf(frame));
  gst_video_frame_unmap(&frame);
  // As running time: the audio copied from the same demuxer maps its timestamps the same way.
  const GstSegment* segment = gst_sample_get_segment(sample);
  const GstClockTime pts = GST_BUFFER_PTS(buffer);
  pts_.push_back(segment && segment->format == GST_FORMAT_TIME
                     ? gst_segment_to_running_time(segment, GST_FORMAT_TIME, pts)
                     : pts);
  durations_.push_back(GST_BUFFER_DURATION(buffer));
  return st;
}

Status ClipDecoder::decode(const std::string& input, const Options& options,
                           const Progress& progress) {
  if (!isUri(input) && access(input.c_str(), R_OK) != 0)
    return Status::error("cannot read the input '" + input + "': no such file or no permission",
                         retexture::StatusCode::NotFound);
  MediaPipeline pipeline;
  if (Status st = pipeline.parse(
          "uridecodebin name=decode videoconvert name=convert ! video/x-raw,format=I420 ! "
          "appsink name=sink sync=false max-buffers=4",
          "cannot decode '" + input + "'");
      !st)
    return st;
  GstElement* decodebin = pipeline.element("decode");
  convert_ = pipeline.element("convert");
  GstElement* sink = pipeline.element("sink");
  g_object_set(decodebin, "uri", uriOf(input).c_str(), nullptr);
  g_signal_connect(decodebin, "pad-added", G_CALLBACK(onPadAdded), this);
  g_signal_connect(decodebin, "no-more-pads", G_CALLBACK(onNoMorePads), this);
  Status st = pipeline.play();
  uint64_t estimate = 0;
  while (st) {
    GstSample* sample = gst_app_sink_try_pull_sample(GST_APP_SINK(sink), GST_SECOND / 10);
    if (!sample) {
      if (gst_app_sink_is_eos(GST_APP_SINK(sink))) break;
      // Without a video stream the appsink would never see EOS.
      if (noMorePads_ && !hasVideo_) break;
      st = pipeline.poll();
      continue;
    }
    st = addSample(sample, options);
    gst_sample_unref(sample);
    if (pts_.size() == 1) estimate = estimateTotal(pipeline.get());
    if (st && progress && !progress(pts_.size(), estimate)) st = Status::error("cancelled");
  }
  if (st) st = pipeline.poll();
  pipeline.stop();
  gst_object_unref(sink);
  gst_object_unref(convert_);
  gst_object_unref(decodebin);
  convert_ = nullptr;
  if (st && pts_.empty())
    return Status::error("'" + input + "' has no video " + (hasVideo_ ? "frames" : "stream"),
                         retexture::StatusCode::Empty);
  return st;
}

}  // namespace retexture_clip
