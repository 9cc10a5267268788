// SPDX-License-Identifier: GPL-3.0-or-later
// EngineImpl: the per-frame orchestration and the WaitingForKeyFrame -> Tracking -> Lost machine.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "engine/frame_hold.hpp"
#include "engine/key_frame.hpp"
#include "engine/key_frame_job.hpp"
#include "engine/mesh_frame.hpp"
#include "engine/processing_scale.hpp"
#include "mapping/spring_frame_solver.hpp"
#include "mapping/spring_mapper.hpp"
#include "mapping/uv_map.hpp"
#include "mesh/mesh.hpp"
#include "render/compositor.hpp"
#include "render/outline_matte.hpp"
#include "render/texture.hpp"
#include "render/uv_warper.hpp"
#include "retexture/engine.hpp"
#include "tracking/box_pyramid.hpp"
#include "tracking/dense_registrar.hpp"
#include "tracking/key_anchor.hpp"
#include "tracking/key_matcher.hpp"
#include "tracking/mesh_stabilizer.hpp"
#include "tracking/node_time_filter.hpp"
#include "tracking/node_tracker.hpp"
#include "tracking/outline_snap.hpp"
#include "tracking/patch_sampler.hpp"
#include "visibility/occluder_mask.hpp"
#include "visibility/visibility_stage.hpp"

namespace retexture {

class EngineImpl {
 public:
  explicit EngineImpl(const EngineConfig& config);

  Status update(const EngineConfig& config);
  void reinit() { needInit_ = true; }
  // For now a re-key that keeps the config; the tracker's key-frame recovery will take it over.
  // The stream jumped (seek, flush, discontinuity). The dense tracker registers the next frame
  // to the key frame, which keeps the texture's place; LK re-keys.
  void resync() {
    // An aside key frame's catch-up registers the next frame to it anyway.
    if (state_ == EngineState::WaitingForKeyFrame || keyJob_) return;
    if (config_.tracker == TrackerKind::Dense && state_ != EngineState::Idle)
      resyncPending_ = true;
    else
      needInit_ = true;
  }
  FrameStats process(FrameView& frame);
  int latencyFrames() const { return delayed(config_) ? 1 : 0; }
  FrameStats flush(FrameView& frame);
  static bool delayed(const EngineConfig& c) {
    return c.mapping == MappingKind::Spring && c.springPerFrame && c.temporalSmoothing > 0.0;
  }
  // An aside key frame (key-frame-mode=async) is still being built: process() would pass the
  // frame through untouched. A client that skips such frames calls passFrame() for each instead.
  bool initialising() const { return keyJob_ && !keyJob_->done(); }
  void passFrame(const FrameView& frame);

  const EngineConfig& config() const { return config_; }
  const Status& error() const { return error_; }

  // Offline clip hooks (ClipRetexturer), not part of the public Engine.
  // Track only: frames are read, never written (no warp, no composite, no overlay).
  void setTrackOnly(bool trackOnly) { trackOnly_ = trackOnly; }
  // The mesh as the last processed frame left it; tracked is false unless it was tracked.
  void capture(MeshFrame& out);
  // Warps the frame's key map through `state` and composites the texture onto `frame`.
  void renderState(FrameView& frame, const MeshFrame& state, FrameStats& stats);
  // The key map warped through `state`: coverage is the key region's (what the key frame saw);
  // the box reaches the cut's box too, or the outline matte's. Empty if the state is not tracked.
  void warpState(const MeshFrame& state, cv::Size frameSize, UvMap& out);
  // Without a cut in `state`, the outline matte's coverage from `frame`'s colours (config).
  void matteState(const FrameView& frame, const MeshFrame& state, UvMap& map);
  // Replaces map.coverage by the state's visibility cut, if it has one.
  static void applyCut(const MeshFrame& state, UvMap& map);
  void compositeMap(FrameView& frame, const UvMap& map, FrameStats& stats);
  // Texture coordinates of every later key frame pass through `transform` (uv' = A [uv; 1]):
  // an extra key frame's coordinates continue those of the key frame before it.
  void setUvTransform(const cv::Matx23d& transform) { uvTransform_ = transform; }
  // Key-frame initialisations so far (each starts a new MeshFrame::generation).
  uint32_t generation() const { return generation_; }

