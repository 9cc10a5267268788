// SPDX-License-Identifier: GPL-3.0-or-later
// The look's element properties (issue 20): shading and texture-filter, defaults and round trips.
#include <string>

#include "element_fixture.hpp"
#include "retexture/engine_config.hpp"

namespace {

// The nick of enum property `name`'s current value.
std::string nickOf(GstElement* e, const char* name) {
  GParamSpec* spec = g_object_class_find_property(G_OBJECT_GET_CLASS(e), name);
  if (!spec || !G_IS_PARAM_SPEC_ENUM(spec)) return "";
  gint value = -1;
  g_object_get(e, name, &value, nullptr);
  GEnumValue* v = g_enum_get_value(G_PARAM_SPEC_ENUM(spec)->enum_class, value);
  return v ? v->value_nick : "";
}

}  // namespace

using LookPropertyTest = ElementFixture;

TEST_F(LookPropertyTest, DefaultsAreTheEngines) {
  GstElement* e = makeElement({});
  ASSERT_NE(e, nullptr);
  const retexture::EngineConfig d;
  EXPECT_EQ(nickOf(e, "shading"), retexture::toString(d.shading));
  EXPECT_EQ(nickOf(e, "texture-filter"), retexture::toString(d.textureFilter));
}

TEST_F(LookPropertyTest, RoundTripByNick) {
  GstElement* e = makeElement({{"shading", "guo"}, {"texture-filter", "bilinear"}});
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(nickOf(e, "shading"), "guo");
  EXPECT_EQ(nickOf(e, "texture-filter"), "bilinear");
  gst_util_set_object_arg(G_OBJECT(e), "shading", "ratio");
  gst_util_set_object_arg(G_OBJECT(e), "texture-filter", "trilinear");
  EXPECT_EQ(nickOf(e, "shading"), "ratio");
  EXPECT_EQ(nickOf(e, "texture-filter"), "trilinear");
}
