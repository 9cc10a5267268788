// SPDX-License-Identifier: GPL-3.0-or-later
// GstRetexture: the "retexture" video filter; it only translates between GStreamer and the engine.

/**
 * SECTION:element-retexture
 * @title: retexture
 *
 * Replaces the texture of a surface in live video (Guo et al. 2005, "Image and video
 * retexturing"). At the key frame the region is selected, meshed and given Poisson texture
 * coordinates; later frames track the mesh and composite the new texture under the original
 * shading, in place.
 *
 * The region comes from exactly one of #GstRetexture:region-mask, #GstRetexture:region-rect
 * and #GstRetexture:region-color: if several are set, the one set last wins. Every property
 * can change while PLAYING and takes effect at the next frame.
 *
 * With #GstRetexture:stats-interval N > 0 the element posts an element message
 * "retexture-stats" every N frames with the engine's per-frame statistics.
 *
 * The key frame's initialisation takes hundreds of milliseconds at 720p. With
 * #GstRetexture:key-frame-mode auto (the default) it runs on a thread of its own when the
 * pipeline is live (upstream answers the latency query with live = TRUE, as v4l2src does): the
 * key frame and the frames after it pass through untouched until it is ready, then the newest
 * frame is registered to the key frame and retexturing starts there. A file pipeline stays
 * synchronous: the key frame itself is textured and every run gives the same output. The element
 * posts a "retexture-key-frame" message when a key frame starts aside (event key-frame-started)
 * and when one takes effect (event initialised or rekeyed, with passed-through = the frames left
 * untouched meanwhile).
 *
 * With #GstRetexture:spring-per-frame and #GstRetexture:temporal-smoothing > 0 the smoothing needs
 * the next frame: the element holds one frame (each buffer leaves with the next one, the last
 * at EOS, with its own timestamps) and adds one frame time to the latency query's answer.
 *
 * ## Example launch line
 * |[
 * gst-launch-1.0 v4l2src ! videoconvert ! retexture texture=cloth.png region-rect=200,120,240,240 !
 * videoconvert ! autovideosink
 * ]|
 */

#include "gst_retexture.hpp"

#include <gst/video/video.h>

#include <exception>
#include <memory>
#include <string>

#include "option_properties.hpp"
#include "retexture_state.hpp"
#include "translate.hpp"

GST_DEBUG_CATEGORY_STATIC(gst_retexture_debug);
#define GST_CAT_DEFAULT gst_retexture_debug

using retexture::EngineConfig;
using retexture::FrameEvent;
using retexture::RegionSource;

struct _GstRetexture {
  GstVideoFilter parent;
  RetextureState* state;  // C++ state; new in _init, delete in _finalize
};

#define DEFAULT_TEXTURE nullptr
#define DEFAULT_TEXTURE_SWATCH nullptr
#define DEFAULT_REGION_MASK nullptr
#define DEFAULT_REGION_RECT nullptr
#define DEFAULT_REGION_COLOR nullptr
#define DEFAULT_STATS_INTERVAL 0u
// Every other property's default, range and blurb is the engine's option table's
// (retexture/engine_options.hpp): the element, retexture-clip and the tests read the same rows.

enum {
  PROP_0,
  PROP_TEXTURE,
  PROP_TEXTURE_SWATCH,
  PROP_REGION_MASK,
  PROP_REGION_RECT,
  PROP_REGION_COLOR,
  PROP_STATS_INTERVAL,
  PROP_FIRST_OPTION,  // engineOptions()[i] is property PROP_FIRST_OPTION + i
};

enum { SIGNAL_REINIT, LAST_SIGNAL };
static guint gst_retexture_signals[LAST_SIGNAL];

// YUY2 carries one chroma pair per two pixels: an odd width is refused here, so that negotiation
// puts a converter in front instead of the engine rejecting every frame.
#define RETEXTURE_CAPS                                                          \
  GST_VIDEO_CAPS_MAKE("{ I420, NV12, BGR, RGB, BGRx, RGBx, BGRA, RGBA }")       \
  "; video/x-raw, format = (string) YUY2, width = (int) [ 2, 2147483646, 2 ], " \
  "height = " GST_VIDEO_SIZE_RANGE ", framerate = " GST_VIDEO_FPS_RANGE

static GstStaticPadTemplate sink_template =
    GST_STATIC_PAD_TEMPLATE("sink", GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS(RETEXTURE_CAPS));
static GstStaticPadTemplate src_template =
    GST_STATIC_PAD_TEMPLATE("src", GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS(RETEXTURE_CAPS));

G_DEFINE_TYPE_WITH_CODE(GstRetexture, gst_retexture, GST_TYPE_VIDEO_FILTER,
                        GST_DEBUG_CATEGORY_INIT(gst_retexture_debug, "retexture", 0,
                                                "retexture video retexturing element"));
