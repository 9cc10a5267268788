// SPDX-License-Identifier: GPL-3.0-or-later
// Engine: the live retexturer. One key frame, then tracking and compositing frame by frame.
#pragma once

#include <memory>

#include "retexture/engine_config.hpp"
#include "retexture/frame_stats.hpp"
#include "retexture/frame_view.hpp"
#include "retexture/status.hpp"

namespace retexture {

class EngineImpl;

class Engine {
 public:
  // Validates the config and loads the texture (and mask file). On failure valid() is false
  // and error() says why; process() then passes frames through.
  explicit Engine(const EngineConfig& config);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  bool valid() const;
  const Status& error() const;
  const EngineConfig& config() const;

  // Applies a new config at the next frame. Values that only change the look (texture, its
  // placement, shading weight, wrap, overlay, thresholds) keep tracking: a new texture or
  // placement goes onto the tracked mesh. The region and mesh settings re-initialise at the next
  // frame.
  Status update(const EngineConfig& config);

  // Re-initialise at the next frame: it becomes the key frame.
  void reinit();

  // The stream jumped (a seek, a flush, a discontinuity): register the next frame to the key
  // frame, or re-key. Before the key frame it does nothing.
  void resync();

  // Retextures the frame in place. Never throws.
  FrameStats process(FrameView& frame);

 private:
  std::unique_ptr<EngineImpl> impl_;
};

// Still-image retexturing from the same stages: the image is the key frame.
// The image is modified in place.
Status retextureImage(const EngineConfig& config, FrameView& image, FrameStats* stats = nullptr);

}  // namespace retexture
