// SPDX-License-Identifier: GPL-3.0-or-later
// Element properties: defaults equal EngineConfig's, ranges, round trips, out-of-range rejection.
#include <gst/base/gstbasetransform.h>

#include <cstring>
#include <limits>

#include "element_fixture.hpp"
#include "retexture/engine_config.hpp"
#include "retexture/engine_options.hpp"

namespace {

struct NumericProp {
  const char* name;
  double min, max, engineDefault;
};

// The documented ranges; defaults straight from the engine's in-class initialisers.
std::vector<NumericProp> numericProps() {
  const retexture::EngineConfig d;
  return {
      {"region-tolerance", 0, 255, double(d.regionTolerance)},
      {"shading-weight", 0, 1, d.shadingWeight},
      {"k1", 0, 10, d.k1},
      {"k2", 0, 10, d.k2},
      {"mesh-spacing", 4, 128, double(d.meshSpacing)},
      {"texture-scale", 0.01, 100, d.textureScale},
      {"texture-angle", -360, 360, d.textureAngle},
      {"texture-offset-x", -1e6, 1e6, d.textureOffsetX},
      {"texture-offset-y", -1e6, 1e6, d.textureOffsetY},
      {"match-threshold", 0, 255, d.matchThreshold},
      {"motion-threshold", 0, 1000, d.motionThreshold},
  };
}

// Reads a numeric property of any of the element's numeric types as a double.
double getNumber(GObject* object, const char* name) {
  GParamSpec* pspec = g_object_class_find_property(G_OBJECT_GET_CLASS(object), name);
  GValue v = G_VALUE_INIT;
  g_value_init(&v, pspec->value_type);
  g_object_get_property(object, name, &v);
  double out = 0;
  switch (pspec->value_type) {
    case G_TYPE_DOUBLE:
      out = g_value_get_double(&v);
      break;
    case G_TYPE_INT:
      out = g_value_get_int(&v);
      break;
    case G_TYPE_UINT:
      out = g_value_get_uint(&v);
      break;
    case G_TYPE_UINT64:
      out = double(g_value_get_uint64(&v));
      break;
    default:
      ADD_FAILURE() << name << " is not numeric";
  }
  g_value_unset(&v);
  return out;
}

void setNumber(GObject* object, const char* name, double value) {
  GParamSpec* pspec = g_object_class_find_property(G_OBJECT_GET_CLASS(object), name);
  GValue v = G_VALUE_INIT;
  g_value_init(&v, pspec->value_type);
  switch (pspec->value_type) {
    case G_TYPE_DOUBLE:
      g_value_set_double(&v, value);
      break;
    case G_TYPE_INT:
      g_value_set_int(&v, int(value));
      break;
    case G_TYPE_UINT:
      g_value_set_uint(&v, guint(value));
      break;
    default:
      break;
  }
  g_object_set_property(object, name, &v);
  g_value_unset(&v);
}

void countWarning(const gchar*, GLogLevelFlags, const gchar*, gpointer count) {
  ++*static_cast<int*>(count);
}

}  // namespace

using PropertyTest = ElementFixture;