GST_ELEMENT_REGISTER_DEFINE(retexture, "retexture", GST_RANK_NONE, GST_TYPE_RETEXTURE);

namespace {

void resetWarnings(RetextureState& s) {
  s.warnedEmpty = false;
  s.warnedError = false;
  s.lastWarning.clear();
}

std::string stringOf(const GValue* value) {
  const gchar* s = g_value_get_string(value);
  return s ? s : "";
}

const gchar* nullIfEmpty(const std::string& s) {
  return s.empty() ? nullptr : s.c_str();
}

// A region property was set (under the object lock): a non-empty value makes it the source,
// the last one set wins; an empty one clears it if it was the source. A value that does not
// parse is refused: the previous region stays. Returns why it was refused.
std::string setRegion(RetextureState& s, EngineConfig& c, RegionSource source,
                      const std::string& text) {
  if (text.empty()) {
    if (c.regionSource == source) c.regionSource = RegionSource::None;
    if (source == RegionSource::Mask) c.regionMaskPath.clear();
    return "";
  }
  if (source == RegionSource::Rect) {
    retexture::RectI rect;
    const retexture::Status st = retexture::parseRegionRect(text, rect);
    if (!st) return st.message();
    c.regionRect = rect;
    s.rectText = text;
  }
  if (source == RegionSource::Color) {
    retexture::ColorRgb color;
    const retexture::Status st = retexture::parseRegionColor(text, color);
    if (!st) return st.message();
    c.regionColor = color;
    s.colorText = text;
  }
  if (source == RegionSource::Mask) c.regionMaskPath = text;
  c.regionSource = source;
  return "";
}

// Every value but the texture and region, which may still be unset while the element is being
// configured (start reports a missing texture; without a region frames pass through).
retexture::Status checkSettings(EngineConfig c) {
  if (c.regionSource == RegionSource::None) c.regionSource = RegionSource::Color;
  if (c.texturePath.empty() && c.textureSwatchPath.empty()) c.texturePath = "unset";
  return c.check();
}

// The debug detail of an engine error: what the engine was given.
std::string describe(const EngineConfig& c) {
  const std::string texture = c.texturePath.empty() ? "texture-swatch '" + c.textureSwatchPath + "'"
                                                    : "texture '" + c.texturePath + "'";
  return texture + ", region " + retexture::toString(c.regionSource) +
         (c.regionSource == RegionSource::Mask ? " '" + c.regionMaskPath + "'" : std::string());
}

// Posts a failed engine status in the error domain its code names.
void postEngineError(GstRetexture* self, const retexture::Status& st, const EngineConfig& c) {
  const std::string debug = describe(c);
  switch (st.code()) {
    case retexture::StatusCode::NotFound:
      GST_ELEMENT_ERROR(self, RESOURCE, NOT_FOUND, ("%s", st.message().c_str()),
                        ("%s", debug.c_str()));
      break;
    case retexture::StatusCode::Internal:
      GST_ELEMENT_ERROR(self, LIBRARY, FAILED, ("%s", st.message().c_str()), ("%s", debug.c_str()));
      break;
    default:
      GST_ELEMENT_ERROR(self, RESOURCE, SETTINGS, ("%s", st.message().c_str()),
                        ("%s", debug.c_str()));
      break;
  }
}

// The engine holds one frame when spring-per-frame has temporal-smoothing (the smoothing needs
// the next frame): the latency query then adds a frame, and a latency message says it changed.
void updateLatency(GstRetexture* self) {
  RetextureState& s = *self->state;
  const int frames = s.engine ? s.engine->latencyFrames() : 0;
  if (s.latencyFrames.exchange(frames) == frames) return;
  s.held.valid = false;  // a result held under the other setting is not shown
  GST_DEBUG_OBJECT(self, "the engine holds %d frame(s)", frames);
  gst_element_post_message(GST_ELEMENT(self), gst_message_new_latency(GST_OBJECT(self)));
}

// Asks upstream whether the stream is live (a camera) for key-frame-mode=auto.
bool upstreamLive(GstRetexture* self) {
  GstQuery* query = gst_query_new_latency();
  gboolean live = FALSE;
  if (gst_pad_peer_query(GST_BASE_TRANSFORM_SINK_PAD(self), query))
    gst_query_parse_latency(query, &live, nullptr, nullptr);
  gst_query_unref(query);
  return live;
}

// The element's settings as the engine takes them: a mask of another size is scaled (with a
// warning), the element counts frames up to key-frame itself, and auto's key frame
// is async exactly when the stream is live: a camera must not stall, a file must stay
// deterministic.
void forEngine(GstRetexture* self, EngineConfig& config) {
  RetextureState& s = *self->state;
  config.scaleMismatchedMask = true;
  config.keyFrame = 0;
  if (config.keyFrameMode == retexture::KeyFrameMode::Auto)
    config.keyFrameMode = s.live ? retexture::KeyFrameMode::Async : retexture::KeyFrameMode::Sync;
  s.asyncKey = config.keyFrameMode == retexture::KeyFrameMode::Async;
}

// Builds the engine from the pending config (streaming thread or start). Without a region there
// is no engine and frames pass through; that is warned about, not an error. On failure the
// status is returned and the engine stays null.
retexture::Status buildEngine(GstRetexture* self, EngineConfig* used) {
  RetextureState& s = *self->state;
  GST_OBJECT_LOCK(self);
  EngineConfig config = s.config;
  const std::string refused = s.refused;
  s.dirty = false;
  s.reinitRequested = false;
  GST_OBJECT_UNLOCK(self);

  s.engine.reset();
  s.keyTaken = false;
  s.lastState = retexture::EngineState::WaitingForKeyFrame;
  *used = config;
  resetWarnings(s);
  if (config.regionSource == RegionSource::None) {
    const retexture::Status st = checkSettings(config);
    if (!st) return st;
    GST_ELEMENT_WARNING(self, RESOURCE, SETTINGS,
                        ("No region is set: frames pass through until one of region-mask, "
                         "region-rect or region-color is set%s%s",
                         refused.empty() ? "" : ". ", refused.c_str()),
                        (nullptr));
    return retexture::Status::success();
  }
  forEngine(self, config);
  auto engine = std::make_unique<retexture::Engine>(config);
  if (!engine->valid()) return engine->error();
  s.engine = std::move(engine);
  s.framesSinceStats = 0;
  GST_DEBUG_OBJECT(self, "engine ready: %s", describe(config).c_str());
  return retexture::Status::success();
}

// Posts what a processed frame needs the application to know. False: the stream must stop.
bool report(GstRetexture* self, const retexture::FrameStats& stats) {
  RetextureState& s = *self->state;
  switch (stats.event) {
    case FrameEvent::EmptyRegion:
      if (!s.warnedEmpty)
        GST_ELEMENT_WARNING(self, STREAM, FAILED,
                            ("The region to retexture is empty: %s", stats.message.c_str()),
                            ("frames pass through until reinit or a new region"));
      s.warnedEmpty = true;
      break;
    case FrameEvent::Error:
      if (!s.engine->valid()) {
        GST_ELEMENT_ERROR(self, LIBRARY, FAILED, ("%s", stats.message.c_str()), (nullptr));
        return false;
      }
      if (!s.warnedError)
        GST_ELEMENT_WARNING(self, STREAM, FAILED, ("Retexturing failed: %s", stats.message.c_str()),
                            ("frames pass through until reinit"));
      s.warnedError = true;
      break;
    case FrameEvent::KeyFrameStarted:
      GST_INFO_OBJECT(self, "key frame %" G_GUINT64_FORMAT ": initialising aside",
                      stats.frameIndex);
      break;
    case FrameEvent::Initialised:
      GST_INFO_OBJECT(self,
                      "key frame in use at frame %" G_GUINT64_FORMAT
                      ": %d nodes, %d frames passed through",
                      stats.frameIndex, stats.nodes, stats.passedThrough);
      break;
    case FrameEvent::TrackingLost:
      GST_INFO_OBJECT(self, "tracking lost at frame %" G_GUINT64_FORMAT ": %s", stats.frameIndex,
                      stats.message.c_str());
      break;
    case FrameEvent::Reacquired:
      GST_INFO_OBJECT(self, "region reacquired at frame %" G_GUINT64_FORMAT, stats.frameIndex);
      break;
    case FrameEvent::Rekeyed:
      GST_ELEMENT_WARNING(self, STREAM, FAILED,
                          ("The region was lost and found again; the texture starts again from a "
                           "new key frame at frame %" G_GUINT64_FORMAT,
                           stats.frameIndex),
                          (nullptr));
      break;
    case FrameEvent::None:
      break;
  }
  const bool keyEvent = stats.event == FrameEvent::KeyFrameStarted ||
                        stats.event == FrameEvent::Initialised ||
                        stats.event == FrameEvent::Rekeyed || stats.passedThrough > 0;
  if (keyEvent)
    gst_element_post_message(
        GST_ELEMENT(self),
        gst_message_new_element(GST_OBJECT(self),
                                retexture_gst::keyFrameStructure(stats, s.asyncKey)));
  if (!stats.warning.empty() && stats.warning != s.lastWarning) {
    GST_ELEMENT_WARNING(self, RESOURCE, SETTINGS, ("%s", stats.warning.c_str()), (nullptr));
    s.lastWarning = stats.warning;
  }
  return true;
}

}  // namespace

