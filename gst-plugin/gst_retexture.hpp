// SPDX-License-Identifier: GPL-3.0-or-later
// GstRetexture: the "retexture" GstVideoFilter type.
#pragma once

#include <gst/video/gstvideofilter.h>

G_BEGIN_DECLS

#define GST_TYPE_RETEXTURE (gst_retexture_get_type())
G_DECLARE_FINAL_TYPE(GstRetexture, gst_retexture, GST, RETEXTURE, GstVideoFilter)

GST_ELEMENT_REGISTER_DECLARE(retexture);

G_END_DECLS
