// SPDX-License-Identifier: GPL-3.0-or-later
// GstRetexture: the "retexture" GstVideoFilter type and its texture-wrap and tracker enums.
#pragma once

#include <gst/video/gstvideofilter.h>

G_BEGIN_DECLS

typedef enum {
  GST_RETEXTURE_WRAP_REPEAT,
  GST_RETEXTURE_WRAP_MIRROR,
  GST_RETEXTURE_WRAP_CLAMP,
} GstRetextureWrap;

#define GST_TYPE_RETEXTURE_WRAP (gst_retexture_wrap_get_type())
GType gst_retexture_wrap_get_type(void);

// Values as retexture::TrackerKind.
typedef enum {
  GST_RETEXTURE_TRACKER_LK,
  GST_RETEXTURE_TRACKER_DENSE,
} GstRetextureTracker;

#define GST_TYPE_RETEXTURE_TRACKER (gst_retexture_tracker_get_type())
GType gst_retexture_tracker_get_type(void);

#define GST_TYPE_RETEXTURE (gst_retexture_get_type())
G_DECLARE_FINAL_TYPE(GstRetexture, gst_retexture, GST, RETEXTURE, GstVideoFilter)

GST_ELEMENT_REGISTER_DECLARE(retexture);

G_END_DECLS