namespace {

// Sets one property on a copy of the config (under the object lock). False: not ours.
bool assign(RetextureState& s, EngineConfig& c, guint id, const GValue* value,
            std::string* refused) {
  if (const retexture::EngineOption* option =
          retexture_gst::optionForProperty(id, PROP_FIRST_OPTION)) {
    retexture_gst::setOption(*option, c, value);
    return true;
  }
  switch (id) {
    case PROP_TEXTURE:  // texture and texture-swatch: the one set last is used
      c.texturePath = stringOf(value);
      if (!c.texturePath.empty()) c.textureSwatchPath.clear();
      break;
    case PROP_TEXTURE_SWATCH:
      c.textureSwatchPath = stringOf(value);
      if (!c.textureSwatchPath.empty()) c.texturePath.clear();
      break;
    case PROP_REGION_MASK:
      *refused = setRegion(s, c, RegionSource::Mask, stringOf(value));
      break;
    case PROP_REGION_RECT:
      *refused = setRegion(s, c, RegionSource::Rect, stringOf(value));
      break;
    case PROP_REGION_COLOR:
      *refused = setRegion(s, c, RegionSource::Color, stringOf(value));
      break;
    case PROP_STATS_INTERVAL:
      s.statsInterval = g_value_get_uint(value);
      break;
    default:
      return false;
  }
  return true;
}

}  // namespace