TEST_F(PropertyTest, DefaultsEqualEngineConfig) {
  GstElement* e = makeElement({});
  ASSERT_NE(e, nullptr);
  const retexture::EngineConfig d;
  for (const NumericProp& p : numericProps()) {
    EXPECT_DOUBLE_EQ(getNumber(G_OBJECT(e), p.name), p.engineDefault) << p.name;
    GParamSpec* pspec = g_object_class_find_property(G_OBJECT_GET_CLASS(e), p.name);
    GValue def = G_VALUE_INIT;
    g_value_init(&def, pspec->value_type);
    g_param_value_set_default(pspec, &def);
    GValue now = G_VALUE_INIT;
    g_value_init(&now, pspec->value_type);
    g_object_get_property(G_OBJECT(e), p.name, &now);
    EXPECT_EQ(gst_value_compare(&def, &now), GST_VALUE_EQUAL) << p.name;
    g_value_unset(&def);
    g_value_unset(&now);
  }
  EXPECT_DOUBLE_EQ(getNumber(G_OBJECT(e), "key-frame"), double(d.keyFrame));
  gboolean stabilize, visibility, overlay;
  guint interval;
  gint wrap;
  gchar *texture, *mask, *rect, *color;
  g_object_get(e, "stabilize", &stabilize, "visibility", &visibility, "debug-overlay", &overlay,
               "stats-interval", &interval, "texture-wrap", &wrap, "texture", &texture,
               "region-mask", &mask, "region-rect", &rect, "region-color", &color, nullptr);
  EXPECT_EQ(bool(stabilize), d.stabilize);
  EXPECT_EQ(bool(visibility), d.visibility);
  EXPECT_EQ(bool(overlay), d.debugOverlay);
  EXPECT_EQ(interval, 0u);
  EXPECT_EQ(d.textureWrap, retexture::TextureWrap::Repeat);
  GEnumValue* nick =
      g_enum_get_value(G_ENUM_CLASS(g_type_class_peek(G_PARAM_SPEC_VALUE_TYPE(
                           g_object_class_find_property(G_OBJECT_GET_CLASS(e), "texture-wrap")))),
                       wrap);
  ASSERT_NE(nick, nullptr);
  EXPECT_STREQ(nick->value_nick, retexture::toString(d.textureWrap));
  EXPECT_EQ(texture, nullptr);
  EXPECT_EQ(mask, nullptr);
  EXPECT_EQ(rect, nullptr);
  EXPECT_EQ(color, nullptr);
}

TEST_F(PropertyTest, RangesAreTheDocumentedOnes) {
  GstElement* e = makeElement({});
  ASSERT_NE(e, nullptr);
  for (const NumericProp& p : numericProps()) {
    GParamSpec* pspec = g_object_class_find_property(G_OBJECT_GET_CLASS(e), p.name);
    ASSERT_NE(pspec, nullptr) << p.name;
    EXPECT_TRUE(pspec->flags & GST_PARAM_MUTABLE_PLAYING) << p.name;
    EXPECT_NE(g_param_spec_get_blurb(pspec), nullptr) << p.name;
    double lo = 0, hi = 0;
    if (G_IS_PARAM_SPEC_DOUBLE(pspec)) {
      lo = G_PARAM_SPEC_DOUBLE(pspec)->minimum;
      hi = G_PARAM_SPEC_DOUBLE(pspec)->maximum;
    } else if (G_IS_PARAM_SPEC_INT(pspec)) {
      lo = G_PARAM_SPEC_INT(pspec)->minimum;
      hi = G_PARAM_SPEC_INT(pspec)->maximum;
    } else if (G_IS_PARAM_SPEC_UINT(pspec)) {
      lo = G_PARAM_SPEC_UINT(pspec)->minimum;
      hi = G_PARAM_SPEC_UINT(pspec)->maximum;
    } else {
      ADD_FAILURE() << p.name << " has an unexpected type";
    }
    EXPECT_DOUBLE_EQ(lo, p.min) << p.name;
    EXPECT_DOUBLE_EQ(hi, p.max) << p.name;
  }
  for (const char* name :
       {"texture", "region-mask", "region-rect", "region-color", "key-frame", "texture-wrap",
        "stabilize", "visibility", "debug-overlay", "stats-interval"}) {
    GParamSpec* pspec = g_object_class_find_property(G_OBJECT_GET_CLASS(e), name);
    ASSERT_NE(pspec, nullptr) << name;
    EXPECT_TRUE(pspec->flags & GST_PARAM_MUTABLE_PLAYING) << name;
  }
}

