// SPDX-License-Identifier: GPL-3.0-or-later
// KeyFrameInputs and KeyFrame: what a key-frame initialisation reads and what it makes.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "engine/processing_scale.hpp"
#include "mapping/poisson_mapper.hpp"
#include "mapping/spring_frame_solver.hpp"
#include "mapping/spring_mapper.hpp"
#include "mapping/uv_map.hpp"
#include "mesh/mesh.hpp"
#include "mesh/mesh_builder.hpp"
#include "render/texture.hpp"
#include "retexture/engine_config.hpp"
#include "retexture/frame_stats.hpp"
#include "retexture/status.hpp"
#include "tracking/dense_registrar.hpp"
#include "tracking/key_anchor.hpp"
#include "tracking/key_matcher.hpp"
#include "tracking/node_tracker.hpp"
#include "tracking/outline_snap.hpp"
#include "tracking/patch_sampler.hpp"
#include "visibility/occluder_mask.hpp"
#include "visibility/visibility_stage.hpp"

namespace retexture {

// What a texture was synthesized for: the same key gives the same texture.
struct SwatchKey {
  cv::Size size;
  uint64_t seed = 0;
  bool tileable = false;
  bool operator==(const SwatchKey& o) const {
    return size == o.size && seed == o.seed && tileable == o.tileable;
  }
};

// Copies only (cv::Mat headers of buffers nobody writes): a job may read them on its own thread.
// The stage options are the config's at full resolution; the builder scales them to the region
// (ProcessingScale) once it knows it.
struct KeyFrameInputs {
  EngineConfig config;
  cv::Mat1b rawMask;         // the region-mask file as loaded
  cv::Mat1b region;          // given (re-acquisition); empty: from the config's source
  cv::Mat3b swatch;          // to synthesize the texture from; empty: a loaded texture
  SwatchKey synthesized;     // what the current texture was made for
  bool haveTexture = false;  // there is a current texture
  MeshOptions mesh;
  PoissonOptions poisson;
  SpringOptions spring;
  FrameSpringOptions frameSpring;
  TrackerOptions tracker;
  AnchorOptions anchor;
  VisibilityOptions visibility;
  OccluderOptions occluder;
  int margin = 4;  // px the key map reaches beyond the region
  cv::Matx23d uvTransform{1, 0, 0, 0, 1, 0};
  // Aside (async): tracker=lk gets the dense registrar's key too, to register the newest frame
  // (LK from the key frame straight to it loses the nodes after a dozen frames of motion).
  bool catchUp = false;
  double minVisible = 0.2;  // the registration's share of the region in view, as the engine's
};

// The key frame's stage state, built by KeyFrameBuilder, moved into the engine.
struct KeyFrame {
  explicit KeyFrame(const KeyFrameInputs& in)
      : tracker(in.tracker), anchor(in.anchor), visibility(in.visibility), occluder(in.occluder) {}

  Status status;                          // failure: nothing below is valid
  FrameEvent failure = FrameEvent::None;  // Error or EmptyRegion, with status
  std::string warning;
  StageTimes us;  // init, mapping, synthesis

  cv::Mat1b region;
  ProcessingScale scale;  // of this region: the options above are scaled by it
  Mesh mesh;
  UvMap map;
  std::unique_ptr<SpringMapper> spring;  // mapping=spring
  SpringFrameSolver frameSpring;         // springPerFrame
  bool newTexture = false;               // texture and synthesized were made for this key
  Texture texture;
  SwatchKey synthesized;
  cv::Mat histogram;  // the region's chroma
  cv::Rect box;       // the region's
  // Lk.
  NodeTracker tracker;
  KeyAnchor anchor;
  OutlineSnap outlineSnap;  // outline-snap
  std::vector<PatchSampler::Patch> patches;
  std::vector<uint8_t> trackable;
  // Dense (and the LK catch-up).
  DenseRegistrar registrar;
  KeyMatcher keyMatcher;
  // Aside: the newest frame that passed meanwhile, registered to the key frame by the job, so
  // that the streaming thread only tracks on from there (LK's tracker then holds its pyramid).
  bool caughtUp = false;
  uint64_t caughtUpFrame = 0;
  std::vector<cv::Point2f> caughtUpPositions;

  VisibilityStage visibility;
  OccluderMask occluder;
};

}  // namespace retexture