// Every value is checked here, on a copy: a bad one is refused with a warning and the previous
// value stays, so that a typo in a live application never stops the stream.
static void gst_retexture_set_property(GObject* object, guint id, const GValue* value,
                                       GParamSpec* pspec) {
  GstRetexture* self = GST_RETEXTURE(object);
  RetextureState& s = *self->state;
  try {
    std::string refused;
    GST_OBJECT_LOCK(self);
    const std::string rectText = s.rectText, colorText = s.colorText;
    EngineConfig c = s.config;
    if (!assign(s, c, id, value, &refused)) {
      GST_OBJECT_UNLOCK(self);
      G_OBJECT_WARN_INVALID_PROPERTY_ID(object, id, pspec);
      return;
    }
    const retexture::Status st = checkSettings(c);
    if (refused.empty() && !st) refused = std::string(pspec->name) + ": " + st.message();
    if (refused.empty()) {
      s.config = c;
      if (id != PROP_STATS_INTERVAL) s.dirty = true;
    } else {
      s.rectText = rectText;
      s.colorText = colorText;
      s.refused = refused;
    }
    GST_OBJECT_UNLOCK(self);
    // Logged after unlocking, to keep the locked section to plain assignments.
    if (!refused.empty()) GST_WARNING_OBJECT(self, "%s; the previous value stays", refused.c_str());
  } catch (const std::exception& e) {
    GST_ERROR_OBJECT(self, "setting %s failed: %s", pspec->name, e.what());
  } catch (...) {
    GST_ERROR_OBJECT(self, "setting %s failed", pspec->name);
  }
}

static void gst_retexture_get_property(GObject* object, guint id, GValue* value,
                                       GParamSpec* pspec) {
  GstRetexture* self = GST_RETEXTURE(object);
  const RetextureState& s = *self->state;
  const EngineConfig& c = s.config;
  GST_OBJECT_LOCK(self);
  if (const retexture::EngineOption* option =
          retexture_gst::optionForProperty(id, PROP_FIRST_OPTION)) {
    retexture_gst::getOption(*option, c, value);
    GST_OBJECT_UNLOCK(self);
    return;
  }
  switch (id) {
    case PROP_TEXTURE:
      g_value_set_string(value, nullIfEmpty(c.texturePath));
      break;
    case PROP_TEXTURE_SWATCH:
      g_value_set_string(value, nullIfEmpty(c.textureSwatchPath));
      break;
    case PROP_REGION_MASK:
      g_value_set_string(value, nullIfEmpty(c.regionMaskPath));
      break;
    case PROP_REGION_RECT:
      g_value_set_string(value, nullIfEmpty(s.rectText));
      break;
    case PROP_REGION_COLOR:
      g_value_set_string(value, nullIfEmpty(s.colorText));
      break;
    case PROP_STATS_INTERVAL:
      g_value_set_uint(value, s.statsInterval);
      break;
    default:
      G_OBJECT_WARN_INVALID_PROPERTY_ID(object, id, pspec);
      break;
  }
  GST_OBJECT_UNLOCK(self);
}

static void gst_retexture_reinit(GstRetexture* self) {
  GST_OBJECT_LOCK(self);
  self->state->reinitRequested = true;
  GST_OBJECT_UNLOCK(self);
  GST_DEBUG_OBJECT(self, "reinit requested: the next frame becomes the key frame");
}

static gboolean gst_retexture_start(GstBaseTransform* trans) {
  GstRetexture* self = GST_RETEXTURE(trans);
  RetextureState& s = *self->state;
  try {
    s.sawBuffer = false;
    s.liveKnown = false;
    s.live = false;
    s.buffers = 0;
    s.counted = 0;
    EngineConfig used;
    const retexture::Status st = buildEngine(self, &used);
    if (!st) postEngineError(self, st, used);
    return st.ok();
  } catch (const std::exception& e) {
    GST_ELEMENT_ERROR(self, CORE, FAILED, ("Internal error while starting"), ("%s", e.what()));
  } catch (...) {
    GST_ELEMENT_ERROR(self, CORE, FAILED, ("Internal error while starting"), (nullptr));
  }
  return FALSE;
}

