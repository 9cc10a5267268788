// SPDX-License-Identifier: GPL-3.0-or-later
// Parsers for region-rect and region-color; strict, so that a typo is reported instead of guessed.
#include <cctype>
#include <cerrno>
#include <cstdlib>

#include "retexture/engine_options.hpp"

namespace retexture {
namespace {

// One base-10 integer, optional surrounding spaces; advances *p past it.
bool readInt(const char** p, long* out) {
  while (std::isspace(static_cast<unsigned char>(**p))) ++*p;
  if (!std::isdigit(static_cast<unsigned char>(**p)) && **p != '-' && **p != '+') return false;
  char* end = nullptr;
  errno = 0;
  *out = std::strtol(*p, &end, 10);
  if (end == *p || errno == ERANGE || *out > 1000000 || *out < -1000000) return false;
  *p = end;
  while (std::isspace(static_cast<unsigned char>(**p))) ++*p;
  return true;
}

}  // namespace

Status parseRegionRect(const std::string& text, RectI& rect) {
  const char* p = text.c_str();
  long v[4] = {0, 0, 0, 0};
  bool ok = true;
  for (int i = 0; i < 4 && ok; ++i) {
    ok = readInt(&p, &v[i]);
    if (ok && i < 3) ok = *p++ == ',';
  }
  ok = ok && p == text.c_str() + text.size() && v[0] >= 0 && v[1] >= 0 && v[2] > 0 && v[3] > 0;
  if (!ok)
    return Status::error("region-rect \"" + text +
                         "\" is not valid: expected x,y,w,h in pixels with x, y >= 0 and w, h > 0 "
                         "(e.g. 200,120,240,240)");
  rect = RectI{static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]),
               static_cast<int>(v[3])};
  return Status::success();
}

Status parseRegionColor(const std::string& text, ColorRgb& color) {
  const size_t start = !text.empty() && text[0] == '#' ? 1 : 0;
  bool ok = text.size() == start + 6;
  for (size_t i = start; ok && i < text.size(); ++i)
    ok = std::isxdigit(static_cast<unsigned char>(text[i])) != 0;
  if (!ok)
    return Status::error("region-color \"" + text +
                         "\" is not valid: expected #RRGGBB (e.g. #2060c0)");
  const unsigned long rgb = std::strtoul(text.c_str() + start, nullptr, 16);
  color = ColorRgb{static_cast<uint8_t>(rgb >> 16), static_cast<uint8_t>(rgb >> 8),
                   static_cast<uint8_t>(rgb)};
  return Status::success();
}

}  // namespace retexture
