// SPDX-License-Identifier: GPL-3.0-or-later
// engineOptions(): the one table of EngineConfig's tunables, for the element, the tools and tests.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "retexture/engine_config.hpp"
#include "retexture/status.hpp"

namespace retexture {

enum class OptionKind {
  Bool,
  Int,       // signed
  Unsigned,  // never negative (the element's uint / uint64 properties)
  Double,
  Choice,  // one of `choices`; its number is the index, which is the engine enum's value
};

// What an option is about; tools show the groups as sections of their help.
enum class OptionGroup { Region, Look, Mesh, Mapping, Tracking, Visibility, Debug };

const char* toString(OptionGroup group);

struct OptionChoice {
  const char* nick;   // the value as written: "repeat"
  const char* blurb;  // what it does
};

// One tunable. Numbers of every kind travel as double (exact for the integer ranges here).
struct EngineOption {
  const char* name;   // kebab-case: the element's property name and the tools' --name
  const char* title;  // a few words: "Texture scale"
  const char* blurb;  // one sentence a user can act on
  OptionKind kind = OptionKind::Double;
  OptionGroup group = OptionGroup::Look;
  double min = 0.0, max = 0.0;  // inclusive; Choice: 0 and choices.size() - 1
  std::vector<OptionChoice> choices;
  // The value can change every frame without re-keying (a GstController may animate it).
  bool animatable = false;
  std::function<double(const EngineConfig&)> get;
  std::function<void(EngineConfig&, double)> set;

  // The value as text: true/false, an integer, a number, or the choice's nick.
  std::string format(const EngineConfig& config) const;
  // Parses text of this option's kind and range into `config`; the error names the option.
  Status parse(EngineConfig& config, const std::string& text) const;
  // The range error for `value`, or success.
  Status checkRange(double value) const;
  // The choices' nicks as a sentence: "guo or ratio".
  std::string choiceList() const;
};

// Every option, in the order tools list them.
const std::vector<EngineOption>& engineOptions();

// Null if there is no option of that name.
const EngineOption* findEngineOption(const std::string& name);

// findEngineOption(name)->parse(config, value), with an error for an unknown name.
Status setEngineOption(EngineConfig& config, const std::string& name, const std::string& value);

// The region-rect and region-color syntaxes, strict so that a typo is reported, not guessed:
// "x,y,w,h" in pixels with x, y >= 0 and w, h > 0; "#RRGGBB" (or "RRGGBB").
Status parseRegionRect(const std::string& text, RectI& rect);
Status parseRegionColor(const std::string& text, ColorRgb& color);

}  // namespace retexture
