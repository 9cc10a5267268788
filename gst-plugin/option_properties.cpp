// SPDX-License-Identifier: GPL-3.0-or-later
// Param specs made from the option table: names, blurbs, ranges, defaults and enum types.
#include "option_properties.hpp"

#include <gst/gst.h>

#include <string>

namespace retexture_gst {
namespace {

using retexture::EngineOption;
using retexture::OptionKind;

// "texture-wrap" -> "GstRetextureTextureWrap"
std::string enumTypeName(const char* option) {
  std::string name = "GstRetexture";
  bool upper = true;
  for (const char* p = option; *p; ++p) {
    if (*p == '-') {
      upper = true;
      continue;
    }
    name += upper ? static_cast<char>(g_ascii_toupper(*p)) : *p;
    upper = false;
  }
  return name;
}

// The GEnum of a Choice option: value i is choice i, which is the engine enum's value i.
GType enumType(const EngineOption& option) {
  const std::string name = enumTypeName(option.name);
  GType type = g_type_from_name(name.c_str());
  if (type != 0) return type;
  // g_enum_register_static keeps the array for the life of the process.
  auto* values = g_new0(GEnumValue, option.choices.size() + 1);
  for (size_t i = 0; i < option.choices.size(); ++i)
    values[i] = GEnumValue{static_cast<gint>(i), option.choices[i].blurb, option.choices[i].nick};
  type = g_enum_register_static(g_intern_string(name.c_str()), values);
  gst_type_mark_as_plugin_api(type, static_cast<GstPluginAPIFlags>(0));
  return type;
}

GParamSpec* paramSpec(const EngineOption& o, GParamFlags flags) {
  const retexture::EngineConfig defaults;
  const double v = o.get(defaults);
  switch (o.kind) {
    case OptionKind::Bool:
      return g_param_spec_boolean(o.name, o.title, o.blurb, v != 0.0, flags);
    case OptionKind::Int:
      return g_param_spec_int(o.name, o.title, o.blurb, static_cast<gint>(o.min),
                              static_cast<gint>(o.max), static_cast<gint>(v), flags);
    case OptionKind::Unsigned:
      if (o.max > G_MAXUINT)
        return g_param_spec_uint64(o.name, o.title, o.blurb, static_cast<guint64>(o.min),
                                   G_MAXUINT64, static_cast<guint64>(v), flags);
      return g_param_spec_uint(o.name, o.title, o.blurb, static_cast<guint>(o.min),
                               static_cast<guint>(o.max), static_cast<guint>(v), flags);
    case OptionKind::Double:
      return g_param_spec_double(o.name, o.title, o.blurb, o.min, o.max, v, flags);
    case OptionKind::Choice:
      return g_param_spec_enum(o.name, o.title, o.blurb, enumType(o), static_cast<gint>(v), flags);
  }
  return nullptr;
}

}  // namespace

void installOptionProperties(GObjectClass* klass, guint firstId, GParamFlags flags) {
  const auto& table = retexture::engineOptions();
  for (size_t i = 0; i < table.size(); ++i) {
    // The look can follow a GstController (fades, animated placement): synced before every frame.
    const auto f =
        static_cast<GParamFlags>(flags | (table[i].animatable ? GST_PARAM_CONTROLLABLE : 0));
    g_object_class_install_property(klass, firstId + static_cast<guint>(i), paramSpec(table[i], f));
  }
}

const EngineOption* optionForProperty(guint id, guint firstId) {
  const auto& table = retexture::engineOptions();
  if (id < firstId || id - firstId >= table.size()) return nullptr;
  return &table[id - firstId];
}

void setOption(const EngineOption& o, retexture::EngineConfig& c, const GValue* value) {
  switch (o.kind) {
    case OptionKind::Bool:
      o.set(c, g_value_get_boolean(value) ? 1.0 : 0.0);
      break;
    case OptionKind::Int:
      o.set(c, g_value_get_int(value));
      break;
    case OptionKind::Unsigned:
      o.set(c, G_VALUE_HOLDS_UINT64(value) ? static_cast<double>(g_value_get_uint64(value))
                                           : g_value_get_uint(value));
      break;
    case OptionKind::Double:
      o.set(c, g_value_get_double(value));
      break;
    case OptionKind::Choice:
      o.set(c, g_value_get_enum(value));
      break;
  }
}

void getOption(const EngineOption& o, const retexture::EngineConfig& c, GValue* value) {
  const double v = o.get(c);
  switch (o.kind) {
    case OptionKind::Bool:
      g_value_set_boolean(value, v != 0.0);
      break;
    case OptionKind::Int:
      g_value_set_int(value, static_cast<gint>(v));
      break;
    case OptionKind::Unsigned:
      if (G_VALUE_HOLDS_UINT64(value))
        g_value_set_uint64(value, static_cast<guint64>(v));
      else
        g_value_set_uint(value, static_cast<guint>(v));
      break;
    case OptionKind::Double:
      g_value_set_double(value, v);
      break;
    case OptionKind::Choice:
      g_value_set_enum(value, static_cast<gint>(v));
      break;
  }
}

}  // namespace retexture_gst
