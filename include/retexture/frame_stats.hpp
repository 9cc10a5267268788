// SPDX-License-Identifier: GPL-3.0-or-later
// FrameStats: what the engine did with one frame, for logging, bus messages and benchmarks.
#pragma once

#include <cstdint>
#include <string>

namespace retexture {

enum class EngineState {
  WaitingForKeyFrame,  // before key-frame, frames pass through
  Tracking,            // retexturing every frame
  Lost,                // tracking failed; frames pass through while the region is re-acquired
  Idle,                // the region was empty or an error occurred; passthrough until reinit
};

const char* toString(EngineState state);

enum class FrameEvent {
  None,
  Initialised,   // this frame became the key frame
  EmptyRegion,   // the region source found nothing (warning); Idle until reinit
  TrackingLost,  // entered Lost on this frame
  Reacquired,    // left Lost on this frame; the dense tracker keeps the key frame and its texture
  Rekeyed,       // left Lost by taking a new key frame: the texture starts again at a new place
  Error,         // a failure; message says what
  // This frame is the key frame, initialised aside (key-frame-mode=async): it and the frames
  // after it pass through untouched (FrameStats::initialising) until Initialised or Rekeyed.
  KeyFrameStarted,
};

struct StageTimes {
  int64_t init = 0;        // key-frame initialisation: region + mesh + Poisson
  int64_t synthesis = 0;   // key frame, within init: the texture synthesized from a swatch
  int64_t pyramid = 0;     // luma + pyramid
  int64_t track = 0;       // LK + forward-backward
  int64_t stabilize = 0;   // unstable-node detection and repair
  int64_t anchor = 0;      // re-alignment of the nodes to the key frame's appearance
  int64_t recover = 0;     // while Lost: registration of the frame to the key frame
  int64_t visibility = 0;  // trimap + graph cut + mesh update + occluder mask
  int64_t warp = 0;        // UV transfer from the key frame
  int64_t matte = 0;       // within warp: the outline matte (drawn without a visibility cut)
  int64_t composite = 0;   // texture sampling + YCbCr compositing
  int64_t mapping = 0;     // key frame: the texture coordinates (Poisson, or normals + spring)
  int64_t spring = 0;      // per-frame spring mode: normals + solve + smoothing + new key map
  // key-frame-mode=async, on the frame the key frame took effect: the initialisation's time on
  // its own thread (not in total; init is then the streaming thread's share, the swap).
  int64_t initAside = 0;
  int64_t total = 0;
};

struct FrameStats {
  EngineState state = EngineState::WaitingForKeyFrame;
  FrameEvent event = FrameEvent::None;
  std::string message;  // for Error and EmptyRegion
  std::string warning;  // non-fatal, e.g. a mask scaled to the frame size
  uint64_t frameIndex = 0;
  bool modified = false;  // the frame's pixels were changed
  // The frame whose result the pixels now hold: frameIndex, or with one frame of latency
  // (Engine::latencyFrames()) the previous frame, -1 when there was none to give.
  int64_t outputFrame = -1;
  // key-frame-mode=async: a key frame is being initialised aside and this frame passed through
  // untouched.
  bool initialising = false;
  // On the frame an aside key frame took effect (Initialised, Rekeyed, or TrackingLost if the
  // newest frame could not be registered to it): the frames that passed through untouched from
  // the key frame on, the key frame included.
  int passedThrough = 0;

  int nodes = 0;
  int trackedNodes = 0;  // LK succeeded and passed the forward-backward check
  int unstable = 0;
  int unstableMatch = 0;
  int unstableOrientation = 0;
  int unstableMotion = 0;
  int repaired = 0;
  // Triangles of the mesh, drawn or hidden, whose signed area is not positive (should stay 0).
  int flippedTriangles = 0;

  int bandPixels = 0;
  int nodesAdded = 0;
  int nodesRemoved = 0;
  int64_t cutUs = 0;
  // Visibility: nodes kept but drawn nowhere (out of view, behind the outline), pixels inside
  // the tracked outline left untouched because something is in front, and the outline's local
  // colour windows with how well each tells region from background (0 = not at all, 1 = fully;
  // where it is low the outline follows the tracked shape instead).
  int hiddenNodes = 0;
  int occluderPixels = 0;
  int outlineWindows = 0;
  float separabilityMin = 0.f;
  float separabilityMean = 0.f;

  StageTimes us;  // microseconds per stage
};

}  // namespace retexture
