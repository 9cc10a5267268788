// SPDX-License-Identifier: GPL-3.0-or-later
// Translation between GStreamer and the engine: video frames to FrameView, FrameStats to messages.
#pragma once

#include <gst/video/video.h>

#include "retexture/frame_stats.hpp"
#include "retexture/frame_view.hpp"

namespace retexture_gst {

// Wraps a mapped frame (no copy). False for a format the engine does not take.
bool toFrameView(GstVideoFrame* frame, retexture::FrameView* view);

// The "retexture-stats" element-message structure: every FrameStats field.
GstStructure* statsStructure(const retexture::FrameStats& stats);

const char* toString(retexture::FrameEvent event);

}  // namespace retexture_gst