static gboolean gst_retexture_stop(GstBaseTransform* trans) {
  GstRetexture* self = GST_RETEXTURE(trans);
  self->state->engine.reset();
  self->state->keyTaken = false;
  self->state->held.valid = false;
  self->state->latencyFrames = 0;
  return TRUE;
}

// The latency query adds the frame that the engine holds (spring-per-frame with
// temporal-smoothing) to what upstream reports.
static gboolean gst_retexture_query(GstBaseTransform* trans, GstPadDirection direction,
                                    GstQuery* query) {
  GstRetexture* self = GST_RETEXTURE(trans);
  const gboolean ok =
      GST_BASE_TRANSFORM_CLASS(gst_retexture_parent_class)->query(trans, direction, query);
  if (!ok || direction != GST_PAD_SRC || GST_QUERY_TYPE(query) != GST_QUERY_LATENCY) return ok;
  const int frames = self->state->latencyFrames;
  const GstClockTime frame = self->state->frameDuration;
  if (frames <= 0 || !GST_CLOCK_TIME_IS_VALID(frame)) return ok;
  gboolean live = FALSE;
  GstClockTime min = 0, max = GST_CLOCK_TIME_NONE;
  gst_query_parse_latency(query, &live, &min, &max);
  min += frames * frame;
  if (GST_CLOCK_TIME_IS_VALID(max)) max += frames * frame;
  gst_query_set_latency(query, live, min, max);
  return ok;
}

// Nothing to rebuild on a caps change: the engine takes a new key frame when the frame size or
// format changes, on the first frame of the new caps.
static gboolean gst_retexture_set_info(GstVideoFilter* filter, GstCaps*, GstVideoInfo* in_info,
                                       GstCaps*, GstVideoInfo*) {
  GST_INFO_OBJECT(filter, "caps: %s %dx%d",
                  gst_video_format_to_string(GST_VIDEO_INFO_FORMAT(in_info)),
                  GST_VIDEO_INFO_WIDTH(in_info), GST_VIDEO_INFO_HEIGHT(in_info));
  return TRUE;
}

namespace {

// The buffer's frame number in the stream: from its stream time and the frame rate, or counted
// from the segment's start when the stream has no timestamps or rate.
uint64_t streamFrame(GstBaseTransform* trans, GstBuffer* buffer, RetextureState& s) {
  const GstVideoInfo& info = GST_VIDEO_FILTER(trans)->in_info;
  const GstClockTime pts = GST_BUFFER_PTS(buffer);
  const guint64 counted = s.counted++;
  if (!GST_CLOCK_TIME_IS_VALID(pts) || info.fps_n <= 0 || info.fps_d <= 0) return counted;
  const GstClockTime t = gst_segment_to_stream_time(&trans->segment, GST_FORMAT_TIME, pts);
  if (!GST_CLOCK_TIME_IS_VALID(t)) return counted;
  return gst_util_uint64_scale_round(t, static_cast<guint64>(info.fps_n),
                                     static_cast<guint64>(info.fps_d) * GST_SECOND);
}

// Whether this frame passes through untouched (and unmapped): no region, before the key frame,
// or an engine that is idle until it is told otherwise.
bool passesThrough(const RetextureState& s, bool pending, RegionSource source, uint64_t keyFrame) {
  if (pending) return false;  // new settings or a reinit: the engine must see them
  if (source == RegionSource::None || !s.engine) return true;
  if (!s.keyTaken) return s.frameNumber < keyFrame;
  return s.lastState == retexture::EngineState::Idle;
}

}  // namespace

namespace {

void passAside(GstBaseTransform* trans, GstBuffer* buffer, RetextureState& s) {
  GstVideoFrame frame;
  retexture::FrameView view;
  if (gst_video_frame_map(&frame, &GST_VIDEO_FILTER(trans)->in_info, buffer, GST_MAP_READ)) {
    if (retexture_gst::toFrameView(&frame, &view)) s.engine->passFrame(view);
    gst_video_frame_unmap(&frame);
  }
  if (!view.valid()) s.engine->passFrame(view);  // counted all the same
}

}  // namespace

