// SPDX-License-Identifier: GPL-3.0-or-later
// RetextureState: the element's C++ state, kept out of the GObject instance struct.
#pragma once

#include <gst/video/video.h>

#include <cstdint>
#include <memory>
#include <string>

#include "retexture/engine.hpp"

struct RetextureState {
  // Written by set_property and the "reinit" signal, read by the streaming thread: GST_OBJECT_LOCK.
  retexture::EngineConfig config;  // pending; the engine sees it at the next frame
  std::string rectText;            // region-rect / region-color as the user wrote them
  std::string colorText;
  std::string regionError;  // the active region property did not parse; fails start / next frame
  bool dirty = false;       // config changed since the engine last saw it
  bool reinitRequested = false;
  unsigned statsInterval = 0;

  // Streaming thread (and start/stop) only.
  std::unique_ptr<retexture::Engine> engine;
  bool haveInfo = false;
  GstVideoFormat format = GST_VIDEO_FORMAT_UNKNOWN;
  int width = 0;
  int height = 0;
  bool warnedEmpty = false;  // warnings are posted once, until reinit or a new config
  bool warnedError = false;
  std::string lastWarning;
  uint64_t framesSinceStats = 0;
};
