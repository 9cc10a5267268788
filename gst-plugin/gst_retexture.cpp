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
 * ## Example launch line
 * |[
 * gst-launch-1.0 v4l2src ! videoconvert ! retexture texture=cloth.png region-rect=200,120,240,240 !
 * videoconvert ! autovideosink
 * ]|
 */

#include "gst_retexture.hpp"

#include <gst/video/video.h>

#include <memory>
#include <string>

#include "property_syntax.hpp"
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

namespace {

const EngineConfig kDefaults;  // the engine's in-class defaults are the element's defaults

}  // namespace

#define DEFAULT_TEXTURE nullptr
#define DEFAULT_REGION_MASK nullptr
#define DEFAULT_REGION_RECT nullptr
#define DEFAULT_REGION_COLOR nullptr
#define DEFAULT_REGION_TOLERANCE (static_cast<guint>(kDefaults.regionTolerance))
#define DEFAULT_KEY_FRAME (static_cast<guint64>(kDefaults.keyFrame))
#define DEFAULT_SHADING_WEIGHT (kDefaults.shadingWeight)
#define DEFAULT_SHADING (static_cast<gint>(kDefaults.shading))
#define DEFAULT_TEXTURE_FILTER (static_cast<gint>(kDefaults.textureFilter))
#define DEFAULT_K1 (kDefaults.k1)
#define DEFAULT_K2 (kDefaults.k2)
#define DEFAULT_MESH_SPACING (kDefaults.meshSpacing)
#define DEFAULT_TEXTURE_SCALE (kDefaults.textureScale)
#define DEFAULT_TEXTURE_ANGLE (kDefaults.textureAngle)
#define DEFAULT_TEXTURE_OFFSET_X (kDefaults.textureOffsetX)
#define DEFAULT_TEXTURE_OFFSET_Y (kDefaults.textureOffsetY)
#define DEFAULT_TEXTURE_WRAP (wrapToGst(kDefaults.textureWrap))
#define DEFAULT_STABILIZE (kDefaults.stabilize)
#define DEFAULT_VISIBILITY (kDefaults.visibility)
#define DEFAULT_MATCH_THRESHOLD (kDefaults.matchThreshold)
#define DEFAULT_MOTION_THRESHOLD (kDefaults.motionThreshold)
#define DEFAULT_DEBUG_OVERLAY (kDefaults.debugOverlay)
#define DEFAULT_STATS_INTERVAL 0u

enum {
  PROP_0,
  PROP_TEXTURE,
  PROP_REGION_MASK,
  PROP_REGION_RECT,
  PROP_REGION_COLOR,
  PROP_REGION_TOLERANCE,
  PROP_KEY_FRAME,
  PROP_SHADING_WEIGHT,
  PROP_SHADING,
  PROP_TEXTURE_FILTER,
  PROP_K1,
  PROP_K2,
  PROP_MESH_SPACING,
  PROP_TEXTURE_SCALE,
  PROP_TEXTURE_ANGLE,
  PROP_TEXTURE_OFFSET_X,
  PROP_TEXTURE_OFFSET_Y,
  PROP_TEXTURE_WRAP,
  PROP_STABILIZE,
  PROP_VISIBILITY,
  PROP_MATCH_THRESHOLD,
  PROP_MOTION_THRESHOLD,
  PROP_DEBUG_OVERLAY,
  PROP_STATS_INTERVAL,
};

enum { SIGNAL_REINIT, LAST_SIGNAL };
static guint gst_retexture_signals[LAST_SIGNAL];

#define RETEXTURE_CAPS GST_VIDEO_CAPS_MAKE("{ I420, NV12, YUY2, BGR, RGB, BGRx, RGBx, BGRA, RGBA }")

static GstStaticPadTemplate sink_template =
    GST_STATIC_PAD_TEMPLATE("sink", GST_PAD_SINK, GST_PAD_ALWAYS, GST_STATIC_CAPS(RETEXTURE_CAPS));
static GstStaticPadTemplate src_template =
    GST_STATIC_PAD_TEMPLATE("src", GST_PAD_SRC, GST_PAD_ALWAYS, GST_STATIC_CAPS(RETEXTURE_CAPS));

G_DEFINE_TYPE_WITH_CODE(GstRetexture, gst_retexture, GST_TYPE_VIDEO_FILTER,
                        GST_DEBUG_CATEGORY_INIT(gst_retexture_debug, "retexture", 0,
                                                "retexture video retexturing element"));