// Before every buffer, passthrough or not: controlled properties, the frame number, the
// passthrough decision (GstBaseTransform reads it after this returns).
static void gst_retexture_before_transform(GstBaseTransform* trans, GstBuffer* buffer) {
  GstRetexture* self = GST_RETEXTURE(trans);
  RetextureState& s = *self->state;
  const GstClockTime t =
      gst_segment_to_stream_time(&trans->segment, GST_FORMAT_TIME, GST_BUFFER_PTS(buffer));
  if (GST_CLOCK_TIME_IS_VALID(t)) gst_object_sync_values(GST_OBJECT(self), t);
  s.frameNumber = streamFrame(trans, buffer, s);
  ++s.buffers;
  const bool discont = GST_BUFFER_IS_DISCONT(buffer) && s.sawBuffer;
  s.sawBuffer = true;
  GST_OBJECT_LOCK(self);
  if (discont) s.resyncRequested = true;
  const bool pending = s.dirty || s.reinitRequested;
  const RegionSource source = s.config.regionSource;
  const uint64_t keyFrame = s.config.keyFrame;
  const bool resync = s.resyncRequested;
  GST_OBJECT_UNLOCK(self);
  if (resync && s.keyTaken && s.frameNumber < keyFrame && s.engine) {
    // Back before the key frame: wait for it again, then key afresh.
    s.keyTaken = false;
    s.engine->reinit();
  }
  // An aside key frame still being built: the buffer passes through, mapped for reading only
  // (no copy), so that the engine can copy its luma for the catch-up.
  const bool aside = !pending && s.keyTaken && s.engine && s.engine->initialising();
  if (aside) passAside(trans, buffer, s);
  const bool pass = aside || passesThrough(s, pending, source, keyFrame);
  // A held result must not come out after a buffer that passed it: it is dropped.
  if (pass) s.held.valid = false;
  gst_base_transform_set_passthrough(trans, pass);
}

namespace {

// Applies what set_property and the signals asked for since the last frame. Never fatal: bad
// settings are warned about and the previous ones stay.
void applyPending(GstRetexture* self) {
  RetextureState& s = *self->state;
  GST_OBJECT_LOCK(self);
  // key-frame-mode=auto follows liveness, known once the pipeline runs: at the first buffer.
  const bool learnLive = !s.liveKnown;
  const bool dirty =
      s.dirty || (learnLive && s.engine && s.config.keyFrameMode == retexture::KeyFrameMode::Auto);
  const bool reinit = s.reinitRequested, resync = s.resyncRequested;
  EngineConfig config = dirty ? s.config : EngineConfig();
  s.dirty = false;
  s.reinitRequested = false;
  s.resyncRequested = false;
  GST_OBJECT_UNLOCK(self);
  if (learnLive) {
    s.live = upstreamLive(self);
    s.liveKnown = true;
    GST_DEBUG_OBJECT(self, "upstream is %slive", s.live ? "" : "not ");
  }

  if (dirty && !s.engine) {
    EngineConfig used;
    const retexture::Status st = buildEngine(self, &used);
    if (!st)
      GST_ELEMENT_WARNING(self, RESOURCE, SETTINGS, ("%s", st.message().c_str()),
                          ("frames pass through until the settings are fixed"));
    updateLatency(self);
    return;
  }
  if (!s.engine) return;
  if (dirty) {
    forEngine(self, config);
    const retexture::Status st = s.engine->update(config);
    updateLatency(self);
    if (st.ok())
      resetWarnings(s);
    else
      GST_ELEMENT_WARNING(self, RESOURCE, SETTINGS, ("%s", st.message().c_str()),
                          ("the new settings were rejected; the previous ones stay in effect"));
  }
  if (reinit) {
    s.engine->reinit();
    resetWarnings(s);
  }
  if (resync && s.keyTaken) s.engine->resync();
}

// One frame's duration: from the caps' frame rate, else the buffer's own.
GstClockTime frameDuration(GstVideoFilter* filter, GstBuffer* buffer) {
  const GstVideoInfo& info = filter->in_info;
  if (info.fps_n > 0 && info.fps_d > 0)
    return gst_util_uint64_scale_int(GST_SECOND, info.fps_d, info.fps_n);
  return GST_BUFFER_DURATION(buffer);
}

RetextureState::HeldTimes timesOf(GstBuffer* buffer) {
  RetextureState::HeldTimes t;
  t.valid = true;
  t.pts = GST_BUFFER_PTS(buffer);
  t.dts = GST_BUFFER_DTS(buffer);
  t.duration = GST_BUFFER_DURATION(buffer);
  return t;
}

void stamp(GstBuffer* buffer, const RetextureState::HeldTimes& t) {
  GST_BUFFER_PTS(buffer) = t.pts;
  GST_BUFFER_DTS(buffer) = t.dts;
  GST_BUFFER_DURATION(buffer) = t.duration;
}

// With the one-frame hold the buffer now carries the previous buffer's result: it leaves with
// that buffer's times. The first one (nothing held yet, or a result from before a flush or a
// passed-through buffer) is dropped.
GstFlowReturn releaseHeld(RetextureState& s, GstBuffer* buffer,
                          const retexture::FrameStats& stats) {
  const RetextureState::HeldTimes out = s.held;
  s.held = timesOf(buffer);
  if (stats.outputFrame < 0 || !out.valid) return GST_BASE_TRANSFORM_FLOW_DROPPED;
  stamp(buffer, out);
  return GST_FLOW_OK;
}

// At EOS the held frame's result is pushed in a buffer of its own, with its times.
void drainHeld(GstRetexture* self) {
  RetextureState& s = *self->state;
  if (!s.engine || !s.held.valid) return;
  s.held.valid = false;
  GstVideoFilter* filter = GST_VIDEO_FILTER(self);
  if (!filter->negotiated) return;
  GstBuffer* out = gst_buffer_new_allocate(nullptr, GST_VIDEO_INFO_SIZE(&filter->in_info), nullptr);
  GstVideoFrame frame;
  retexture::FrameStats stats;
  if (gst_video_frame_map(&frame, &filter->in_info, out, GST_MAP_WRITE)) {
    retexture::FrameView view;
    if (retexture_gst::toFrameView(&frame, &view)) stats = s.engine->flush(view);
    gst_video_frame_unmap(&frame);
  }
  if (stats.outputFrame < 0) {
    gst_buffer_unref(out);
    return;
  }
  stamp(out, s.held);
  const GstFlowReturn flow = gst_pad_push(GST_BASE_TRANSFORM_SRC_PAD(self), out);
  GST_DEBUG_OBJECT(self, "pushed the held frame at EOS: %s", gst_flow_get_name(flow));
}

GstFlowReturn processFrame(GstRetexture* self, GstVideoFrame* frame) {
  RetextureState& s = *self->state;
  applyPending(self);
  if (!s.engine) return GST_FLOW_OK;
  GST_OBJECT_LOCK(self);
  const unsigned statsInterval = s.statsInterval;
  const uint64_t keyFrame = s.config.keyFrame;
  GST_OBJECT_UNLOCK(self);
  if (!s.keyTaken && s.frameNumber < keyFrame) return GST_FLOW_OK;
  s.keyTaken = true;

  retexture::FrameView view;
  if (!retexture_gst::toFrameView(frame, &view)) return GST_FLOW_NOT_NEGOTIATED;
  const bool held = s.engine->latencyFrames() > 0;
  s.frameDuration = frameDuration(GST_VIDEO_FILTER(self), frame->buffer);
  retexture::FrameStats stats = s.engine->process(view);
  stats.frameIndex = s.frameNumber;
  s.lastState = stats.state;
  if (!report(self, stats)) return GST_FLOW_ERROR;
  const GstFlowReturn flow = held ? releaseHeld(s, frame->buffer, stats) : GST_FLOW_OK;

  if (statsInterval > 0 && ++s.framesSinceStats >= statsInterval) {
    s.framesSinceStats = 0;
    gst_element_post_message(
        GST_ELEMENT(self),
        gst_message_new_element(GST_OBJECT(self), retexture_gst::statsStructure(stats)));
  }
  return flow;
}

}  // namespace

