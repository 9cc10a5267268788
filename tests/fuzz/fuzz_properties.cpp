// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzz target: the region-rect and region-color parsers and the option table's parsers never
// crash, and what they accept is a value that the config's check() accepts too.
#include <cstdint>
#include <cstdlib>
#include <set>
#include <string>

#include "retexture/engine_options.hpp"

namespace {

void fuzzRegion(const std::string& text) {
  retexture::RectI rect;
  const retexture::Status r = retexture::parseRegionRect(text, rect);
  if (r) {
    if (rect.empty() || rect.x < 0 || rect.y < 0) std::abort();
  } else if (r.message().find("region-rect") == std::string::npos) {
    std::abort();  // a refusal must say which property
  }
  retexture::ColorRgb color;
  const retexture::Status c = retexture::parseRegionColor(text, color);
  if (!c && c.message().find("region-color") == std::string::npos) std::abort();
}

// The first byte picks an option; a value it accepts must pass check() (a valid base config).
void fuzzOption(const std::string& text) {
  if (text.empty()) return;
  const auto& table = retexture::engineOptions();
  const retexture::EngineOption& o = table[static_cast<uint8_t>(text[0]) % table.size()];
  retexture::EngineConfig config;
  config.texturePath = "t.png";
  config.regionSource = retexture::RegionSource::Color;
  const retexture::Status st = o.parse(config, text.substr(1));
  if (!st && st.message().find(o.name) == std::string::npos) std::abort();
  if (!st) return;
  const retexture::Status check = config.check();
  // The table's ranges are the engine's: an accepted value fails only on a rule between options
  // (lk-window is odd; canny-high >= canny-low; coarse >= fine spring spacing; a set light faces
  // the surface).
  static const std::set<std::string> crossRules = {
      "lk-window",           "canny-low", "canny-high", "spring-coarse-spacing",
      "spring-fine-spacing", "light-x",   "light-y",    "light-z"};
  if (!check && !crossRules.count(o.name)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzzRegion(text);
  fuzzOption(text);
  return 0;
}