GST_ELEMENT_REGISTER_DEFINE(retexture, "retexture", GST_RANK_NONE, GST_TYPE_RETEXTURE);

GType gst_retexture_wrap_get_type(void) {
  static GType type = 0;
  static const GEnumValue values[] = {
      {GST_RETEXTURE_WRAP_REPEAT, "Tile the texture", "repeat"},
      {GST_RETEXTURE_WRAP_MIRROR, "Tile the texture, mirroring every other tile", "mirror"},
      {GST_RETEXTURE_WRAP_CLAMP, "Repeat the texture's edge pixels", "clamp"},
      {0, nullptr, nullptr},
  };
  if (g_once_init_enter(&type))
    g_once_init_leave(&type, g_enum_register_static("GstRetextureWrap", values));
  return type;
}

namespace {

// The engine's own enum values are the GEnum values: nothing to translate.
GType shadingGetType() {
  static GType type = 0;
  static const GEnumValue values[] = {
      {static_cast<gint>(retexture::ShadingModel::Guo),
       "Guo et al. eq. 10-12: a share of the image's luma replaces the texture's", "guo"},
      {static_cast<gint>(retexture::ShadingModel::Ratio),
       "The texture times the surface's shading (luma over albedo), plus highlights", "ratio"},
      {0, nullptr, nullptr},
  };
  if (g_once_init_enter(&type))
    g_once_init_leave(&type, g_enum_register_static("GstRetextureShading", values));
  return type;
}

GType textureFilterGetType() {
  static GType type = 0;
  static const GEnumValue values[] = {
      {static_cast<gint>(retexture::TextureFilter::Bilinear),
       "Bilinear at full resolution (aliases where the texture is minified)", "bilinear"},
      {static_cast<gint>(retexture::TextureFilter::Trilinear),
       "Trilinear in a mip pyramid at the texture's footprint", "trilinear"},
      {0, nullptr, nullptr},
  };
  if (g_once_init_enter(&type))
    g_once_init_leave(&type, g_enum_register_static("GstRetextureTextureFilter", values));
  return type;
}

GstRetextureWrap wrapToGst(retexture::TextureWrap wrap) {
  switch (wrap) {
    case retexture::TextureWrap::Mirror:
      return GST_RETEXTURE_WRAP_MIRROR;
    case retexture::TextureWrap::Clamp:
      return GST_RETEXTURE_WRAP_CLAMP;
    default:
      return GST_RETEXTURE_WRAP_REPEAT;
  }
}

retexture::TextureWrap wrapFromGst(gint wrap) {
  switch (wrap) {
    case GST_RETEXTURE_WRAP_MIRROR:
      return retexture::TextureWrap::Mirror;
    case GST_RETEXTURE_WRAP_CLAMP:
      return retexture::TextureWrap::Clamp;
    default:
      return retexture::TextureWrap::Repeat;
  }
}

std::string stringOf(const GValue* value) {
  const gchar* s = g_value_get_string(value);
  return s ? s : "";
}

const gchar* nullIfEmpty(const std::string& s) {
  return s.empty() ? nullptr : s.c_str();
}

// A region property was set (under the object lock): a non-empty value makes it the source,
// the last one set wins; an empty one clears it if it was the source. Returns the parse error.
std::string setRegion(RetextureState& s, RegionSource source, const std::string& text) {
  EngineConfig& c = s.config;
  if (text.empty()) {
    if (c.regionSource == source) {
      c.regionSource = RegionSource::None;
      s.regionError.clear();
    }
    return "";
  }
  std::string error;
  bool ok = true;
  if (source == RegionSource::Mask) c.regionMaskPath = text;
  if (source == RegionSource::Rect)
    ok = retexture_gst::parseRegionRect(text, &c.regionRect, &error);
  if (source == RegionSource::Color)
    ok = retexture_gst::parseRegionColor(text, &c.regionColor, &error);
  c.regionSource = source;
  s.regionError = error;
  return ok ? "" : error;
}

void resetWarnings(RetextureState& s) {
  s.warnedEmpty = false;
  s.warnedError = false;
  s.lastWarning.clear();
}

// Builds the engine from the pending config (streaming thread or start); posts the error.
gboolean buildEngine(GstRetexture* self) {
  RetextureState& s = *self->state;
  GST_OBJECT_LOCK(self);
  EngineConfig config = s.config;
  const std::string regionError = s.regionError;
  s.dirty = false;
  s.reinitRequested = false;
  GST_OBJECT_UNLOCK(self);

  s.engine.reset();
  if (!regionError.empty()) {
    GST_ELEMENT_ERROR(self, RESOURCE, SETTINGS, ("%s", regionError.c_str()), (nullptr));
    return FALSE;
  }
  config.scaleMismatchedMask = true;  // a mask of another size is scaled, with a warning
  auto engine = std::make_unique<retexture::Engine>(config);
  if (!engine->valid()) {
    const std::string& message = engine->error().message();
    const bool missing = (!config.texturePath.empty() &&
                          !g_file_test(config.texturePath.c_str(), G_FILE_TEST_EXISTS)) ||
                         (config.regionSource == RegionSource::Mask &&
                          !g_file_test(config.regionMaskPath.c_str(), G_FILE_TEST_EXISTS));
    if (missing)
      GST_ELEMENT_ERROR(self, RESOURCE, NOT_FOUND, ("%s", message.c_str()), (nullptr));
    else
      GST_ELEMENT_ERROR(self, RESOURCE, SETTINGS, ("%s", message.c_str()), (nullptr));
    return FALSE;
  }
  s.engine = std::move(engine);
  s.framesSinceStats = 0;
  resetWarnings(s);
  GST_DEBUG_OBJECT(self, "engine ready: texture %s, region %s", config.texturePath.c_str(),
                   retexture::toString(config.regionSource));
  return TRUE;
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
    case FrameEvent::Initialised:
      GST_INFO_OBJECT(self, "key frame %" G_GUINT64_FORMAT ": %d nodes", stats.frameIndex,
                      stats.nodes);
      break;
    case FrameEvent::TrackingLost:
      GST_INFO_OBJECT(self, "tracking lost at frame %" G_GUINT64_FORMAT ": %s", stats.frameIndex,
                      stats.message.c_str());
      break;
    case FrameEvent::Reacquired:
      GST_INFO_OBJECT(self, "region reacquired at frame %" G_GUINT64_FORMAT, stats.frameIndex);
      break;
    case FrameEvent::None:
      break;
  }
  if (!stats.warning.empty() && stats.warning != s.lastWarning) {
    GST_ELEMENT_WARNING(self, RESOURCE, SETTINGS, ("%s", stats.warning.c_str()), (nullptr));
    s.lastWarning = stats.warning;
  }
  return true;
}

}  // namespace

