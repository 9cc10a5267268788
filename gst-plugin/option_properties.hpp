// SPDX-License-Identifier: GPL-3.0-or-later
// The engine's option table as GObject properties: param specs, and GValue <-> EngineConfig.
#pragma once

#include <glib-object.h>

#include "retexture/engine_options.hpp"

namespace retexture_gst {

// Installs a property for every option of the table; the option at index i gets id firstId + i.
void installOptionProperties(GObjectClass* klass, guint firstId, GParamFlags flags);

// The option behind property `id`, or null when the id is not one of the table's.
const retexture::EngineOption* optionForProperty(guint id, guint firstId);

// The option's value from a GValue of its param spec's type, and back.
void setOption(const retexture::EngineOption& option, retexture::EngineConfig& config,
               const GValue* value);
void getOption(const retexture::EngineOption& option, const retexture::EngineConfig& config,
               GValue* value);

}  // namespace retexture_gst
