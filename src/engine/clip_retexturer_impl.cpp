// SPDX-License-Identifier: GPL-3.0-or-later
// ClipRetexturerImpl: each key frame forward to the end and back to the start, smoothing, and
// the render pass that merges the propagations.
#include "engine/clip_retexturer_impl.hpp"

#include <new>
#include <opencv2/core.hpp>
#include <string>

#include "engine/propagation_merger.hpp"
#include "engine/trajectory_store.hpp"
#include "engine/uv_aligner.hpp"
#include "render/debug_overlay.hpp"

namespace retexture {
namespace {

// The smoother's lambda per unit of ClipConfig::trajectorySmoothing (see TrajectorySmoother).
// Measured on cloth-plain (90 frames, jitter above the perfect tracker's): lambda 1: 0.077 px,
// 10: 0.058, 100: 0.064 with 0.1 px more drift at the clip's end; the live engine 0.141.
constexpr double kLambdaPerWeight = 100.0;

// The engine sees the key frame first in each pass, so it initialises on the first frame.
EngineConfig passConfig(const EngineConfig& config) {
  EngineConfig c = config;
  c.keyFrame = 0;
  c.debugOverlay = false;               // ClipOutput gets its own overlay frame
  c.keyFrameMode = KeyFrameMode::Sync;  // offline: the key frame's own output, every run alike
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
  std::vector<std::pair<uint64_t, EngineConfig>> keys{{config_.engine.keyFrame, config_.engine}};
  for (const ExtraKey& k : config_.extraKeys) {
    EngineConfig c = config_.engine;
    c.regionSource = RegionSource::Mask;
    c.regionMaskPath = k.maskPath;
    keys.emplace_back(k.frame, c);
  }
  for (const auto& key : keys) {
    Propagation p;
    p.keyFrame = key.first;
    p.engine = std::make_unique<EngineImpl>(passConfig(key.second));
    p.engine->setTrackOnly(true);
    if (!p.engine->error().ok()) {
      error_ = propagations_.empty()
                   ? p.engine->error()
                   : Status::error("extra key frame " + std::to_string(p.keyFrame) + ": " +
                                       p.engine->error().message(),
                                   p.engine->error().code());
      return;
    }
    propagations_.push_back(std::move(p));
  }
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
  stats_.clear();
  const uint64_t n = frames.count();
  if (n == 0) return Status::error("the clip has no frames", StatusCode::Empty);
  for (size_t i = 0; i < propagations_.size(); ++i) {
    const uint64_t key = propagations_[i].keyFrame;
    if (key >= n)
      return Status::error(std::string(i ? "extra key frame " : "key frame ") +
                           std::to_string(key) + " is beyond the clip (" + std::to_string(n) +
                           " frames, 0 to " + std::to_string(n - 1) + ")");
  }
  stats_.assign(n, FrameStats());
  for (uint64_t i = 0; i < n; ++i) stats_[i].frameIndex = i;
  weights_.clear();
  for (size_t i = 0; i < propagations_.size(); ++i) {
    Propagation& p = propagations_[i];
    p.states.assign(n, MeshFrame());
    if (i > 0) {
      Status st = align(i, frames);
      if (!st) return st;
    }
    Status st = propagate(p, frames, progress);
    if (!st) return st;
    weights_.push_back(PropagationMerger::temporalWeights(p.states, config_.seamFrames));
  }
  return renderPass(frames, out, progress);
}

Status ClipRetexturerImpl::propagate(Propagation& p, ClipFrames& frames,
                                     const ClipProgressFn& progress) {
  Status st =
      trackPass(p, frames, ClipPass::Forward, static_cast<int64_t>(frames.count()), 1, progress);
  if (!st) return st;
  // The same engine re-initialises on the key frame (deterministic: the same mesh, UV map and
  // tracker state), then tracks towards the start.
  st = trackPass(p, frames, ClipPass::Backward, -1, -1, progress);
  if (!st) return st;
  smoothTrajectories(p);
  return Status::success();
}

Status ClipRetexturerImpl::trackPass(Propagation& p, ClipFrames& frames, ClipPass pass, int64_t end,
                                     int step, const ClipProgressFn& progress) {
  const bool backward = step < 0;
  const uint64_t first = p.keyFrame;
  // The backward pass sees the key frame again but keeps the forward pass's record of it.
  const uint64_t total = backward ? first : static_cast<uint64_t>(end) - first;
  const bool primary = &p == &propagations_.front();
  uint64_t done = 0;
  p.engine->reinit();  // each pass starts from the key frame
  for (int64_t i = static_cast<int64_t>(first); i != end; i += step) {
    FrameView view;
    Status st = frames.frame(static_cast<uint64_t>(i), view);
    if (!st) return st;
    const FrameStats stats = p.engine->process(view);
    if (static_cast<uint64_t>(i) == first) {
      st = keyFrameStatus(stats, first);
      if (!st) return st;
      (backward ? p.backwardGeneration : p.forwardGeneration) = p.engine->generation();
      if (backward) continue;
    }
    // Per frame, the stats of the first propagation that tracked it.
    FrameStats& kept = stats_[static_cast<size_t>(i)];
    if (primary || (kept.state != EngineState::Tracking && stats.state == EngineState::Tracking)) {
      kept = stats;
      kept.frameIndex = static_cast<uint64_t>(i);
    }
    p.engine->capture(p.states[static_cast<size_t>(i)]);
    if (!report(progress, pass, ++done, total)) return cancelled(pass);
  }
  return Status::success();
}

Status ClipRetexturerImpl::align(size_t index, ClipFrames& frames) {
  Propagation& p = propagations_[index];
  const size_t key = static_cast<size_t>(p.keyFrame);
  p.engine->setUvTransform(cv::Matx23d(1, 0, 0, 0, 1, 0));
  p.engine->reinit();
  FrameView view;
  Status st = frames.frame(p.keyFrame, view);
  if (!st) return st;
  st = keyFrameStatus(p.engine->process(view), p.keyFrame);
  if (!st) return st;
  MeshFrame own;
  p.engine->capture(own);
  // The first earlier propagation that shows the surface at this key frame.
  for (size_t e = 0; e < index; ++e) {
    const MeshFrame& earlier = propagations_[e].states[key];
    if (!earlier.tracked) continue;
    UvMap seen, cut;
    propagations_[e].engine->warpState(earlier, cv::Size(view.width, view.height), seen);
    cut = seen;
    cut.coverage = seen.coverage.clone();
    EngineImpl::applyCut(earlier, cut);
    cv::Matx23d transform;
    if (UvAligner::fit(seen, earlier.coverage.empty() ? UvMap() : cut, *own.keyMap, transform)) {
      p.engine->setUvTransform(transform);
      break;
    }
  }
  return Status::success();
}

void ClipRetexturerImpl::smoothTrajectories(Propagation& p) {
  if (config_.trajectorySmoothing <= 0.0) return;
  const MeshFrame& keyState = p.states[p.keyFrame];
  if (!keyState.tracked) return;
  // The backward pass's key mesh is the forward pass's: its nodes continue the same trajectories.
  GenerationJoin join;
  join.from = p.backwardGeneration;
  join.to = p.forwardGeneration;
  join.ids.insert(keyState.topology->ids.begin(), keyState.topology->ids.end());
  TrajectoryStore store;
  store.build(p.states, {join});
  std::vector<uint8_t> pinned(p.states.size(), 0);
  pinned[p.keyFrame] = 1;
  store.smooth(TrajectorySmoother(kLambdaPerWeight * config_.trajectorySmoothing), pinned,
               p.states);
}

Status ClipRetexturerImpl::keyFrameStatus(const FrameStats& stats, uint64_t key) const {
  if (stats.event == FrameEvent::Initialised) return Status::success();
  const bool extra = key != config_.engine.keyFrame;
  const std::string at =
      std::string(extra ? "at extra key frame " : "at key frame ") + std::to_string(key) + ": ";
  if (stats.event == FrameEvent::EmptyRegion)
    return Status::error(at + (stats.message.empty() ? "the region is empty" : stats.message),
                         StatusCode::Empty);
  return Status::error(at +
                       (stats.message.empty() ? "the key frame was not set up" : stats.message));
}

void ClipRetexturerImpl::renderFrame(uint64_t index, FrameView& frame, FrameStats& stats) {
  EngineImpl& compositor = *propagations_.front().engine;
  std::vector<PropagationView> views;
  seen_.resize(propagations_.size());
  for (size_t p = 0; p < propagations_.size(); ++p) {
    const MeshFrame& s = propagations_[p].states[index];
    if (s.tracked && weights_[p][index] > 0.0) views.push_back({&seen_[p], &s, weights_[p][index]});
  }
  if (views.size() <= 1) {
    if (views.size() == 1) compositor.renderState(frame, *views[0].state, stats);
    return;
  }
  const cv::Size size(frame.width, frame.height);
  for (size_t p = 0, v = 0; p < propagations_.size(); ++p)
    if (v < views.size() && views[v].seen == &seen_[p]) {
      propagations_[p].engine->warpState(*views[v].state, size, seen_[p]);
      propagations_[p].engine->matteState(frame, *views[v].state, seen_[p]);
      if (seen_[p].empty())
        views.erase(views.begin() + static_cast<long>(v));
      else
        ++v;
    }
  if (views.empty()) return;
  PropagationMerger::merge(views, size, merged_);
  compositor.compositeMap(frame, merged_, stats);
}

Status ClipRetexturerImpl::renderPass(ClipFrames& frames, ClipOutput& out,
                                      const ClipProgressFn& progress) {
  const uint64_t n = stats_.size();
  for (uint64_t i = 0; i < n; ++i) {
    FrameView view;
    Status st = frames.frame(i, view);
    if (!st) return st;
    if (!view.valid()) return Status::error("frame " + std::to_string(i) + " is not a valid frame");
    output_.assign(view);
    renderFrame(i, output_.view(), stats_[i]);
    const FrameView* overlay = nullptr;
    if (config_.overlay) {
      overlay_.assign(output_.view());
      for (const Propagation& p : propagations_) {
        const MeshFrame& s = p.states[i];
        if (s.tracked)
          DebugOverlay::draw(overlay_.view(), s.positions,
                             s.drawn.empty() ? s.topology->triangles : s.drawn, s.stable,
                             s.topology->onBoundary);
      }
      overlay = &overlay_.view();
    }
    st = out.write(i, output_.view(), overlay);
    if (!st) return st;
    if (!report(progress, ClipPass::Render, i + 1, n)) return cancelled(ClipPass::Render);
  }
  return Status::success();
}

}  // namespace retexture
