// SPDX-License-Identifier: GPL-3.0-or-later
// Plugin entry point: registers the retexture element.
#include "gst_retexture.hpp"

static gboolean plugin_init(GstPlugin* plugin) {
  return GST_ELEMENT_REGISTER(retexture, plugin);
}

GST_PLUGIN_DEFINE(GST_VERSION_MAJOR, GST_VERSION_MINOR, retexture,
                  "Live video retexturing: replaces the texture of a moving surface", plugin_init,
                  VERSION, GST_LICENSE, GST_PACKAGE_NAME, GST_PACKAGE_ORIGIN)