static GstFlowReturn gst_retexture_transform_frame_ip(GstVideoFilter* filter,
                                                      GstVideoFrame* frame) {
  GstRetexture* self = GST_RETEXTURE(filter);
  try {
    return processFrame(self, frame);
  } catch (const std::exception& e) {
    GST_ELEMENT_ERROR(self, CORE, FAILED, ("Internal error while processing a frame"),
                      ("%s", e.what()));
  } catch (...) {
    GST_ELEMENT_ERROR(self, CORE, FAILED, ("Internal error while processing a frame"), (nullptr));
  }
  return GST_FLOW_ERROR;
}

static gboolean gst_retexture_sink_event(GstBaseTransform* trans, GstEvent* event) {
  GstRetexture* self = GST_RETEXTURE(trans);
  RetextureState& s = *self->state;
  switch (GST_EVENT_TYPE(event)) {
    case GST_EVENT_FLUSH_STOP:
      GST_OBJECT_LOCK(self);
      s.resyncRequested = true;
      GST_OBJECT_UNLOCK(self);
      s.counted = 0;
      s.held.valid = false;
      break;
    case GST_EVENT_SEGMENT:
      s.counted = 0;
      break;
    case GST_EVENT_EOS: {
      GST_OBJECT_LOCK(self);
      const bool region = s.config.regionSource != RegionSource::None;
      const guint64 keyFrame = s.config.keyFrame;
      GST_OBJECT_UNLOCK(self);
      if (region && !s.keyTaken)
        GST_ELEMENT_WARNING(
            self, STREAM, FAILED,
            ("The stream ended before key-frame %" G_GUINT64_FORMAT ": nothing was retextured",
             keyFrame),
            ("%" G_GUINT64_FORMAT " buffers, the last one stream frame %" G_GUINT64_FORMAT,
             s.buffers, s.frameNumber));
      drainHeld(self);
      break;
    }
    default:
      break;
  }
  return GST_BASE_TRANSFORM_CLASS(gst_retexture_parent_class)->sink_event(trans, event);
}

static void gst_retexture_finalize(GObject* object) {
  GstRetexture* self = GST_RETEXTURE(object);
  delete self->state;
  self->state = nullptr;
  G_OBJECT_CLASS(gst_retexture_parent_class)->finalize(object);
}

