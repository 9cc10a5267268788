// SPDX-License-Identifier: GPL-3.0-or-later
// The option table: defaults, text round trips, range errors, and agreement with check().
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "retexture/engine_options.hpp"

using namespace retexture;

namespace {

// A config that check() accepts, to probe one option at a time.
EngineConfig validConfig() {
  EngineConfig c;
  c.texturePath = "cloth.png";
  c.regionSource = RegionSource::Color;
  return c;
}

}  // namespace

TEST(EngineOptions, NamesAreUniqueKebabCaseAndDocumented) {
  std::set<std::string> names;
  for (const EngineOption& o : engineOptions()) {
    EXPECT_TRUE(names.insert(o.name).second) << o.name << " twice";
    for (const char* p = o.name; *p; ++p)
      EXPECT_TRUE((*p >= 'a' && *p <= 'z') || (*p >= '0' && *p <= '9') || *p == '-') << o.name;
    EXPECT_GT(std::string(o.blurb).size(), 10u) << o.name;
    EXPECT_LE(o.min, o.max) << o.name;
    if (o.kind == OptionKind::Choice) {
      EXPECT_EQ(o.max + 1, double(o.choices.size())) << o.name;
    }
  }
  EXPECT_GE(engineOptions().size(), 30u);
  EXPECT_NE(findEngineOption("texture-scale"), nullptr);
  EXPECT_EQ(findEngineOption("no-such-option"), nullptr);
}

TEST(EngineOptions, DefaultsAreInRangeAndFormatBackToThemselves) {
  const EngineConfig defaults;
  for (const EngineOption& o : engineOptions()) {
    EXPECT_TRUE(o.checkRange(o.get(defaults))) << o.name;
    EngineConfig c = validConfig();
    o.set(c, o.kind == OptionKind::Bool ? 1.0 - o.get(defaults) : o.max);  // move it away
    ASSERT_TRUE(o.parse(c, o.format(defaults))) << o.name << " '" << o.format(defaults) << "'";
    EXPECT_EQ(o.get(c), o.get(defaults)) << o.name;
  }
}

TEST(EngineOptions, ChoicesAreTheEngineEnumsInOrder) {
  EngineConfig c;
  ASSERT_TRUE(setEngineOption(c, "texture-wrap", "clamp"));
  EXPECT_EQ(c.textureWrap, TextureWrap::Clamp);
  EXPECT_EQ(findEngineOption("texture-wrap")->format(c), toString(TextureWrap::Clamp));
  ASSERT_TRUE(setEngineOption(c, "tracker", "dense"));
  EXPECT_EQ(c.tracker, TrackerKind::Dense);
  ASSERT_TRUE(setEngineOption(c, "shading", "guo"));
  EXPECT_EQ(c.shading, ShadingModel::Guo);
  ASSERT_TRUE(setEngineOption(c, "texture-filter", "bilinear"));
  EXPECT_EQ(c.textureFilter, TextureFilter::Bilinear);
  const Status bad = setEngineOption(c, "shading", "phong");
  EXPECT_FALSE(bad);
  EXPECT_NE(bad.message().find("guo or ratio"), std::string::npos) << bad.message();
}

TEST(EngineOptions, BadTextNamesTheOptionAndLeavesTheConfig) {
  EngineConfig c;
  for (const auto& [name, text] :
       std::initializer_list<std::pair<const char*, std::string>>{{"mesh-spacing", "abc"},
                                                                  {"mesh-spacing", "2"},
                                                                  {"mesh-spacing", "16.5"},
                                                                  {"texture-scale", "nan"},
                                                                  {"texture-scale", "1e9"},
                                                                  {"visibility", "maybe"},
                                                                  {"key-frame", ""},
                                                                  {"k1", std::string("\0\0", 2)},
                                                                  {"k1", std::string("1\0x", 3)}}) {
    const Status st = setEngineOption(c, name, text);
    EXPECT_FALSE(st) << name << "=" << text;
    EXPECT_NE(st.message().find(name), std::string::npos) << st.message();
  }
  EXPECT_EQ(c.meshSpacing, EngineConfig().meshSpacing);
  EXPECT_FALSE(setEngineOption(c, "no-such-option", "1"));
  ASSERT_TRUE(setEngineOption(c, "visibility", "off"));
  EXPECT_FALSE(c.visibility);
  ASSERT_TRUE(setEngineOption(c, "key-frame", "12345678901"));
  EXPECT_EQ(c.keyFrame, 12345678901u);
}

// check() takes its ranges from the table: a value just outside any option's range is refused,
// and the message names that option.
TEST(EngineOptions, CheckRefusesEveryOptionJustOutsideItsRange) {
  for (const EngineOption& o : engineOptions()) {
    if (o.kind == OptionKind::Bool) continue;
    const double step = o.kind == OptionKind::Double ? (o.max - o.min) * 1e-3 + 1e-12 : 1.0;
    for (double bad : {o.min - step, o.max + step}) {
      if (bad < 0 && (o.kind == OptionKind::Unsigned || o.kind == OptionKind::Choice)) continue;
      if (bad == o.min || bad == o.max) continue;  // key-frame's 2^53: no double beyond it
      EngineConfig c = validConfig();
      o.set(c, bad);
      const Status st = c.check();
      EXPECT_FALSE(st) << o.name << " = " << bad;
      EXPECT_NE(st.message().find(o.name), std::string::npos) << st.message();
    }
  }
  EXPECT_TRUE(validConfig().check());
}

TEST(RegionSyntax, RectAndColourAreStrict) {
  RectI r;
  ASSERT_TRUE(parseRegionRect(" 200, 120 ,240,240 ", r));
  EXPECT_EQ(r.x, 200);
  EXPECT_EQ(r.height, 240);
  for (const char* bad : {"", "1,2,3", "1,2,3,4,5", "-1,0,10,10", "0,0,0,10", "a,b,c,d", "1;2;3;4"})
    EXPECT_FALSE(parseRegionRect(bad, r)) << bad;
  EXPECT_FALSE(parseRegionRect(std::string("1,2,3,4\0,5", 10), r));  // nothing after a NUL
  ColorRgb c;
  ASSERT_TRUE(parseRegionColor("#2060c0", c));
  EXPECT_EQ(c.r, 0x20);
  EXPECT_EQ(c.b, 0xc0);
  ASSERT_TRUE(parseRegionColor("FFFFFF", c));
  for (const char* bad : {"", "#12345", "#1234567", "#gg0000"}) {
    const Status st = parseRegionColor(bad, c);
    EXPECT_FALSE(st) << bad;
    EXPECT_NE(st.message().find("region-color"), std::string::npos);
  }
}
