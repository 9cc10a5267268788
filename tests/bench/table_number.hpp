// SPDX-License-Identifier: GPL-3.0-or-later
// tableNumber: a table cell for a measured value, "-" where it was not measured (negative).
#pragma once

#include <cstdio>
#include <string>

namespace retexture::bench {

inline std::string tableNumber(double v, const char* fmt = "%.2f") {
  if (v < 0) return "-";
  char b[32];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

}  // namespace retexture::bench
