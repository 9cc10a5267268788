// SPDX-License-Identifier: GPL-3.0-or-later
// Translation between GStreamer and the engine: video frames to FrameView, FrameStats to messages.
#include "translate.hpp"

namespace retexture_gst {
namespace {

bool toPixelFormat(GstVideoFormat format, retexture::PixelFormat* out) {
  using retexture::PixelFormat;
  switch (format) {
    case GST_VIDEO_FORMAT_I420:
      *out = PixelFormat::I420;
      return true;
    case GST_VIDEO_FORMAT_NV12:
      *out = PixelFormat::NV12;
      return true;
    case GST_VIDEO_FORMAT_YUY2:
      *out = PixelFormat::YUY2;
      return true;
    case GST_VIDEO_FORMAT_BGR:
      *out = PixelFormat::BGR;
      return true;
    case GST_VIDEO_FORMAT_RGB:
      *out = PixelFormat::RGB;
      return true;
    case GST_VIDEO_FORMAT_BGRx:
      *out = PixelFormat::BGRx;
      return true;
    case GST_VIDEO_FORMAT_RGBx:
      *out = PixelFormat::RGBx;
      return true;
    case GST_VIDEO_FORMAT_BGRA:
      *out = PixelFormat::BGRA;
      return true;
    case GST_VIDEO_FORMAT_RGBA:
      *out = PixelFormat::RGBA;
      return true;
    default:
      return false;
  }
}

}  // namespace

bool toFrameView(GstVideoFrame* frame, retexture::FrameView* view) {
  if (!toPixelFormat(GST_VIDEO_FRAME_FORMAT(frame), &view->format)) return false;
  const GstVideoColorimetry& color = frame->info.colorimetry;
  // The engine knows BT.601 and BT.709: BT.2020 and SMPTE 240M are nearer BT.709, the rest
  // (BT.601, FCC, unknown) are BT.601. RGB formats ignore it.
  view->matrix = color.matrix == GST_VIDEO_COLOR_MATRIX_BT709 ||
                         color.matrix == GST_VIDEO_COLOR_MATRIX_BT2020 ||
                         color.matrix == GST_VIDEO_COLOR_MATRIX_SMPTE240M
                     ? retexture::YuvMatrix::Bt709
                     : retexture::YuvMatrix::Bt601;
  view->limitedRange = color.range != GST_VIDEO_COLOR_RANGE_0_255;
  view->width = GST_VIDEO_FRAME_WIDTH(frame);
  view->height = GST_VIDEO_FRAME_HEIGHT(frame);
  const guint planes = GST_VIDEO_FRAME_N_PLANES(frame);
  for (guint i = 0; i < 3; ++i) {
    view->data[i] =
        i < planes ? static_cast<uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(frame, i)) : nullptr;
    view->stride[i] = i < planes ? GST_VIDEO_FRAME_PLANE_STRIDE(frame, i) : 0;
  }
  return true;
}

const char* toString(retexture::FrameEvent event) {
  using retexture::FrameEvent;
  switch (event) {
    case FrameEvent::None:
      return "none";
    case FrameEvent::Initialised:
      return "initialised";
    case FrameEvent::EmptyRegion:
      return "empty-region";
    case FrameEvent::TrackingLost:
      return "tracking-lost";
    case FrameEvent::Reacquired:
      return "reacquired";
    case FrameEvent::Rekeyed:
      return "rekeyed";
    case FrameEvent::Error:
      return "error";
    case FrameEvent::KeyFrameStarted:
      return "key-frame-started";
  }
  return "unknown";
}

GstStructure* statsStructure(const retexture::FrameStats& s) {
  return gst_structure_new(
      "retexture-stats", "state", G_TYPE_STRING, retexture::toString(s.state), "event",
      G_TYPE_STRING, toString(s.event), "modified", G_TYPE_BOOLEAN, s.modified, "frame-index",
      G_TYPE_UINT64, static_cast<guint64>(s.frameIndex), "nodes", G_TYPE_INT, s.nodes,
      "tracked-nodes", G_TYPE_INT, s.trackedNodes, "unstable", G_TYPE_INT, s.unstable,
      "unstable-match", G_TYPE_INT, s.unstableMatch, "unstable-orientation", G_TYPE_INT,
      s.unstableOrientation, "unstable-motion", G_TYPE_INT, s.unstableMotion, "repaired",
      G_TYPE_INT, s.repaired, "flipped-triangles", G_TYPE_INT, s.flippedTriangles, "band-pixels",
      G_TYPE_INT, s.bandPixels, "nodes-added", G_TYPE_INT, s.nodesAdded, "nodes-removed",
      G_TYPE_INT, s.nodesRemoved, "cut-us", G_TYPE_INT64, static_cast<gint64>(s.cutUs),
      "hidden-nodes", G_TYPE_INT, s.hiddenNodes, "occluder-pixels", G_TYPE_INT, s.occluderPixels,
      "outline-windows", G_TYPE_INT, s.outlineWindows, "separability-min", G_TYPE_DOUBLE,
      double(s.separabilityMin), "separability-mean", G_TYPE_DOUBLE, double(s.separabilityMean),
      "initialising", G_TYPE_BOOLEAN, s.initialising, "passed-through", G_TYPE_INT, s.passedThrough,
      "us-init-aside", G_TYPE_INT64, static_cast<gint64>(s.us.initAside), "us-init", G_TYPE_INT64,
      static_cast<gint64>(s.us.init), "us-pyramid", G_TYPE_INT64, static_cast<gint64>(s.us.pyramid),
      "us-track", G_TYPE_INT64, static_cast<gint64>(s.us.track), "us-stabilize", G_TYPE_INT64,
      static_cast<gint64>(s.us.stabilize), "us-anchor", G_TYPE_INT64,
      static_cast<gint64>(s.us.anchor), "us-visibility", G_TYPE_INT64,
      static_cast<gint64>(s.us.visibility), "us-warp", G_TYPE_INT64, static_cast<gint64>(s.us.warp),
      "us-composite", G_TYPE_INT64, static_cast<gint64>(s.us.composite), "us-total", G_TYPE_INT64,
      static_cast<gint64>(s.us.total), "message", G_TYPE_STRING, s.message.c_str(), "warning",
      G_TYPE_STRING, s.warning.c_str(), nullptr);
}

GstStructure* keyFrameStructure(const retexture::FrameStats& s, bool async) {
  return gst_structure_new("retexture-key-frame", "event", G_TYPE_STRING, toString(s.event),
                           "frame-index", G_TYPE_UINT64, static_cast<guint64>(s.frameIndex), "mode",
                           G_TYPE_STRING, async ? "async" : "sync", "passed-through", G_TYPE_INT,
                           s.passedThrough, "nodes", G_TYPE_INT, s.nodes, "us-init-aside",
                           G_TYPE_INT64, static_cast<gint64>(s.us.initAside), "us-init",
                           G_TYPE_INT64, static_cast<gint64>(s.us.init), nullptr);
}

}  // namespace retexture_gst