static void gst_retexture_set_property(GObject* object, guint id, const GValue* value,
                                       GParamSpec* pspec) {
  GstRetexture* self = GST_RETEXTURE(object);
  RetextureState& s = *self->state;
  EngineConfig& c = s.config;
  std::string regionWarning;
  GST_OBJECT_LOCK(self);
  switch (id) {
    case PROP_TEXTURE:
      c.texturePath = stringOf(value);
      break;
    case PROP_REGION_MASK:
      c.regionMaskPath = stringOf(value);
      regionWarning = setRegion(s, RegionSource::Mask, c.regionMaskPath);
      break;
    case PROP_REGION_RECT:
      s.rectText = stringOf(value);
      regionWarning = setRegion(s, RegionSource::Rect, s.rectText);
      break;
    case PROP_REGION_COLOR:
      s.colorText = stringOf(value);
      regionWarning = setRegion(s, RegionSource::Color, s.colorText);
      break;
    case PROP_REGION_TOLERANCE:
      c.regionTolerance = static_cast<int>(g_value_get_uint(value));
      break;
    case PROP_KEY_FRAME:
      c.keyFrame = g_value_get_uint64(value);
      break;
    case PROP_SHADING_WEIGHT:
      c.shadingWeight = g_value_get_double(value);
      break;
    case PROP_SHADING:
      c.shading = static_cast<retexture::ShadingModel>(g_value_get_enum(value));
      break;
    case PROP_TEXTURE_FILTER:
      c.textureFilter = static_cast<retexture::TextureFilter>(g_value_get_enum(value));
      break;
    case PROP_K1:
      c.k1 = g_value_get_double(value);
      break;
    case PROP_K2:
      c.k2 = g_value_get_double(value);
      break;
    case PROP_MESH_SPACING:
      c.meshSpacing = g_value_get_int(value);
      break;
    case PROP_TEXTURE_SCALE:
      c.textureScale = g_value_get_double(value);
      break;
    case PROP_TEXTURE_ANGLE:
      c.textureAngle = g_value_get_double(value);
      break;
    case PROP_TEXTURE_OFFSET_X:
      c.textureOffsetX = g_value_get_double(value);
      break;
    case PROP_TEXTURE_OFFSET_Y:
      c.textureOffsetY = g_value_get_double(value);
      break;
    case PROP_TEXTURE_WRAP:
      c.textureWrap = wrapFromGst(g_value_get_enum(value));
      break;
    case PROP_STABILIZE:
      c.stabilize = g_value_get_boolean(value);
      break;
    case PROP_VISIBILITY:
      c.visibility = g_value_get_boolean(value);
      break;
    case PROP_MATCH_THRESHOLD:
      c.matchThreshold = g_value_get_double(value);
      break;
    case PROP_MOTION_THRESHOLD:
      c.motionThreshold = g_value_get_double(value);
      break;
    case PROP_DEBUG_OVERLAY:
      c.debugOverlay = g_value_get_boolean(value);
      break;
    case PROP_STATS_INTERVAL:
      s.statsInterval = g_value_get_uint(value);
      break;
    default:
      GST_OBJECT_UNLOCK(self);
      G_OBJECT_WARN_INVALID_PROPERTY_ID(object, id, pspec);
      return;
  }
  if (id != PROP_STATS_INTERVAL) s.dirty = true;
  GST_OBJECT_UNLOCK(self);
  // Logged after unlocking, to keep the locked section to plain assignments.
  if (!regionWarning.empty()) GST_WARNING_OBJECT(self, "%s", regionWarning.c_str());
}