 private:
  Status loadInputs(const EngineConfig& config, bool texture, bool mask);
  void runFrame(FrameView& frame, FrameStats& stats);
  // Key frame: region -> mesh -> Poisson -> composite. `region` overrides the config's source.
  void initialise(FrameView& frame, FrameStats& stats, const cv::Mat1b* region = nullptr);
  // The key frame now (initialise) or aside (key-frame-mode=async: a KeyFrameJob).
  void startKeyFrame(FrameView& frame, FrameStats& stats, const cv::Mat1b* region = nullptr);
  bool async() const;
  // While a job runs: the frame passes through; once it is done, its key frame is adopted and
  // the frame is registered to it (catchUp).
  void awaitKeyFrame(FrameView& frame, FrameStats& stats);
  void catchUp(FrameView& frame, FrameStats& stats);
  // The job registered a frame that passed: track on from it (an ordinary frame's cost).
  void trackFromCaughtUp(FrameView& frame, FrameStats& stats, KeyFrame& key);
  void catchUpLk(FrameView& frame, FrameStats& stats);
  // The frame registered to the key frame by the dense registrar (LK's catch-up); false: not.
  bool registerLk(const cv::Mat1b& luma, std::vector<cv::Point2f>& positions, FrameStats& stats);
  // Copies of what the key frame is built from (safe on another thread).
  KeyFrameInputs keyFrameInputs(const FrameView& frame, const cv::Mat1b* region) const;
  // Moves a built key frame's state into the stages; false (Idle, stats say why) if it failed.
  bool adoptKeyFrame(KeyFrame& key, FrameStats& stats);
  void track(FrameView& frame, FrameStats& stats);
  // The texture from the swatch for this map and config, unless the last one is it already.
  Status synthesizeTexture(const EngineConfig& config, const UvMap& map);
  // Loaded texels per file texel: 1 for a synthesized texture.
  double texelScale() const { return swatch_.empty() ? texture_.texelScale() : 1.0; }
  // Node positions for this frame; false: tracking was lost on it.
  // After LK: whether enough of the shown, trackable nodes tracked (else Lost is entered).
  bool lkHolds(TrackResult& result, FrameStats& stats);
  bool trackLk(const cv::Mat1b& luma, FrameView& frame, FrameStats& stats);
  bool trackDense(const cv::Mat1b& luma, FrameStats& stats);
  // Registers positions (in: a guess) to the key frame; true if the surface is found there.
  bool registerDense(const cv::Mat1b& luma, std::vector<cv::Point2f>& positions, FrameStats& stats,
                     RegistrationResult& result);
  // The mesh at these positions has an area the key frame's could have become.
  bool plausible(const std::vector<cv::Point2f>& positions) const;
  // After the positions: loss by collapse, visibility, warp and composite.
  void finishFrame(FrameView& frame, FrameStats& stats);
  void tryReacquire(FrameView& frame, FrameStats& stats);
  // Dense tracker while Lost: the key frame's surface found again, texture where it was. False:
  // not found for rekeyAfter frames, so a new key frame may be taken.
  bool tryRecover(FrameView& frame, FrameStats& stats);
  void anchorNodes(const cv::Mat1b& luma, std::vector<cv::Point2f>& positions);
  // Visibility shift: cut the outline, edit the mesh where it moved. False: not run this frame.
  bool updateVisibility(const FrameView& frame, FrameStats& stats);
  // The dense tracker's outliers cleaned into what is in front of the surface. False: none.
  bool updateOccluder(const FrameView& frame, FrameStats& stats);
  // Carries per-node state across a mesh edit; source[i] = old index of node i or -1 (new).
  void remapNodes(const std::vector<int>& source);
  // The triangles drawn this frame (the visibility stage hides the rest) and, per node, whether
  // all of its triangles are hidden (empty: none is).
  const std::vector<cv::Vec3i>& drawnTriangles() const;
  const std::vector<uint8_t>& hiddenNodes() const;
  // Per-mesh state that follows from mesh_ (rings, key areas, stabilizer and anchor topology).
  void meshChanged();
  // The key map, with the outline matte's coverage where it runs (kept in currentMap_).
  const UvMap& keyFrameMap(const FrameView& frame);
  void render(FrameView& frame, FrameStats& stats, const UvMap& map);
  // Composites and draws the overlay for these node positions and triangles.
  // luma: the frame's whole luma if it is made already (the ratio shading reads it), or null.
  void renderAt(FrameView& frame, FrameStats& stats, const UvMap& map,
                const std::vector<cv::Point2f>& positions, const std::vector<cv::Vec3i>& triangles,
                const cv::Mat1b* luma);
  // This frame's luma, made once per process() (for RGB and YUY2 a conversion of the frame).
  const cv::Mat1b& lumaOf(const FrameView& frame);
  // Per-frame spring: solves this frame and, unless its render is deferred, builds frameMap_
  // from the result; true when frameMap_ is this frame's.
  bool springFrame(const FrameView& frame, FrameStats& stats);
  // frameMap_ (over the key map's box, its coverage) from the coarse state v.
  void buildFrameMap(const std::vector<cv::Vec2d>& v);
  // One frame of delay: runs this frame with rendering recorded in job_, outputs the held one.
  void processDelayed(FrameView& frame, FrameStats& stats);
  // The held frame composited with its smoothed state, into `out`.
  void outputHeld(FrameView& out, FrameStats& stats, bool haveNext);
  void enterLost(FrameStats& stats, const char* why);