static void gst_retexture_init(GstRetexture* self) {
  self->state = new RetextureState();
  GstBaseTransform* trans = GST_BASE_TRANSFORM(self);
  gst_base_transform_set_in_place(trans, TRUE);
  gst_base_transform_set_qos_enabled(trans, TRUE);
}

static void install(GObjectClass* klass, guint id, GParamSpec* pspec) {
  g_object_class_install_property(klass, id, pspec);
}

static void gst_retexture_class_init(GstRetextureClass* klass) {
  GObjectClass* gobject_class = G_OBJECT_CLASS(klass);
  GstElementClass* element_class = GST_ELEMENT_CLASS(klass);
  GstBaseTransformClass* trans_class = GST_BASE_TRANSFORM_CLASS(klass);
  GstVideoFilterClass* filter_class = GST_VIDEO_FILTER_CLASS(klass);

  gobject_class->set_property = gst_retexture_set_property;
  gobject_class->get_property = gst_retexture_get_property;
  gobject_class->finalize = gst_retexture_finalize;

  const auto flags = static_cast<GParamFlags>(G_PARAM_READWRITE | G_PARAM_STATIC_STRINGS |
                                              GST_PARAM_MUTABLE_PLAYING);
  install(gobject_class, PROP_TEXTURE,
          g_param_spec_string("texture", "Texture", "PNG or JPEG image to put on the region",
                              DEFAULT_TEXTURE, flags));
  install(gobject_class, PROP_TEXTURE_SWATCH,
          g_param_spec_string("texture-swatch", "Texture swatch",
                              "PNG or JPEG swatch (16-256 px a side) from which a seamless texture "
                              "is synthesized at the key frame (Kwatra et al. graph-cut quilting). "
                              "Of texture and texture-swatch the one set last is used",
                              DEFAULT_TEXTURE_SWATCH, flags));
  install(gobject_class, PROP_REGION_MASK,
          g_param_spec_string("region-mask", "Region mask",
                              "8-bit image, non-zero inside the region at the key frame (scaled "
                              "with a warning if its size differs). Of region-mask, region-rect "
                              "and region-color the one set last is used",
                              DEFAULT_REGION_MASK, flags));
  install(gobject_class, PROP_REGION_RECT,
          g_param_spec_string("region-rect", "Region rectangle",
                              "\"x,y,w,h\" in pixels around the surface at the key frame; the "
                              "region is segmented inside it. The last region-* set is used",
                              DEFAULT_REGION_RECT, flags));
  install(gobject_class, PROP_REGION_COLOR,
          g_param_spec_string("region-color", "Region colour",
                              "\"#RRGGBB\": the region of this colour at the key frame (every "
                              "part at least a tenth of the largest). The last region-* set is "
                              "used",
                              DEFAULT_REGION_COLOR, flags));
  retexture_gst::installOptionProperties(gobject_class, PROP_FIRST_OPTION, flags);
  install(gobject_class, PROP_STATS_INTERVAL,
          g_param_spec_uint("stats-interval", "Stats interval",
                            "Post a \"retexture-stats\" element message every N frames (0: never)",
                            0, G_MAXUINT, DEFAULT_STATS_INTERVAL, flags));

  gst_retexture_signals[SIGNAL_REINIT] = g_signal_new_class_handler(
      "reinit", G_TYPE_FROM_CLASS(klass),
      static_cast<GSignalFlags>(G_SIGNAL_RUN_LAST | G_SIGNAL_ACTION),
      G_CALLBACK(gst_retexture_reinit), nullptr, nullptr, nullptr, G_TYPE_NONE, 0);

  gst_element_class_set_static_metadata(
      element_class, "Video retexturing", "Filter/Effect/Video",
      "Replaces the texture of a moving surface, keeping its shading and motion",
      "retexture developers <https://example.invalid/retexture>");
  gst_element_class_add_static_pad_template(element_class, &sink_template);
  gst_element_class_add_static_pad_template(element_class, &src_template);

  trans_class->start = GST_DEBUG_FUNCPTR(gst_retexture_start);
  trans_class->stop = GST_DEBUG_FUNCPTR(gst_retexture_stop);
  trans_class->before_transform = GST_DEBUG_FUNCPTR(gst_retexture_before_transform);
  trans_class->sink_event = GST_DEBUG_FUNCPTR(gst_retexture_sink_event);
  trans_class->query = GST_DEBUG_FUNCPTR(gst_retexture_query);
  // Passthrough means the element does nothing: no region, before the key frame, idle.
  trans_class->transform_ip_on_passthrough = FALSE;
  filter_class->set_info = GST_DEBUG_FUNCPTR(gst_retexture_set_info);
  filter_class->transform_frame_ip = GST_DEBUG_FUNCPTR(gst_retexture_transform_frame_ip);
}
