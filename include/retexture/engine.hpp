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

  // Retextures the frame in place. Never throws. With latencyFrames() == 1 the frame's pixels
  // are replaced by the previous frame's result (stats.outputFrame says which; -1 on the first
  // frame or after a size change, whose pixels are left as they came and should not be shown).
  FrameStats process(FrameView& frame);

  // key-frame-mode=async: the key frame is still being initialised aside, so process() would
  // return the frame untouched. A client may then skip process() (e.g. GstBaseTransform
  // passthrough, with the buffer mapped for reading only) and call passFrame() instead, which
  // counts the frame and reads it (its luma is copied: once the key frame is built, the newest
  // such frame is registered to it aside too). Once this is false, process() takes the key
  // frame into use on the newest frame.
  bool initialising() const;
  void passFrame(const FrameView& frame);

  // Frames between a frame's input and its result: 1 with mapping=spring, spring-per-frame and
  // temporal-smoothing > 0 (the smoothing needs the next frame), else 0.
  int latencyFrames() const;
  // The held frame's result into `frame` (same size and format as the stream) at the end of the
  // stream or before a flush or seek; stats.outputFrame = -1 and nothing written if none is held.
  FrameStats flush(FrameView& frame);

 private:
  std::unique_ptr<EngineImpl> impl_;
};

// Still-image retexturing from the same stages: the image is the key frame.
// The image is modified in place.
Status retextureImage(const EngineConfig& config, FrameView& image, FrameStats* stats = nullptr);

}  // namespace retexture
