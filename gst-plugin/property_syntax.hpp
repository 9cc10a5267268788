// SPDX-License-Identifier: GPL-3.0-or-later
// Parsers for the element's string properties region-rect ("x,y,w,h") and region-color ("#RRGGBB").
#pragma once

#include <string>

#include "retexture/engine_config.hpp"

namespace retexture_gst {

// On failure return false and set *error to a message that names the bad value.
bool parseRegionRect(const std::string& text, retexture::RectI* rect, std::string* error);
bool parseRegionColor(const std::string& text, retexture::ColorRgb* color, std::string* error);

}  // namespace retexture_gst
