// SPDX-License-Identifier: GPL-3.0-or-later
// ClipRetexturerImpl: the key frame forward to the end, back to the start, then the render pass.
#include "engine/clip_retexturer_impl.hpp"

#include <new>
#include <opencv2/core.hpp>
#include <string>

#include "render/debug_overlay.hpp"

namespace retexture {
namespace {

// The engine sees the key frame first in each pass, so it initialises on the first frame.
EngineConfig passConfig(const EngineConfig& config) {
  EngineConfig c = config;
  c.keyFrame = 0;
  c.debugOverlay = false;  // ClipOutput gets its own overlay frame
  return c;
}

Status cancelled(ClipPass pass) {
  return Status::error(std::string("cancelled during the ") + toString(pass) + " pass");
}

bool report(const ClipProgressFn& progress, ClipPass pass, uint64_t done, uint64_t total) {
  if (!progress) return true;
  ClipProgress p;
  p.pass = pass;
  p.done = done;
  p.total = total;
  return progress(p);
}

}  // namespace

ClipRetexturerImpl::ClipRetexturerImpl(const ClipConfig& config) : config_(config) {
  error_ = config_.check();
  if (!error_) return;
  engine_ = std::make_unique<EngineImpl>(passConfig(config_.engine));
  error_ = engine_->error();
  engine_->setTrackOnly(true);
}

Status ClipRetexturerImpl::run(ClipFrames& frames, ClipOutput& out,
                               const ClipProgressFn& progress) {
  if (!error_) return error_;
  try {
    return runPasses(frames, out, progress);
  } catch (const cv::Exception& e) {
    return Status::error(std::string("OpenCV error: ") + e.what(), StatusCode::Internal);
  } catch (const std::bad_alloc&) {
    return Status::error("out of memory", StatusCode::Internal);
  } catch (const std::exception& e) {
    return Status::error(std::string("clip run failed: ") + e.what(), StatusCode::Internal);
  }
}

Status ClipRetexturerImpl::runPasses(ClipFrames& frames, ClipOutput& out,
                                     const ClipProgressFn& progress) {
  states_.clear();
  stats_.clear();
  const uint64_t n = frames.count();
  if (n == 0) return Status::error("the clip has no frames", StatusCode::Empty);
  const uint64_t key = config_.engine.keyFrame;
  if (key >= n)
    return Status::error("key frame " + std::to_string(key) + " is beyond the clip (" +
                         std::to_string(n) + " frames, 0 to " + std::to_string(n - 1) + ")");
  if (!config_.extraKeys.empty())
    return Status::error("extra key frames are not supported by this build yet");
  states_.assign(n, MeshFrame());
  stats_.assign(n, FrameStats());
  for (uint64_t i = 0; i < n; ++i) stats_[i].frameIndex = i;

  engine_->setTrackOnly(true);
  engine_->reinit();  // a second run starts from the key frame again
  Status st = trackPass(frames, ClipPass::Forward, key, static_cast<int64_t>(n), 1, progress);
  if (!st) return st;
  // The same engine re-initialises on the key frame (deterministic: the same mesh, UV map and
  // tracker state), then tracks towards the start.
  engine_->reinit();
  st = trackPass(frames, ClipPass::Backward, key, -1, -1, progress);
  if (!st) return st;
  return renderPass(frames, out, progress);
}

Status ClipRetexturerImpl::trackPass(ClipFrames& frames, ClipPass pass, uint64_t first, int64_t end,
                                     int step, const ClipProgressFn& progress) {
  const bool backward = step < 0;
  // The backward pass sees the key frame again but keeps the forward pass's record of it.
  const uint64_t total = backward ? first : static_cast<uint64_t>(end) - first;
  uint64_t done = 0;
  for (int64_t i = static_cast<int64_t>(first); i != end; i += step) {
    FrameView view;
    Status st = frames.frame(static_cast<uint64_t>(i), view);
    if (!st) return st;
    const FrameStats stats = engine_->process(view);
    if (static_cast<uint64_t>(i) == first) {
      st = keyFrameStatus(stats);
      if (!st) return st;
      if (backward) continue;
    }
    FrameStats& kept = stats_[static_cast<size_t>(i)];
    kept = stats;
    kept.frameIndex = static_cast<uint64_t>(i);
    engine_->capture(states_[static_cast<size_t>(i)]);
    if (!report(progress, pass, ++done, total)) return cancelled(pass);
  }
  return Status::success();
}

Status ClipRetexturerImpl::keyFrameStatus(const FrameStats& stats) const {
  if (stats.event == FrameEvent::Initialised) return Status::success();
  const std::string at = "at key frame " + std::to_string(config_.engine.keyFrame) + ": ";
  if (stats.event == FrameEvent::EmptyRegion)
    return Status::error(at + (stats.message.empty() ? "the region is empty" : stats.message),
                         StatusCode::Empty);
  return Status::error(at +
                       (stats.message.empty() ? "the key frame was not set up" : stats.message));
}

Status ClipRetexturerImpl::renderPass(ClipFrames& frames, ClipOutput& out,
                                      const ClipProgressFn& progress) {
  const uint64_t n = states_.size();
  for (uint64_t i = 0; i < n; ++i) {
    FrameView view;
    Status st = frames.frame(i, view);
    if (!st) return st;
    if (!view.valid()) return Status::error("frame " + std::to_string(i) + " is not a valid frame");
    output_.assign(view);
    const MeshFrame& state = states_[i];
    FrameStats& stats = stats_[i];
    engine_->renderState(output_.view(), state, stats);
    const FrameView* overlay = nullptr;
    if (config_.overlay) {
      overlay_.assign(output_.view());
      if (state.tracked)
        DebugOverlay::draw(overlay_.view(), state.positions, state.topology->triangles,
                           state.stable, state.topology->onBoundary);
      overlay = &overlay_.view();
    }
    st = out.write(i, output_.view(), overlay);
    if (!st) return st;
    if (!report(progress, ClipPass::Render, i + 1, n)) return cancelled(ClipPass::Render);
  }
  return Status::success();
}

}  // namespace retexture
