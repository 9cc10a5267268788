// SPDX-License-Identifier: GPL-3.0-or-later
// ClipRetexturer: offline retexturing of a recorded clip, both directions from the key frame.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "retexture/engine_config.hpp"
#include "retexture/frame_stats.hpp"
#include "retexture/frame_view.hpp"
#include "retexture/status.hpp"

namespace retexture {

// Random access to a clip's decoded frames, owned by the caller (memory or a disk cache).
class ClipFrames {
 public:
  virtual ~ClipFrames() = default;
  virtual uint64_t count() const = 0;
  // A read-only view of frame `index`, valid until the next call of frame().
  virtual Status frame(uint64_t index, FrameView& view) = 0;
};

// Where the retextured frames go, in order 0..count-1 (the render pass).
class ClipOutput {
 public:
  virtual ~ClipOutput() = default;
  // `overlay` is the frame with the mesh drawn when ClipConfig::overlay, else nullptr.
  virtual Status write(uint64_t index, const FrameView& retextured, const FrameView* overlay) = 0;
};

// Surface that the first key frame does not see: its own key frame and region mask.
struct ExtraKey {
  uint64_t frame = 0;
  std::string maskPath;
};

struct ClipConfig {
  EngineConfig engine;  // texture, region at engine.keyFrame, look and tracking options
  std::vector<ExtraKey> extraKeys;
  double trajectorySmoothing = 0.1;  // look-ahead smoothing weight (RotoTexture w); 0 = off
  int seamFrames = 4;                // frames over which two propagations are blended
  bool overlay = false;              // also render the mesh overlay for ClipOutput
  Status check() const;              // explains the first bad value (e.g. extra key == key frame)
};

enum class ClipPass { Forward, Backward, Render };
const char* toString(ClipPass pass);

// With extra key frames each key frame has its own Forward and Backward pass (the key frame's
// first, then the extra ones in the order given), each counted from 0; one Render pass ends.
struct ClipProgress {
  ClipPass pass = ClipPass::Forward;
  uint64_t done = 0;   // frames done in this pass
  uint64_t total = 0;  // frames in this pass
};
using ClipProgressFn = std::function<bool(const ClipProgress&)>;  // false cancels the run

class ClipRetexturerImpl;

class ClipRetexturer {
 public:
  explicit ClipRetexturer(
      const ClipConfig& config);  // invalid (valid() false, error()) on a bad config
  ~ClipRetexturer();
  ClipRetexturer(const ClipRetexturer&) = delete;
  ClipRetexturer& operator=(const ClipRetexturer&) = delete;
  bool valid() const;
  const Status& error() const;
  // Tracks forward from the key frame, then backward, smooths, then renders every frame in order
  // into `out`. A key frame beyond the clip, a mask of the wrong size, etc.: an error Status
  // whose message a user can act on. Never throws. A cancelled run (progress returned false)
  // returns an error whose message starts with "cancelled".
  Status run(ClipFrames& frames, ClipOutput& out, const ClipProgressFn& progress = {});
  const std::vector<FrameStats>& stats() const;  // per frame of the last run

 private:
  std::unique_ptr<ClipRetexturerImpl> impl_;
};

}  // namespace retexture