TEST_F(PropertyTest, RoundTrip) {
  GstElement* e = makeElement({});
  ASSERT_NE(e, nullptr);
  for (const NumericProp& p : numericProps()) {
    const double value = p.min + (p.max - p.min) * 0.375;  // in range, not the default
    const double expected =
        G_IS_PARAM_SPEC_DOUBLE(g_object_class_find_property(G_OBJECT_GET_CLASS(e), p.name))
            ? value
            : double(int(value));
    setNumber(G_OBJECT(e), p.name, value);
    EXPECT_DOUBLE_EQ(getNumber(G_OBJECT(e), p.name), expected) << p.name;
  }
  g_object_set(e, "key-frame", G_GUINT64_CONSTANT(12345678901), "stats-interval", 7u, "stabilize",
               FALSE, "visibility", FALSE, "debug-overlay", TRUE, nullptr);
  gst_util_set_object_arg(G_OBJECT(e), "texture-wrap", "mirror");
  gst_util_set_object_arg(G_OBJECT(e), "texture", "/some/where/cloth.png");
  gst_util_set_object_arg(G_OBJECT(e), "region-mask", "/some/where/mask.png");
  gst_util_set_object_arg(G_OBJECT(e), "region-rect", "200,120,240,240");
  gst_util_set_object_arg(G_OBJECT(e), "region-color", "#2060c0");
  guint64 keyFrame;
  guint interval;
  gboolean stabilize, visibility, overlay;
  gint wrap;
  gchar *texture, *mask, *rect, *color;
  g_object_get(e, "key-frame", &keyFrame, "stats-interval", &interval, "stabilize", &stabilize,
               "visibility", &visibility, "debug-overlay", &overlay, "texture-wrap", &wrap,
               "texture", &texture, "region-mask", &mask, "region-rect", &rect, "region-color",
               &color, nullptr);
  EXPECT_EQ(keyFrame, G_GUINT64_CONSTANT(12345678901));
  EXPECT_EQ(interval, 7u);
  EXPECT_FALSE(stabilize);
  EXPECT_FALSE(visibility);
  EXPECT_TRUE(overlay);
  EXPECT_EQ(wrap, 1);  // mirror
  EXPECT_STREQ(texture, "/some/where/cloth.png");
  EXPECT_STREQ(mask, "/some/where/mask.png");
  EXPECT_STREQ(rect, "200,120,240,240");
  EXPECT_STREQ(color, "#2060c0");
  g_free(texture);
  g_free(mask);
  g_free(rect);
  g_free(color);
  gst_util_set_object_arg(G_OBJECT(e), "texture-wrap", "clamp");
  g_object_get(e, "texture-wrap", &wrap, nullptr);
  EXPECT_EQ(wrap, 2);
}

TEST_F(PropertyTest, OutOfRangeValuesAreRejected) {
  GstElement* e = makeElement({});
  ASSERT_NE(e, nullptr);
  int warnings = 0;
  const guint handler =
      g_log_set_handler("GLib-GObject", G_LOG_LEVEL_WARNING, countWarning, &warnings);
  int expectedWarnings = 0;
  for (const NumericProp& p : numericProps()) {
    GParamSpec* pspec = g_object_class_find_property(G_OBJECT_GET_CLASS(e), p.name);
    const double before = getNumber(G_OBJECT(e), p.name);
    const double span = p.max - p.min;
    for (double bad : {p.max + span + 1, p.min - span - 1}) {
      if (pspec->value_type == G_TYPE_UINT && bad < 0) continue;  // not representable
      setNumber(G_OBJECT(e), p.name, bad);
      ++expectedWarnings;
      const double after = getNumber(G_OBJECT(e), p.name);
      EXPECT_GE(after, p.min) << p.name;
      EXPECT_LE(after, p.max) << p.name;
      EXPECT_DOUBLE_EQ(after, before) << p.name << " changed on an out-of-range value";
    }
  }
  g_log_remove_handler("GLib-GObject", handler);
  EXPECT_EQ(warnings, expectedWarnings);  // GLib refused every one of them
}

