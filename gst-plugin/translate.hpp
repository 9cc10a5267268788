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

// The "retexture-key-frame" element message, posted when a key frame starts aside
// (key-frame-started) and when one takes effect (initialised, rekeyed, or tracking-lost after an
// aside one): the frame, the mode, and the frames that passed through untouched meanwhile.
GstStructure* keyFrameStructure(const retexture::FrameStats& stats, bool async);

const char* toString(retexture::FrameEvent event);

}  // namespace retexture_gst
