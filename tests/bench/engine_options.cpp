// SPDX-License-Identifier: GPL-3.0-or-later
// EngineOptions: --engine-opt pairs, read through the engine's option table.
#include "engine_options.hpp"

#include "retexture/engine_options.hpp"

namespace retexture::bench {

// The engine's option table, so that the bench's keys are the element's property names.
Status EngineOptions::set(EngineConfig& c, const std::string& key, const std::string& value) {
  return setEngineOption(c, key, value);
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
  for (const EngineOption& o : engineOptions()) s += (s.empty() ? "" : ", ") + std::string(o.name);
  return s;
}

}  // namespace retexture::bench