TEST_F(PropertyTest, ElementShape) {
  GstElement* e = makeElement({});
  ASSERT_NE(e, nullptr);
  GstElementFactory* factory = gst_element_get_factory(e);
  EXPECT_STREQ(gst_element_factory_get_metadata(factory, GST_ELEMENT_METADATA_KLASS),
               "Filter/Effect/Video");
  EXPECT_TRUE(gst_base_transform_is_in_place(GST_BASE_TRANSFORM(e)));
  EXPECT_TRUE(gst_base_transform_is_qos_enabled(GST_BASE_TRANSFORM(e)));
  GSignalQuery query;
  g_signal_query(g_signal_lookup("reinit", G_OBJECT_TYPE(e)), &query);
  ASSERT_NE(query.signal_id, 0u);
  EXPECT_TRUE(query.signal_flags & G_SIGNAL_ACTION);
  EXPECT_TRUE(query.signal_flags & G_SIGNAL_RUN_LAST);
  EXPECT_EQ(query.n_params, 0u);
}

// The element's properties are the engine's option table: every row is a property with the
// row's default, range, blurb and choices.
TEST_F(PropertyTest, EveryTableOptionIsAPropertyWithItsDefaultRangeAndChoices) {
  GstElement* e = makeElement({});
  ASSERT_NE(e, nullptr);
  const retexture::EngineConfig d;
  for (const retexture::EngineOption& o : retexture::engineOptions()) {
    GParamSpec* pspec = g_object_class_find_property(G_OBJECT_GET_CLASS(e), o.name);
    ASSERT_NE(pspec, nullptr) << o.name;
    EXPECT_STREQ(g_param_spec_get_blurb(pspec), o.blurb) << o.name;
    EXPECT_TRUE(pspec->flags & GST_PARAM_MUTABLE_PLAYING) << o.name;
    EXPECT_EQ(bool(pspec->flags & GST_PARAM_CONTROLLABLE), o.animatable) << o.name;
    if (o.kind == retexture::OptionKind::Choice) {
      ASSERT_TRUE(G_IS_PARAM_SPEC_ENUM(pspec)) << o.name;
      GEnumClass* klass = G_PARAM_SPEC_ENUM(pspec)->enum_class;
      ASSERT_EQ(klass->n_values, o.choices.size()) << o.name;
      for (guint i = 0; i < klass->n_values; ++i)
        EXPECT_STREQ(g_enum_get_value(klass, gint(i))->value_nick, o.choices[i].nick) << o.name;
      gint now = -1;
      g_object_get(e, o.name, &now, nullptr);
      EXPECT_EQ(now, gint(o.get(d))) << o.name;
      continue;
    }
    if (o.kind == retexture::OptionKind::Bool) {
      gboolean now = FALSE;
      g_object_get(e, o.name, &now, nullptr);
      EXPECT_EQ(bool(now), o.get(d) != 0.0) << o.name;
      continue;
    }
    EXPECT_DOUBLE_EQ(getNumber(G_OBJECT(e), o.name), o.get(d)) << o.name;
    if (G_IS_PARAM_SPEC_DOUBLE(pspec)) {
      EXPECT_DOUBLE_EQ(G_PARAM_SPEC_DOUBLE(pspec)->minimum, o.min) << o.name;
      EXPECT_DOUBLE_EQ(G_PARAM_SPEC_DOUBLE(pspec)->maximum, o.max) << o.name;
    } else if (G_IS_PARAM_SPEC_INT(pspec)) {
      EXPECT_DOUBLE_EQ(G_PARAM_SPEC_INT(pspec)->minimum, o.min) << o.name;
      EXPECT_DOUBLE_EQ(G_PARAM_SPEC_INT(pspec)->maximum, o.max) << o.name;
    }
  }
}
