// SPDX-License-Identifier: GPL-3.0-or-later
// EngineOptions: the bench's --engine-opt key=value pairs applied to an EngineConfig.
#pragma once

#include <string>
#include <vector>

#include "retexture/engine_config.hpp"
#include "retexture/status.hpp"

namespace retexture::bench {

class EngineOptions {
 public:
  // Parses and checks every pair (unknown keys and bad values are errors).
  Status add(const std::string& keyValue);
  // Applies the pairs in order.
  void apply(EngineConfig& c) const;
  // "default", or the pairs joined with ',' (for table rows).
  std::string label() const;
  // The keys it knows, for the usage text.
  static std::string keys();

 private:
  static Status set(EngineConfig& c, const std::string& key, const std::string& value);
  std::vector<std::pair<std::string, std::string>> pairs_;
};

}  // namespace retexture::bench