  EngineConfig config_;
  Status error_;
  Texture texture_;
  // A swatch to synthesize texture_ from, and what the current texture_ was made for.
  cv::Mat3b swatch_;
  SwatchKey synthesized_;
  std::string pendingWarning_;  // from loading (a downscaled texture), posted with the next frame
  cv::Mat1b rawMask_;

  EngineState state_ = EngineState::WaitingForKeyFrame;
  uint64_t frameIndex_ = 0;
  bool needInit_ = false;
  bool resyncPending_ = false;
  PixelFormat format_ = PixelFormat::BGR;
  cv::Size size_;

  ProcessingScale scale_;  // the key frame's; declared before the stages it configures
  NodeTracker tracker_;
  Mesh mesh_;                           // key-frame mesh: positions are key positions
  std::vector<cv::Point2f> positions_;  // current node positions
  std::vector<std::vector<int>> rings_;
  std::vector<uint8_t> stable_;               // per node, for the overlay
  std::vector<uint8_t> trackable_;            // per node: LK could track it at the key frame
  std::vector<uint8_t> flags_;                // UnstableReason bits of the last frame
  std::vector<double> keyAreas_;              // per triangle
  std::vector<PatchSampler::Patch> patches_;  // at the last frame's final positions
  MeshStabilizer stabilizer_;
  KeyAnchor anchor_;
  OutlineSnap outlineSnap_;
  OutlineMatte outlineMatte_;
  UvMap keyMap_, currentMap_;
  std::unique_ptr<SpringMapper> spring_;  // mapping=spring: the key frame's normals and lattice
  bool drawNormals_ = false;              // overlay: the key frame's normal field (key frame only)
  SpringFrameSolver frameSpring_;         // springPerFrame
  UvMap frameMap_;                        // this frame's key-space map (springPerFrame)
  // Temporal smoothing's one frame of delay: a tracked frame's state as it was solved; held_ and
  // heldJob_ are frame t - 1 (output at t), before_ is t - 2 and job_ is t.
  struct Job {
    bool rendered = false;  // tracked and rendered (else the held frame passes through)
    uint64_t index = 0, epoch = 0;
    std::vector<cv::Vec2d> v;
    std::vector<cv::Point2f> positions, keyPositions;
    std::vector<int> ids;  // the nodes' identities: mesh edits between frames renumber them
    cv::Matx33d global = cv::Matx33d::eye();  // key -> these nodes (NodeTimeFilter::fitGlobal)
    bool hasGlobal = false;
    std::vector<cv::Vec3i> triangles;
    UvMap map;  // coverage (after visibility) and box, as it would have been rendered
  };
  bool deferRender_ = false;
  Job job_, heldJob_, before_;
  NodeTimeFilter nodeFilter_;
  std::vector<cv::Point2f> smoothedNodes_;  // scratch
  FrameHold held_;
  uint64_t heldIndex_ = 0, epoch_ = 0;
  double keyArea_ = 0.0;
  cv::Rect lastBox_;
  cv::Mat keyHistogram_;
  uint64_t lostAt_ = 0;

  DenseRegistrar registrar_;
  KeyMatcher keyMatcher_;
  BoxPyramid pyramid_;
  std::vector<cv::Point2f> velocity_, predicted_;  // dense: per node, px per frame

  VisibilityStage visibility_;
  OccluderMask occluder_;
  UvWarper warper_;
  Compositor compositor_;
  cv::Mat1b lumaScratch_;
  cv::Mat1b frameLuma_;  // lumaOf()'s, during process() only: a view of lumaScratch_ or the frame

  bool trackOnly_ = false;
  cv::Matx23d uvTransform_{1, 0, 0, 0, 1, 0};
  bool lastCut_ = false;  // the last frame's coverage is the visibility cut's
  bool lastTracked_ = false;
  const std::vector<cv::Point2f>* lkGuess_ = nullptr;  // LK's start in this frame (catch-up)
  uint32_t generation_ = 0;
  std::shared_ptr<const MeshTopology> sharedTopology_;  // reset when the mesh changes
  std::shared_ptr<const UvMap> sharedKeyMap_;           // reset when the key map changes
  // key-frame-mode=async: the key frame being built, and cancelled ones still finishing a stage
  // (reaped when done; the destructors join). Last members: destroyed first.
  std::vector<std::unique_ptr<KeyFrameJob>> retired_;
  std::unique_ptr<KeyFrameJob> keyJob_;
};

}  // namespace retexture