static void gst_retexture_get_property(GObject* object, guint id, GValue* value,
                                       GParamSpec* pspec) {
  GstRetexture* self = GST_RETEXTURE(object);
  const RetextureState& s = *self->state;
  const EngineConfig& c = s.config;
  GST_OBJECT_LOCK(self);
  switch (id) {
    case PROP_TEXTURE:
      g_value_set_string(value, nullIfEmpty(c.texturePath));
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
    case PROP_REGION_TOLERANCE:
      g_value_set_uint(value, static_cast<guint>(c.regionTolerance));
      break;
    case PROP_KEY_FRAME:
      g_value_set_uint64(value, c.keyFrame);
      break;
    case PROP_SHADING_WEIGHT:
      g_value_set_double(value, c.shadingWeight);
      break;
    case PROP_SHADING:
      g_value_set_enum(value, static_cast<gint>(c.shading));
      break;
    case PROP_TEXTURE_FILTER:
      g_value_set_enum(value, static_cast<gint>(c.textureFilter));
      break;
    case PROP_K1:
      g_value_set_double(value, c.k1);
      break;
    case PROP_K2:
      g_value_set_double(value, c.k2);
      break;
    case PROP_MESH_SPACING:
      g_value_set_int(value, c.meshSpacing);
      break;
    case PROP_TEXTURE_SCALE:
      g_value_set_double(value, c.textureScale);
      break;
    case PROP_TEXTURE_ANGLE:
      g_value_set_double(value, c.textureAngle);
      break;
    case PROP_TEXTURE_OFFSET_X:
      g_value_set_double(value, c.textureOffsetX);
      break;
    case PROP_TEXTURE_OFFSET_Y:
      g_value_set_double(value, c.textureOffsetY);
      break;
    case PROP_TEXTURE_WRAP:
      g_value_set_enum(value, wrapToGst(c.textureWrap));
      break;
    case PROP_STABILIZE:
      g_value_set_boolean(value, c.stabilize);
      break;
    case PROP_VISIBILITY:
      g_value_set_boolean(value, c.visibility);
      break;
    case PROP_MATCH_THRESHOLD:
      g_value_set_double(value, c.matchThreshold);
      break;
    case PROP_MOTION_THRESHOLD:
      g_value_set_double(value, c.motionThreshold);
      break;
    case PROP_DEBUG_OVERLAY:
      g_value_set_boolean(value, c.debugOverlay);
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
  self->state->haveInfo = false;
  return buildEngine(self);
}

static gboolean gst_retexture_stop(GstBaseTransform* trans) {
  GstRetexture* self = GST_RETEXTURE(trans);
  self->state->engine.reset();
  self->state->haveInfo = false;
  return TRUE;
}

static gboolean gst_retexture_set_info(GstVideoFilter* filter, GstCaps*, GstVideoInfo* in_info,
                                       GstCaps*, GstVideoInfo*) {
  GstRetexture* self = GST_RETEXTURE(filter);
  RetextureState& s = *self->state;
  const GstVideoFormat format = GST_VIDEO_INFO_FORMAT(in_info);
  const int width = GST_VIDEO_INFO_WIDTH(in_info), height = GST_VIDEO_INFO_HEIGHT(in_info);
  if (s.haveInfo && (format != s.format || width != s.width || height != s.height)) {
    // The key frame no longer matches the stream: start again from a fresh engine.
    GST_INFO_OBJECT(self, "caps changed to %s %dx%d: re-initialising",
                    gst_video_format_to_string(format), width, height);
    if (!buildEngine(self)) return FALSE;
  }
  s.haveInfo = true;
  s.format = format;
  s.width = width;
  s.height = height;
  return TRUE;
}

static GstFlowReturn gst_retexture_transform_frame_ip(GstVideoFilter* filter,
                                                      GstVideoFrame* frame) {
  GstRetexture* self = GST_RETEXTURE(filter);
  RetextureState& s = *self->state;

  GST_OBJECT_LOCK(self);
  const bool dirty = s.dirty, reinit = s.reinitRequested;
  EngineConfig config;
  std::string regionError;
  if (dirty) {
    config = s.config;
    regionError = s.regionError;
  }
  const unsigned statsInterval = s.statsInterval;
  s.dirty = false;
  s.reinitRequested = false;
  GST_OBJECT_UNLOCK(self);

  if (!s.engine) {  // start failed and was ignored upstream: nothing sensible to do
    GST_ELEMENT_ERROR(self, CORE, STATE_CHANGE, ("The retexture engine is not initialised"),
                      (nullptr));
    return GST_FLOW_ERROR;
  }
  if (dirty) {
    if (!regionError.empty()) {
      GST_ELEMENT_ERROR(self, RESOURCE, SETTINGS, ("%s", regionError.c_str()), (nullptr));
      return GST_FLOW_ERROR;
    }
    config.scaleMismatchedMask = true;
    const retexture::Status st = s.engine->update(config);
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

  retexture::FrameView view;
  if (!retexture_gst::toFrameView(frame, &view)) return GST_FLOW_NOT_NEGOTIATED;
  const retexture::FrameStats stats = s.engine->process(view);
  if (!report(self, stats)) return GST_FLOW_ERROR;

  if (statsInterval > 0 && ++s.framesSinceStats >= statsInterval) {
    s.framesSinceStats = 0;
    gst_element_post_message(
        GST_ELEMENT(self),
        gst_message_new_element(GST_OBJECT(self), retexture_gst::statsStructure(stats)));
  }
  return GST_FLOW_OK;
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
                              "\"#RRGGBB\": the largest connected region of this colour at the "
                              "key frame. The last region-* set is used",
                              DEFAULT_REGION_COLOR, flags));
  install(gobject_class, PROP_REGION_TOLERANCE,
          g_param_spec_uint("region-tolerance", "Region tolerance",
                            "Chroma distance accepted around region-color", 0, 255,
                            DEFAULT_REGION_TOLERANCE, flags));
  install(gobject_class, PROP_KEY_FRAME,
          g_param_spec_uint64("key-frame", "Key frame",
                              "Index of the key frame; earlier frames pass through", 0, G_MAXUINT64,
                              DEFAULT_KEY_FRAME, flags));
  install(gobject_class, PROP_SHADING_WEIGHT,
          g_param_spec_double("shading-weight", "Shading weight",
                              "1 shows the texture's own colours, 0 transfers the surface's "
                              "shading fully",
                              0.0, 1.0, DEFAULT_SHADING_WEIGHT, flags));
  install(gobject_class, PROP_SHADING,
          g_param_spec_enum("shading", "Shading",
                            "How the surface's shading reaches the texture: ratio multiplies the "
                            "texture by it (folds, fall-off, highlights), guo is eq. 10-12",
                            shadingGetType(), DEFAULT_SHADING, flags));
  install(gobject_class, PROP_TEXTURE_FILTER,
          g_param_spec_enum("texture-filter", "Texture filter",
                            "How a minified texture is sampled: trilinear (mip pyramid, no "
                            "shimmer) or bilinear",
                            textureFilterGetType(), DEFAULT_TEXTURE_FILTER, flags));
  install(gobject_class, PROP_K1,
          g_param_spec_double("k1", "k1",
                              "Image-gradient weight along a texture axis (Guo et al. eq. 2, 4)",
                              0.0, 10.0, DEFAULT_K1, flags));
  install(gobject_class, PROP_K2,
          g_param_spec_double("k2", "k2",
                              "Image-gradient weight across a texture axis (Guo et al. eq. 3, 5)",
                              0.0, 10.0, DEFAULT_K2, flags));
  install(gobject_class, PROP_MESH_SPACING,
          g_param_spec_int("mesh-spacing", "Mesh spacing",
                           "Pixels between mesh nodes on the boundary and inside", 4, 128,
                           DEFAULT_MESH_SPACING, flags));
  install(gobject_class, PROP_TEXTURE_SCALE,
          g_param_spec_double("texture-scale", "Texture scale", "Texture pixels per image pixel",
                              0.01, 100.0, DEFAULT_TEXTURE_SCALE, flags));
  install(gobject_class, PROP_TEXTURE_ANGLE,
          g_param_spec_double("texture-angle", "Texture angle",
                              "Texture rotation in degrees about the region's centre", -360.0,
                              360.0, DEFAULT_TEXTURE_ANGLE, flags));
  install(gobject_class, PROP_TEXTURE_OFFSET_X,
          g_param_spec_double("texture-offset-x", "Texture offset x",
                              "Horizontal texture shift in texture pixels", -1e6, 1e6,
                              DEFAULT_TEXTURE_OFFSET_X, flags));
  install(gobject_class, PROP_TEXTURE_OFFSET_Y,
          g_param_spec_double("texture-offset-y", "Texture offset y",
                              "Vertical texture shift in texture pixels", -1e6, 1e6,
                              DEFAULT_TEXTURE_OFFSET_Y, flags));
  install(
      gobject_class, PROP_TEXTURE_WRAP,
      g_param_spec_enum("texture-wrap", "Texture wrap", "What the texture does outside its image",
                        GST_TYPE_RETEXTURE_WRAP, DEFAULT_TEXTURE_WRAP, flags));
  install(gobject_class, PROP_STABILIZE,
          g_param_spec_boolean("stabilize", "Stabilize", "Detect and repair unstable mesh nodes",
                               DEFAULT_STABILIZE, flags));
  install(gobject_class, PROP_VISIBILITY,
          g_param_spec_boolean("visibility", "Visibility",
                               "Update the region boundary for occlusion and disocclusion",
                               DEFAULT_VISIBILITY, flags));
  install(gobject_class, PROP_MATCH_THRESHOLD,
          g_param_spec_double("match-threshold", "Match threshold",
                              "Mean YCbCr patch difference above which a node is unstable", 0.0,
                              255.0, DEFAULT_MATCH_THRESHOLD, flags));
  install(gobject_class, PROP_MOTION_THRESHOLD,
          g_param_spec_double("motion-threshold", "Motion threshold",
                              "Pixels from the neighbours' median motion above which a node is "
                              "unstable",
                              0.0, 1000.0, DEFAULT_MOTION_THRESHOLD, flags));
  install(gobject_class, PROP_DEBUG_OVERLAY,
          g_param_spec_boolean("debug-overlay", "Debug overlay",
                               "Draw the mesh, unstable nodes and the boundary on the output",
                               DEFAULT_DEBUG_OVERLAY, flags));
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
  filter_class->set_info = GST_DEBUG_FUNCPTR(gst_retexture_set_info);
  filter_class->transform_frame_ip = GST_DEBUG_FUNCPTR(gst_retexture_transform_frame_ip);

  gst_type_mark_as_plugin_api(GST_TYPE_RETEXTURE_WRAP, static_cast<GstPluginAPIFlags>(0));
  gst_type_mark_as_plugin_api(shadingGetType(), static_cast<GstPluginAPIFlags>(0));
  gst_type_mark_as_plugin_api(textureFilterGetType(), static_cast<GstPluginAPIFlags>(0));
}
