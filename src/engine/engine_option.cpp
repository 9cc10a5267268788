// SPDX-License-Identifier: GPL-3.0-or-later
// EngineOption: one option's text form, parsing and range check.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "retexture/engine_options.hpp"

namespace retexture {
namespace {

std::string number(double v, bool integer) {
  std::ostringstream os;
  if (integer)
    os << static_cast<long long>(v);
  else
    os << v;
  return os.str();
}

bool parseBool(const std::string& t, double& v) {
  if (t == "true" || t == "1" || t == "on" || t == "yes") return v = 1.0, true;
  if (t == "false" || t == "0" || t == "off" || t == "no") return v = 0.0, true;
  return false;
}

bool parseNumber(const std::string& t, bool integer, double& v) {
  if (t.empty()) return false;
  char* end = nullptr;
  errno = 0;
  if (integer) {
    const long long x = std::strtoll(t.c_str(), &end, 10);
    v = static_cast<double>(x);
  } else {
    v = std::strtod(t.c_str(), &end);
  }
  // The whole text, and nothing after it (an embedded NUL would otherwise end it early).
  return errno != ERANGE && end == t.c_str() + t.size() && std::isfinite(v);
}

}  // namespace

std::string EngineOption::format(const EngineConfig& config) const {
  const double v = get(config);
  switch (kind) {
    case OptionKind::Bool:
      return v != 0.0 ? "true" : "false";
    case OptionKind::Choice: {
      const auto i = static_cast<size_t>(v);
      return i < choices.size() ? choices[i].nick : "unknown";
    }
    case OptionKind::Int:
    case OptionKind::Unsigned:
      return number(v, true);
    case OptionKind::Double:
      break;
  }
  return number(v, false);
}

// "guo or ratio"
std::string EngineOption::choiceList() const {
  std::string list;
  for (size_t i = 0; i < choices.size(); ++i)
    list += std::string(i == 0 ? "" : i + 1 == choices.size() ? " or " : ", ") + choices[i].nick;
  return list;
}

Status EngineOption::checkRange(double v) const {
  if (v >= min && v <= max) return Status::success();  // also refuses NaN
  if (kind == OptionKind::Choice)
    return Status::error(std::string(name) + " must be " + choiceList());
  const bool integer = kind != OptionKind::Double;
  return Status::error(std::string(name) + " is " + number(v, integer && std::isfinite(v)) +
                       "; it must be between " + number(min, integer) + " and " +
                       number(max, integer));
}

Status EngineOption::parse(EngineConfig& config, const std::string& text) const {
  double v = 0.0;
  bool ok = false;
  std::string expected;
  switch (kind) {
    case OptionKind::Bool:
      ok = parseBool(text, v);
      expected = "true or false";
      break;
    case OptionKind::Choice:
      for (size_t i = 0; i < choices.size() && !ok; ++i)
        if (text == choices[i].nick) ok = true, v = static_cast<double>(i);
      expected = choiceList();
      break;
    case OptionKind::Int:
    case OptionKind::Unsigned:
      ok = parseNumber(text, true, v);
      expected = "an integer";
      break;
    case OptionKind::Double:
      ok = parseNumber(text, false, v);
      expected = "a number";
      break;
  }
  if (!ok) return Status::error(std::string(name) + ": '" + text + "' is not " + expected);
  const Status range = checkRange(v);
  if (!range) return range;
  set(config, v);
  return Status::success();
}

const char* toString(OptionGroup group) {
  switch (group) {
    case OptionGroup::Region:
      return "region";
    case OptionGroup::Look:
      return "look";
    case OptionGroup::Mesh:
      return "mesh";
    case OptionGroup::Mapping:
      return "mapping";
    case OptionGroup::Tracking:
      return "tracking";
    case OptionGroup::Visibility:
      return "visibility";
    case OptionGroup::Debug:
      return "debug";
  }
  return "unknown";
}

}  // namespace retexture
