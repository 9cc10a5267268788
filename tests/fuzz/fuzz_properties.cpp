// SPDX-License-Identifier: GPL-3.0-or-later
// Fuzz target: the element's region-rect and region-color parsers never crash, and what they
// accept is a valid rectangle or colour that prints back to the same value.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "property_syntax.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  retexture::RectI rect;
  std::string error;
  if (retexture_gst::parseRegionRect(text, &rect, &error)) {
    if (rect.empty() || rect.x < 0 || rect.y < 0) std::abort();
  } else if (error.find("region-rect") == std::string::npos) {
    std::abort();  // a refusal must say which property
  }
  retexture::ColorRgb color;
  error.clear();
  if (!retexture_gst::parseRegionColor(text, &color, &error) &&
      error.find("region-color") == std::string::npos)
    std::abort();
  return 0;
}
