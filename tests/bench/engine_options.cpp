// SPDX-License-Identifier: GPL-3.0-or-later
// EngineOptions: one table from option key to EngineConfig field.
#include "engine_options.hpp"

#include <cstdlib>
#include <functional>
#include <map>

namespace retexture::bench {

namespace {
bool toBool(const std::string& v, bool& out) {
  if (v == "true" || v == "1" || v == "on") {
    out = true;
    return true;
  }
  if (v == "false" || v == "0" || v == "off") {
    out = false;
    return true;
  }
  return false;
}

bool toInt(const std::string& v, int& out) {
  char* end = nullptr;
  const long x = std::strtol(v.c_str(), &end, 10);
  return !v.empty() && *end == 0 ? (out = int(x), true) : false;
}

bool toDouble(const std::string& v, double& out) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  return !v.empty() && *end == 0 ? (out = x, true) : false;
}

using Setter = std::function<bool(EngineConfig&, const std::string&)>;

// The one place to add a key.
const std::map<std::string, Setter>& setters() {
  static const std::map<std::string, Setter> table = {
      {"visibility", [](EngineConfig& c, const std::string& v) { return toBool(v, c.visibility); }},
      {"tracker",
       [](EngineConfig& c, const std::string& v) {
         if (v != "lk" && v != "dense") return false;
         c.tracker = v == "dense" ? TrackerKind::Dense : TrackerKind::Lk;
         return true;
       }},
      {"visibility-reuse",
       [](EngineConfig& c, const std::string& v) { return toBool(v, c.visibilityReuse); }},
      {"stabilize", [](EngineConfig& c, const std::string& v) { return toBool(v, c.stabilize); }},
      {"anchor", [](EngineConfig& c, const std::string& v) { return toBool(v, c.anchorToKey); }},
      {"anchor-interval",
       [](EngineConfig& c, const std::string& v) { return toInt(v, c.anchorInterval); }},
      {"anchor-level",
       [](EngineConfig& c, const std::string& v) { return toInt(v, c.anchorLevel); }},
      {"mesh-spacing",
       [](EngineConfig& c, const std::string& v) { return toInt(v, c.meshSpacing); }},
      {"lk-window", [](EngineConfig& c, const std::string& v) { return toInt(v, c.lkWindow); }},
      {"lk-levels", [](EngineConfig& c, const std::string& v) { return toInt(v, c.lkLevels); }},
      {"high-pass",
       [](EngineConfig& c, const std::string& v) { return toDouble(v, c.trackHighPass); }},
      {"stiffness", [](EngineConfig& c, const std::string& v) { return toDouble(v, c.stiffness); }},
      {"min-tracked",
       [](EngineConfig& c, const std::string& v) { return toDouble(v, c.minTrackedFraction); }},
      {"max-motion",
       [](EngineConfig& c, const std::string& v) { return toDouble(v, c.maxNodeMotion); }},
  };
  return table;
}
}  // namespace

Status EngineOptions::set(EngineConfig& c, const std::string& key, const std::string& value) {
  const auto it = setters().find(key);
  if (it == setters().end()) return Status::error("unknown --engine-opt key '" + key + "'");
  // Ranges are the engine's to check: it says so when the bench constructs it.
  if (!it->second(c, value)) return Status::error("bad value '" + value + "' for " + key);
  return Status::success();
}

Status EngineOptions::add(const std::string& keyValue) {
  const size_t eq = keyValue.find('=');
  if (eq == std::string::npos) return Status::error("--engine-opt needs key=value");
  const std::string key = keyValue.substr(0, eq), value = keyValue.substr(eq + 1);
  EngineConfig probe;
  apply(probe);
  if (Status st = set(probe, key, value); !st) return st;
  pairs_.emplace_back(key, value);
  return Status::success();
}

void EngineOptions::apply(EngineConfig& c) const {
  for (const auto& [key, value] : pairs_) set(c, key, value);
}

std::string EngineOptions::label() const {
  if (pairs_.empty()) return "default";
  std::string s;
  for (const auto& [key, value] : pairs_) s += (s.empty() ? "" : ",") + key + "=" + value;
  return s;
}

std::string EngineOptions::keys() {
  std::string s;
  for (const auto& [key, setter] : setters()) s += (s.empty() ? "" : ", ") + key;
  return s;
}

}  // namespace retexture::bench
