// SPDX-License-Identifier: GPL-3.0-or-later
// EngineImpl: the per-frame orchestration and the WaitingForKeyFrame -> Tracking -> Lost machine.
#include "engine/engine_impl.hpp"

#include <chrono>
#include <new>
#include <opencv2/imgproc.hpp>

#include "engine/key_frame_builder.hpp"
#include "mapping/poisson_mapper.hpp"
#include "mapping/spring_mapper.hpp"
#include "mesh/mesh_builder.hpp"
#include "region/color_region.hpp"
#include "region/rect_region.hpp"
#include "region/region_mask.hpp"
#include "render/debug_overlay.hpp"
#include "render/frame_luma.hpp"
#include "render/swatch_synthesizer.hpp"
#include "tracking/node_repair.hpp"
#include "visibility/feather.hpp"

namespace retexture {
namespace {

using Clock = std::chrono::steady_clock;

// Dense tracker. The prediction carries this share of the last frame's motion: a hand-held camera
// decelerates as often as it accelerates, and the coarse search absorbs the rest.
constexpr float kVelocityShare = 0.8f;
// outline-pull: the share of the colour edge's offset the outline nodes move by per frame (0.25:
// the cylinder's 30-frame outline MAE 0.107, 0.5: 0.103, 1: 0.134, overshooting).
constexpr float kOutlinePull = 0.5f;
// Below this share of its pixels inside the frame, the region has left it.
constexpr double kMinVisible = 0.2;
// A recovery is accepted only on a clearly better fit than the one that keeps tracking, and with
// most of the region in view.
constexpr double kRecoverFraction = 0.5;
constexpr double kRecoverCorrelation = 0.6;

int64_t since(Clock::time_point start) {
  return std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start).count();
}

TrackerOptions trackerOptions(const EngineConfig& c, const ProcessingScale& s) {
  return TrackerOptions{c.lkWindow, c.lkLevels, c.fbThreshold, c.trackHighPass, s.level};
}

DetectorOptions detectorOptions(const EngineConfig& c) {
  DetectorOptions o;
  o.matchThreshold = c.matchThreshold;
  o.motionThreshold = c.motionThreshold;
  o.maxMotion = c.maxNodeMotion;
  return o;
}

VisibilityOptions visibilityOptions(const EngineConfig& c, const ProcessingScale& s) {
  VisibilityOptions o;
  o.spacing = s.spacing;
  o.reuse = c.visibilityReuse;
  o.window = c.visibilityWindow;
  return o;
}

AnchorOptions anchorOptions(const EngineConfig& c, const ProcessingScale& s) {
  AnchorOptions o;
  o.level = std::max(c.anchorLevel, s.level);
  return o;
}

double meshArea(const std::vector<cv::Point2f>& positions, const std::vector<cv::Vec3i>& tris) {
  double area = 0.0;
  for (const cv::Vec3i& t : tris) area += Mesh::signedArea(positions, t);
  return area;
}

CompositeOptions compositeOptions(const EngineConfig& c) {
  CompositeOptions o;
  o.wrap = c.textureWrap;
  o.shadingWeight = c.shadingWeight;
  o.shading = c.shading;
  o.filter = c.textureFilter;
  return o;
}

// Parameters whose change invalidates the key frame's mesh or UV map. The texture and its
// placement are not among them: they go onto the live mesh (see update()).
bool structural(const EngineConfig& a, const EngineConfig& b) {
  return a.regionSource != b.regionSource || a.tracker != b.tracker ||
         a.regionMaskPath != b.regionMaskPath || a.regionRect.x != b.regionRect.x ||
         a.regionRect.y != b.regionRect.y || a.regionRect.width != b.regionRect.width ||
         a.regionRect.height != b.regionRect.height || a.regionColor.r != b.regionColor.r ||
         a.regionColor.g != b.regionColor.g || a.regionColor.b != b.regionColor.b ||
         a.regionTolerance != b.regionTolerance || a.meshSpacing != b.meshSpacing ||
         a.processingSize != b.processingSize || a.cannyLow != b.cannyLow ||
         a.cannyHigh != b.cannyHigh || a.k1 != b.k1 || a.k2 != b.k2 ||
         a.poissonBoundary != b.poissonBoundary || a.lkWindow != b.lkWindow ||
         a.lkLevels != b.lkLevels || a.trackHighPass != b.trackHighPass || a.mapping != b.mapping ||
         a.springCoarseSpacing != b.springCoarseSpacing ||
         a.springFineSpacing != b.springFineSpacing || a.springIterations != b.springIterations ||
         a.lightX != b.lightX || a.lightY != b.lightY || a.lightZ != b.lightZ ||
         a.maxSlant != b.maxSlant || a.springPerFrame != b.springPerFrame;
}

FrameSpringOptions frameSpringOptions(const EngineConfig& c, const ProcessingScale& s) {
  FrameSpringOptions o;
  o.coarseSpacing = c.springCoarseSpacing;
  o.iterations = c.springFrameIterations;
  o.featureWeight = c.featureWeight;
  // temporal-smoothing also draws each coarse node to its last solution, 1000 w (w = 0.1: twice
  // the features' alpha). Measured on cloth-plain (shape bench, w = 0.1): jitter 0.270 -> 0.168
  // px and drift 1.21 -> 0.60 px; the weight saturates beyond it (3000: 0.167, 0.53 px), where
  // the per-frame solve no longer moves from the key frame's.
  o.temporalWeight = 1000.0 * c.temporalSmoothing;
  // The paper tracks a few feature points: one node per 4 x 4 mesh cells.
  o.featureSpacing = 4.0 * s.spacing;
  o.shape.light = cv::Vec3d(c.lightX, c.lightY, c.lightZ);
  o.shape.maxSlantDeg = c.maxSlant;
  return o;
}

SpringOptions springOptions(const EngineConfig& c) {
  SpringOptions o;
  o.coarseSpacing = c.springCoarseSpacing;
  o.fineSpacing = c.springFineSpacing;
  o.iterations = c.springIterations;
  o.shape.light = cv::Vec3d(c.lightX, c.lightY, c.lightZ);
  o.shape.maxSlantDeg = c.maxSlant;
  return o;
}

// The placement part of the Poisson options for a config and a texture's texel scale.
PoissonOptions placementOf(const EngineConfig& c, double texelScale) {
  PoissonOptions po;
  po.scale = c.textureScale;
  po.angleDeg = c.textureAngle;
  po.offsetX = c.textureOffsetX;
  po.offsetY = c.textureOffsetY;
  po.texelScale = texelScale;
  return po;
}

}  // namespace

EngineImpl::EngineImpl(const EngineConfig& config)
    : config_(config),
      scale_{1.0, 0, config.meshSpacing},
      tracker_(trackerOptions(config, scale_)),
      stabilizer_(detectorOptions(config)),
      anchor_(anchorOptions(config, scale_)),
      visibility_(visibilityOptions(config, scale_)) {
  error_ = config_.check();
  if (error_.ok()) error_ = loadInputs(config_, true, true);
}

Status EngineImpl::loadInputs(const EngineConfig& config, bool texture, bool mask) {
  try {
    if (texture && !config.textureSwatchPath.empty()) {
      cv::Mat3b swatch;
      Status st = SwatchSynthesizer::load(config.textureSwatchPath, swatch);
      if (!st) return st;
      swatch_ = swatch;
      synthesized_ = SwatchKey{};  // the texture is made at the key frame (or by update())
    } else if (texture) {
      Texture loaded;
      Status st = loaded.load(config.texturePath);
      if (!st) return st;
      texture_ = std::move(loaded);
      swatch_.release();
      pendingWarning_ = texture_.warning();
    }
    if (mask && config.regionSource == RegionSource::Mask) {
      cv::Mat1b raw;
      Status st = RegionMask::load(config.regionMaskPath, raw);
      if (!st) return st;
      rawMask_ = raw;
    }
  } catch (const cv::Exception& e) {
    return Status::error(std::string("OpenCV error while loading inputs: ") + e.what(),
                         StatusCode::Internal);
  } catch (const std::bad_alloc&) {
    return Status::error("out of memory while loading inputs", StatusCode::Internal);
  }
  return Status::success();
}

Status EngineImpl::update(const EngineConfig& config) {
  Status st = config.check();
  if (!st) return st;
  const bool reloadTexture = !error_.ok() || config.texturePath != config_.texturePath ||
                             config.textureSwatchPath != config_.textureSwatchPath;
  const bool reloadMask = !error_.ok() || config.regionMaskPath != config_.regionMaskPath ||
                          config.regionSource != config_.regionSource;
  const PoissonOptions placed = placementOf(config_, texelScale());
  st = loadInputs(config, reloadTexture, reloadMask);
  if (!st) return st;
  const bool reinitNeeded = !error_.ok() || structural(config, config_);
  // A new texture or placement on the live mesh: the key map is re-placed, the mesh, the tracking
  // and the key frame stay.
  const PoissonOptions placing = placementOf(config, texelScale());
  if (!reinitNeeded && !keyMap_.empty() && !PoissonMapper::samePlacement(placed, placing)) {
    PoissonMapper::replace(placed, placing, keyMap_, mesh_.uvs);
    sharedKeyMap_.reset();
  }
  // A swatch (new, or another seed, cap, wrap or placement) is synthesized for the live map.
  if (!swatch_.empty() && !reinitNeeded && !keyMap_.empty()) {
    st = synthesizeTexture(config, keyMap_);
    if (!st) return st;
  }
  // A new pyramid shape needs a new key frame (structural); the threshold keeps the pyramids.
  if (config.lkWindow != config_.lkWindow || config.lkLevels != config_.lkLevels ||
      config.trackHighPass != config_.trackHighPass)
    tracker_ = NodeTracker(trackerOptions(config, scale_));
  else
    tracker_.setFbThreshold(config.fbThreshold);
  stabilizer_.setOptions(detectorOptions(config));
  stabilizer_.setStiffness(config.stiffness);
  const bool reanchor = config.anchorLevel != config_.anchorLevel;
  // Turning visibility on needs the key frame's colour models and its wider UV map.
  const bool relearn = config.visibility && !config_.visibility;
  visibility_.setOptions(visibilityOptions(config, scale_));
  config_ = config;
  error_ = Status::success();
  if (reanchor) {
    anchor_.setOptions(anchorOptions(config, scale_));
    if (state_ == EngineState::Tracking) needInit_ = true;
  }
  if ((reinitNeeded || relearn) && state_ != EngineState::WaitingForKeyFrame) needInit_ = true;
  // A key frame being built aside used the old settings: it starts again at the next frame.
  if (keyJob_) needInit_ = true;
  return Status::success();
}

FrameStats EngineImpl::process(FrameView& frame) {
  FrameStats stats;
  const Clock::time_point start = Clock::now();
  stats.frameIndex = frameIndex_++;
  lastTracked_ = false;
  frameLuma_.release();
  if (!error_.ok()) {
    stats.state = EngineState::Idle;
    stats.event = FrameEvent::Error;
    stats.message = error_.message();
    return stats;
  }
  if (!frame.valid()) {
    stats.state = state_;
    stats.event = FrameEvent::Error;
    stats.message = "invalid frame: bad size, stride or plane pointers";
    return stats;
  }
  try {
    if (delayed(config_))
      processDelayed(frame, stats);
    else {
      held_.clear();  // smoothing was switched off: the held frame is dropped
      runFrame(frame, stats);
      stats.outputFrame = static_cast<int64_t>(stats.frameIndex);
    }
  } catch (const cv::Exception& e) {
    state_ = EngineState::Idle;
    stats.event = FrameEvent::Error;
    stats.message = std::string("OpenCV error: ") + e.what();
  } catch (const std::bad_alloc&) {
    state_ = EngineState::Idle;
    stats.event = FrameEvent::Error;
    stats.message = "out of memory";
  }
  if (!pendingWarning_.empty()) {
    stats.warning += (stats.warning.empty() ? "" : "; ") + pendingWarning_;
    pendingWarning_.clear();
  }
  frameLuma_.release();  // it may view the caller's frame
  stats.state = state_;
  stats.us.total = since(start);
  return stats;
}

void EngineImpl::runFrame(FrameView& frame, FrameStats& stats) {
  const cv::Size size(frame.width, frame.height);
  if ((state_ != EngineState::WaitingForKeyFrame || keyJob_) &&
      (size != size_ || frame.format != format_))
    needInit_ = true;  // caps change: the key frame no longer matches
  size_ = size;
  format_ = frame.format;
  for (size_t i = retired_.size(); i-- > 0;)
    if (retired_[i]->done()) retired_.erase(retired_.begin() + static_cast<std::ptrdiff_t>(i));
  if (keyJob_ && !needInit_) {
    awaitKeyFrame(frame, stats);
    return;
  }

  if (resyncPending_ && !needInit_) {
    resyncPending_ = false;
    state_ = EngineState::Lost;  // recovery from the key frame starts on this frame
    lostAt_ = stats.frameIndex;
  }
  if (needInit_) {
    needInit_ = false;
    resyncPending_ = false;
    startKeyFrame(frame, stats);
    return;
  }
  switch (state_) {
    case EngineState::WaitingForKeyFrame:
      if (stats.frameIndex >= config_.keyFrame) startKeyFrame(frame, stats);
      break;
    case EngineState::Tracking:
      track(frame, stats);
      break;
    case EngineState::Lost:
      if (config_.tracker == TrackerKind::Lk || !tryRecover(frame, stats))
        tryReacquire(frame, stats);
      break;
    case EngineState::Idle:
      break;
  }
}

bool EngineImpl::registerLk(const cv::Mat1b& luma, std::vector<cv::Point2f>& positions,
                            FrameStats& stats) {
  if (!registrar_.ready()) return false;
  const Clock::time_point start = Clock::now();
  positions = mesh_.positions;
  RegistrationResult r;
  bool found = registerDense(luma, positions, stats, r) && plausible(positions);
  cv::Matx33d h;
  if (!found && keyMatcher_.match(luma, h)) {
    cv::perspectiveTransform(mesh_.positions, positions, h);
    found = registerDense(luma, positions, stats, r) && plausible(positions);
  }
  // LK goes on from this frame: the registrar's state is of no further use.
  registrar_ = DenseRegistrar();
  keyMatcher_ = KeyMatcher();
  stats.us.recover = since(start);
  return found;
}

void EngineImpl::catchUpLk(FrameView& frame, FrameStats& stats) {
  // The nodes moved over all the frames that passed: so may they in this one step.
  DetectorOptions wide = detectorOptions(config_);
  wide.maxMotion *= std::max(1, stats.passedThrough);
  stabilizer_.setOptions(wide);
  std::vector<cv::Point2f> registered;
  const cv::Mat1b& luma = lumaOf(frame);
  const bool found = registerLk(luma, registered, stats);
  // LK from the key frame's pyramid (the tracker's previous frame) straight to this frame,
  // starting where the registration put the nodes: LK's precision, the registration's reach.
  lkGuess_ = found ? &registered : nullptr;
  state_ = EngineState::Tracking;
  track(frame, stats);
  lkGuess_ = nullptr;
  if (state_ != EngineState::Tracking && found) {
    // LK lost them (the surface changed too much since the key frame): the registered
    // positions, refined by the key anchor, with LK seeded there.
    state_ = EngineState::Tracking;
    stats.event = FrameEvent::None;
    stats.message.clear();
    if (config_.stabilize && config_.anchorToKey) anchorNodes(luma, registered);
    positions_.swap(registered);
    tracker_.reset();
    tracker_.pushFrame(luma);
    tracker_.restrictTo(positions_, mesh_.triangles);
    if (config_.stabilize) PatchSampler::sampleAll(frame, positions_, patches_);
    stats.nodes = static_cast<int>(positions_.size());
    finishFrame(frame, stats);
  }
  stabilizer_.setOptions(detectorOptions(config_));
}

KeyFrameInputs EngineImpl::keyFrameInputs(const FrameView& frame, const cv::Mat1b* region) const {
  KeyFrameInputs in;
  const EngineConfig& c = config_;
  in.config = c;
  in.rawMask = rawMask_;
  if (region) in.region = *region;
  in.swatch = swatch_;
  in.synthesized = synthesized_;
  in.haveTexture = !texture_.empty();
  in.mesh = MeshOptions{c.meshSpacing, c.cannyLow, c.cannyHigh};
  PoissonOptions& po = in.poisson;
  po = placementOf(c, texelScale());
  po.k1 = c.k1;
  po.k2 = c.k2;
  po.boundary = c.poissonBoundary;
  po.tolerance = c.solverTolerance;
  po.maxIterations = c.solverMaxIterations;
  in.spring = springOptions(c);
  const ProcessingScale full{1.0, 0, c.meshSpacing};  // the builder scales them to the region
  in.frameSpring = frameSpringOptions(c, full);
  in.tracker = trackerOptions(c, full);
  in.anchor = anchorOptions(c, full);
  in.visibility = visibilityOptions(c, full);
  in.occluder.cell = frame.height >= 600 ? 4 : 2;  // the cut's cost follows its cells
  // With visibility, nodes appended later take key positions extrapolated beyond the region:
  // the key map reaches that far, continuing the coordinates smoothly.
  in.margin = c.visibility ? 4 * c.meshSpacing : 4;
  in.uvTransform = uvTransform_;
  in.catchUp = async();
  in.minVisible = kMinVisible;
  return in;
}

void EngineImpl::initialise(FrameView& frame, FrameStats& stats, const cv::Mat1b* override) {
  const Clock::time_point start = Clock::now();
  const KeyFrameInputs in = keyFrameInputs(frame, override);
  KeyFrame key(in);
  KeyFrameBuilder::build(in, frame, key);
  const bool rekey = state_ == EngineState::Lost;
  if (!adoptKeyFrame(key, stats)) return;
  stats.us.init = since(start);

  drawNormals_ = true;
  if (!trackOnly_) render(frame, stats, keyFrameMap(frame));
  drawNormals_ = false;
  lastTracked_ = true;
  stats.nodes = static_cast<int>(positions_.size());
  stats.trackedNodes = stats.nodes;
  stats.event = rekey ? FrameEvent::Rekeyed : FrameEvent::Initialised;
  state_ = EngineState::Tracking;
}

bool EngineImpl::adoptKeyFrame(KeyFrame& key, FrameStats& stats) {
  if (!key.warning.empty()) stats.warning += (stats.warning.empty() ? "" : "; ") + key.warning;
  stats.us.mapping = key.us.mapping;
  stats.us.synthesis = key.us.synthesis;
  if (!key.status) {
    state_ = EngineState::Idle;
    stats.event = key.failure == FrameEvent::None ? FrameEvent::Error : key.failure;
    stats.message = key.status.message();
    return false;
  }
  if (key.newTexture) {
    texture_ = std::move(key.texture);
    synthesized_ = key.synthesized;
  }
  scale_ = key.scale;
  mesh_ = std::move(key.mesh);
  keyMap_ = std::move(key.map);
  ++epoch_;
  spring_ = std::move(key.spring);
  frameSpring_ = std::move(key.frameSpring);
  sharedKeyMap_.reset();
  ++generation_;
  lastCut_ = false;
  positions_ = mesh_.positions;
  stable_.assign(positions_.size(), 1);
  flags_.assign(positions_.size(), kStable);
  const bool lk = config_.tracker == TrackerKind::Lk;
  if (lk) anchor_ = std::move(key.anchor);
  outlineSnap_ = std::move(key.outlineSnap);  // not ready() unless lk and outline-snap
  outlineMatte_.forgetNodes();                // they were the old mesh's
  meshChanged();
  stabilizer_.setStiffness(config_.stiffness);
  visibility_ = std::move(key.visibility);
  occluder_ = std::move(key.occluder);
  lastBox_ = key.box;
  keyHistogram_ = key.histogram;
  if (lk) {
    patches_ = std::move(key.patches);
    tracker_ = std::move(key.tracker);
    trackable_ = std::move(key.trackable);
  }
  // Dense, or LK's catch-up (not ready() otherwise).
  registrar_ = std::move(key.registrar);
  keyMatcher_ = std::move(key.keyMatcher);
  velocity_.assign(positions_.size(), cv::Point2f(0.f, 0.f));
  return true;
}

bool EngineImpl::async() const {
  // Offline hooks (track-only propagation) and the one frame of delay stay synchronous.
  return config_.keyFrameMode == KeyFrameMode::Async && !trackOnly_ && !delayed(config_);
}

void EngineImpl::startKeyFrame(FrameView& frame, FrameStats& stats, const cv::Mat1b* region) {
  if (keyJob_) {
    // A newer key frame replaces it: it stops at its next stage, and is reaped when done.
    keyJob_->cancel();
    retired_.push_back(std::move(keyJob_));
  }
  if (!async()) {
    initialise(frame, stats, region);
    return;
  }
  try {
    keyJob_ = std::make_unique<KeyFrameJob>(frame, keyFrameInputs(frame, region), stats.frameIndex);
  } catch (const std::system_error&) {
    keyJob_.reset();  // no thread to be had: the key frame is made here instead
    initialise(frame, stats, region);
    return;
  }
  // Lost stays Lost (the job's key frame is then a re-key); a reinit's old key frame is dropped.
  if (state_ != EngineState::Lost) state_ = EngineState::WaitingForKeyFrame;
  stats.event = FrameEvent::KeyFrameStarted;
  stats.initialising = true;
}

void EngineImpl::awaitKeyFrame(FrameView& frame, FrameStats& stats) {
  if (!keyJob_->done()) {
    keyJob_->offer(frame, stats.frameIndex);
    stats.initialising = true;
    return;
  }
  const Clock::time_point start = Clock::now();
  const std::unique_ptr<KeyFrameJob> job = std::move(keyJob_);
  KeyFrame& key = job->result();
  const bool rekey = state_ == EngineState::Lost;
  stats.passedThrough = static_cast<int>(stats.frameIndex - job->frameIndex());
  stats.us.initAside = key.us.init;
  resyncPending_ = false;  // the catch-up registers to the key frame whatever came between
  if (!adoptKeyFrame(key, stats)) return;
  stats.us.init = since(start);
  if (key.caughtUp)
    trackFromCaughtUp(frame, stats, key);
  else
    catchUp(frame, stats);
  if (state_ == EngineState::Tracking)
    stats.event = rekey ? FrameEvent::Rekeyed : FrameEvent::Initialised;
}

void EngineImpl::passFrame(const FrameView& frame) {
  if (keyJob_ && frame.valid()) keyJob_->offer(frame, frameIndex_);
  ++frameIndex_;
}

void EngineImpl::trackFromCaughtUp(FrameView& frame, FrameStats& stats, KeyFrame& key) {
  positions_ = std::move(key.caughtUpPositions);
  if (config_.tracker == TrackerKind::Lk) {
    // LK needs the registrar no longer; its tracker holds the caught-up frame's pyramid.
    registrar_ = DenseRegistrar();
    keyMatcher_ = KeyMatcher();
  }
  // The nodes moved over the frames since the caught-up one: so may they in this one step.
  DetectorOptions wide = detectorOptions(config_);
  wide.maxMotion *=
      static_cast<double>(std::max<uint64_t>(1, stats.frameIndex - key.caughtUpFrame));
  stabilizer_.setOptions(wide);
  state_ = EngineState::Tracking;
  track(frame, stats);
  stabilizer_.setOptions(detectorOptions(config_));
}

void EngineImpl::catchUp(FrameView& frame, FrameStats& stats) {
  if (config_.tracker == TrackerKind::Dense) {
    // The newest frame is registered to the key frame as after a jump: from the key positions,
    // then from where the key frame's features put the surface.
    state_ = EngineState::Lost;
    lostAt_ = stats.frameIndex;
    if (!tryRecover(frame, stats)) {
      stats.event = FrameEvent::TrackingLost;
      stats.message = "the newest frame does not register to the key frame";
    }
    return;
  }
  catchUpLk(frame, stats);
}

Status EngineImpl::synthesizeTexture(const EngineConfig& config, const UvMap& map) {
  return KeyFrameBuilder::synthesize(swatch_, config, map, !texture_.empty(), synthesized_,
                                     texture_);
}

void EngineImpl::track(FrameView& frame, FrameStats& stats) {
  const Clock::time_point t = Clock::now();
  const cv::Mat1b& luma = lumaOf(frame);
  stats.us.pyramid = since(t);
  const bool found =
      config_.tracker == TrackerKind::Dense ? trackDense(luma, stats) : trackLk(luma, frame, stats);
  if (found) finishFrame(frame, stats);
}

// Nodes on flat areas never track; only the loss of trackable ones means the region is lost.
// Hidden nodes are marked untracked in `result`. False (and Lost entered) when the region is.
bool EngineImpl::lkHolds(TrackResult& result, FrameStats& stats) {
  int trackable = 0, trackedOfThose = 0;
  // Hidden nodes (behind an occluder, turned away) are not expected to track: the stabiliser
  // carries them with their neighbours, and their loss is not the region's.
  const std::vector<uint8_t>& hidden = hiddenNodes();
  size_t shown = positions_.size();
  for (size_t i = 0; i < trackable_.size() && i < result.good.size(); ++i) {
    if (i < hidden.size() && hidden[i]) {
      result.good[i] = 0;
      --shown;
      continue;
    }
    trackable += trackable_[i];
    trackedOfThose += trackable_[i] && result.good[i];
  }
  if (shown < kMinVisible * static_cast<double>(positions_.size())) {
    enterLost(stats, "the region is out of view");
    return false;
  }
  if (trackable >= 3 &&
      (trackedOfThose < config_.minTrackedFraction * trackable || trackedOfThose < 3)) {
    enterLost(stats, "too few nodes tracked");
    return false;
  }
  return true;
}

bool EngineImpl::trackLk(const cv::Mat1b& luma, FrameView& frame, FrameStats& stats) {
  Clock::time_point t = Clock::now();
  tracker_.pushFrame(luma);
  stats.us.pyramid += since(t);

  t = Clock::now();
  TrackResult result;
  tracker_.track(positions_, result, &drawnTriangles(), lkGuess_);
  stats.us.track = since(t);
  stats.nodes = static_cast<int>(positions_.size());
  stats.trackedNodes = result.goodCount;
  if (!lkHolds(result, stats)) return false;

  t = Clock::now();
  if (config_.stabilize) {
    const StabilizeReport report = stabilizer_.run(frame, positions_, patches_, result, flags_);
    stats.unstable = report.unstable;
    stats.unstableMatch = report.mismatch;
    stats.unstableOrientation = report.flipped;
    stats.unstableMotion = report.oddMotion;
    stats.repaired = report.repaired;
  } else {
    // Plain LK: a node LK lost outright stays where it was; the rest move as tracked.
    flags_.assign(positions_.size(), kStable);
    for (size_t i = 0; i < positions_.size(); ++i)
      if (!result.good[i]) {
        flags_[i] = kMismatch;
        ++stats.unstable;
        if (result.fbError[i] > 1e8f) result.positions[i] = positions_[i];
      }
    stats.unstableMatch = stats.unstable;
  }
  stable_.resize(flags_.size());
  for (size_t i = 0; i < flags_.size(); ++i) stable_[i] = flags_[i] == kStable;
  stats.us.stabilize = since(t);
  if (config_.stabilize && config_.anchorToKey &&
      stats.frameIndex % static_cast<uint64_t>(config_.anchorInterval) == 0) {
    t = Clock::now();
    anchorNodes(luma, result.positions);
    stats.us.anchor = since(t);
  }
  // Without the cut, the drawn outline is the mesh's: keep it on the key frame's edge.
  if (config_.outlineSnap && !(config_.visibility && visibility_.ready()))
    outlineSnap_.refine(luma, result.positions);
  // The outline matte's colour edge of the last frame, as a pull on the outline nodes.
  if (config_.outlinePull && config_.outlineMatte && !(config_.visibility && visibility_.ready()))
    outlineMatte_.pullNodes(result.positions, kOutlinePull);
  positions_ = result.positions;
  return true;
}

bool EngineImpl::trackDense(const cv::Mat1b& luma, FrameStats& stats) {
  predicted_ = positions_;
  for (size_t i = 0; i < predicted_.size(); ++i) predicted_[i] += kVelocityShare * velocity_[i];
  RegistrationResult r;
  const bool found = registerDense(luma, predicted_, stats, r);
  stats.nodes = static_cast<int>(positions_.size());
  stats.trackedNodes = static_cast<int>(std::lround(r.inlierFraction * stats.nodes));
  // positions_ stay where the surface was last seen: recovery starts from there.
  if (!found) {
    const bool left = r.visibleFraction < kMinVisible;
    enterLost(stats, left ? "the region left the frame" : "the region no longer matches the key");
    return false;
  }
  if (!plausible(predicted_)) {
    enterLost(stats, "region collapsed");
    return false;
  }
  for (size_t i = 0; i < positions_.size(); ++i) velocity_[i] = predicted_[i] - positions_[i];
  positions_.swap(predicted_);
  stable_.assign(positions_.size(), 1);
  return true;
}

bool EngineImpl::registerDense(const cv::Mat1b& luma, std::vector<cv::Point2f>& positions,
                               FrameStats& stats, RegistrationResult& r) {
  Clock::time_point t = Clock::now();
  const RegistrationOptions& o = registrar_.options();
  const int reach = static_cast<int>(o.searchRadius) + (2 << o.levels);
  const cv::Rect box = cv::boundingRect(positions);
  registrar_.buildPyramid(
      luma, cv::Rect(box.x - reach, box.y - reach, box.width + 2 * reach, box.height + 2 * reach),
      pyramid_);
  stats.us.pyramid += since(t);
  t = Clock::now();
  r = registrar_.run(pyramid_, positions);
  stats.us.track += since(t);
  return r.solved && r.visibleFraction >= kMinVisible &&
         r.inlierFraction >= config_.minTrackedFraction;
}

bool EngineImpl::plausible(const std::vector<cv::Point2f>& positions) const {
  const double area = meshArea(positions, mesh_.triangles);
  return area > 0.2 * keyArea_ && area < 5.0 * keyArea_;
}

void EngineImpl::finishFrame(FrameView& frame, FrameStats& stats) {
  if (!plausible(positions_)) {
    enterLost(stats, "region collapsed");
    return;
  }
  const bool occluded = updateOccluder(frame, stats);
  const bool cut = updateVisibility(frame, stats);
  const bool lk = config_.tracker == TrackerKind::Lk;
  // Next frame's templates: the final mesh (edited or not) bounds what they may see.
  const std::vector<cv::Vec3i>& drawn = drawnTriangles();
  if (lk) tracker_.restrictTo(positions_, drawn);
  // Over every triangle, hidden ones too: a fold is a tracking error even where it is not drawn.
  for (const cv::Vec3i& tri : mesh_.triangles)
    stats.flippedTriangles += !(Mesh::signedArea(positions_, tri) > 0.0);
  stats.nodes = static_cast<int>(positions_.size());
  lastBox_ = cv::boundingRect(positions_) & cv::Rect(cv::Point(), size_);
  if (lk && config_.stabilize)
    PatchSampler::sampleAll(frame, positions_, patches_);  // before compositing

  lastCut_ = cut;
  lastTracked_ = true;
  if (trackOnly_) return;
  const bool perFrame = springFrame(frame, stats);
  const Clock::time_point t = Clock::now();
  const bool matte = !cut && config_.outlineMatte;
  warper_.warp(perFrame ? frameMap_ : keyMap_, mesh_.positions, positions_, drawn, size_,
               currentMap_,
               cut     ? visibility_.coverageBox()
               : matte ? outlineMatte_.box(positions_, size_)
                       : cv::Rect());
  if (cut) visibility_.applyCoverage(currentMap_);
  if (matte) {
    const Clock::time_point m = Clock::now();
    outlineMatte_.refine(frame, positions_, drawn, currentMap_);
    stats.us.matte = since(m);
  }
  if (occluded) occluder_.apply(currentMap_);
  stats.us.warp = since(t);
  render(frame, stats, currentMap_);
  if (cut && config_.debugOverlay) {
    const Trimap& band = visibility_.trimap();
    DebugOverlay::drawBand(frame, band.labels, band.box, band.scale);
  }
}

bool EngineImpl::updateVisibility(const FrameView& frame, FrameStats& stats) {
  if (!config_.visibility || !visibility_.ready()) return false;
  const Clock::time_point t = Clock::now();
  VisibilityReport report;
  const Status st = visibility_.update(frame, mesh_, positions_, report);
  if (st && report.edited) remapNodes(report.source);
  stats.bandPixels = report.bandPixels;
  stats.cutUs = report.cutUs;
  stats.nodesAdded = report.added;
  stats.nodesRemoved = report.removed;
  stats.hiddenNodes = st ? report.hiddenNodes : 0;
  stats.outlineWindows = report.windows;
  stats.separabilityMin = report.separabilityMin;
  stats.separabilityMean = report.separabilityMean;
  stats.us.visibility = since(t);
  return static_cast<bool>(st);
}

const std::vector<cv::Vec3i>& EngineImpl::drawnTriangles() const {
  const bool shown = config_.visibility && visibility_.ready() &&
                     !visibility_.drawnTriangles().empty() &&
                     visibility_.hiddenNodes().size() == mesh_.size();
  return shown ? visibility_.drawnTriangles() : mesh_.triangles;
}

const std::vector<uint8_t>& EngineImpl::hiddenNodes() const {
  static const std::vector<uint8_t> kNone;
  return &drawnTriangles() == &mesh_.triangles ? kNone : visibility_.hiddenNodes();
}

bool EngineImpl::updateOccluder(const FrameView& frame, FrameStats& stats) {
  if (!config_.occluderMask || config_.tracker != TrackerKind::Dense || !occluder_.ready()) {
    occluder_.clear();
    visibility_.keepUnder(cv::Mat1b(), cv::Rect());
    return false;
  }
  const Clock::time_point t = Clock::now();
  const OutlierMap& o = registrar_.outliers();
  OccluderReport report;
  const Status st = occluder_.update(frame, positions_, mesh_.triangles, o.mask, o.box, report);
  if (!st) stats.warning += (stats.warning.empty() ? "" : "; ") + st.message();
  stats.occluderPixels = report.pixels;
  stats.us.visibility += since(t);
  // The cut keeps the mesh under the occluder: the surface is still there behind it.
  visibility_.keepUnder(occluder_.mask(), occluder_.box());
  return !occluder_.empty();
}

void EngineImpl::remapNodes(const std::vector<int>& source) {
  const size_t n = source.size();
  // Their nodes are the key mesh's; an edited mesh has the cut's outline.
  outlineSnap_.reset();
  outlineMatte_.forgetNodes();
  std::vector<uint8_t> stable(n, 1), flags(n, kStable), trackable(n, 0);
  std::vector<cv::Point2f> fresh;
  std::vector<size_t> freshIndex;
  for (size_t i = 0; i < n; ++i) {
    const int s = source[i];
    if (s >= 0 && static_cast<size_t>(s) < stable_.size()) {
      stable[i] = stable_[s];
      flags[i] = static_cast<size_t>(s) < flags_.size() ? flags_[s] : uint8_t{kStable};
      trackable[i] = static_cast<size_t>(s) < trackable_.size() ? trackable_[s] : 0;
    } else {
      fresh.push_back(positions_[i]);
      freshIndex.push_back(i);
    }
  }
  if (config_.tracker == TrackerKind::Lk) {
    // New nodes: can LK track them at all, judged on this frame as at the key frame, over the
    // new mesh.
    tracker_.restrictTo(positions_, mesh_.triangles);
    const std::vector<uint8_t> freshTrackable = tracker_.trackable(fresh);
    for (size_t k = 0; k < freshIndex.size(); ++k) trackable[freshIndex[k]] = freshTrackable[k];
  } else {
    std::vector<cv::Point2f> velocity(n, cv::Point2f(0.f, 0.f));
    for (size_t i = 0; i < n; ++i)
      if (source[i] >= 0 && static_cast<size_t>(source[i]) < velocity_.size())
        velocity[i] = velocity_[source[i]];
    velocity_.swap(velocity);
    registrar_.setMesh(mesh_.positions, mesh_.triangles, source);
  }
  stable_.swap(stable);
  flags_.swap(flags);
  trackable_.swap(trackable);
  meshChanged();
  if (config_.tracker == TrackerKind::Lk)
    anchor_.setMesh(mesh_.positions, mesh_.onBoundary, mesh_.triangles);
}

void EngineImpl::meshChanged() {
  sharedTopology_.reset();
  rings_ = mesh_.oneRings();
  keyArea_ = meshArea(mesh_.positions, mesh_.triangles);
  keyAreas_.resize(mesh_.triangles.size());
  for (size_t t = 0; t < mesh_.triangles.size(); ++t)
    keyAreas_[t] = Mesh::signedArea(mesh_.positions, mesh_.triangles[t]);
  stabilizer_.setMesh(mesh_.triangles, rings_, keyAreas_, mesh_.onBoundary, flags_);
  if (frameSpring_.ready()) frameSpring_.setMesh(mesh_);
}

void EngineImpl::anchorNodes(const cv::Mat1b& luma, std::vector<cv::Point2f>& positions) {
  const std::vector<cv::Point2f> before = positions;
  anchor_.refine(luma, positions);
  // A correction that folds a triangle is not trusted: its nodes keep the repaired position.
  // Putting them back can fold a neighbour whose other nodes moved, so repeat until none folds
  // (at worst every node is back where the stabiliser left it, which folded nothing).
  for (bool undone = true; undone;) {
    undone = false;
    for (size_t t = 0; t < mesh_.triangles.size(); ++t) {
      const cv::Vec3i& tri = mesh_.triangles[t];
      if (Mesh::signedArea(positions, tri) > 0.1 * keyAreas_[t]) continue;
      for (int k = 0; k < 3; ++k) {
        undone = undone || positions[tri[k]] != before[tri[k]];
        positions[tri[k]] = before[tri[k]];
      }
    }
  }
}

bool EngineImpl::springFrame(const FrameView& frame, FrameStats& stats) {
  if (!config_.springPerFrame || !frameSpring_.ready()) return false;
  const Clock::time_point t = Clock::now();
  const cv::Mat1b& luma = lumaOf(frame);
  // The region's coverage as the last frame showed it: this frame's is known only after the warp.
  const UvMap& cover = currentMap_.empty() ? keyMap_ : currentMap_;
  const Status st = frameSpring_.solve(luma, cover.coverage, cover.box, positions_, stable_);
  // A deferred frame is drawn from the smoothed coordinates (outputHeld builds that map): this
  // frame's own map would only be warped for its coverage, which is the key map's (writeMap
  // keeps it), so that warp takes the key map and no map is filled here.
  const bool ownMap = st && !deferRender_;
  if (ownMap) buildFrameMap(frameSpring_.v());
  stats.us.spring = since(t);
  return ownMap;
}

void EngineImpl::buildFrameMap(const std::vector<cv::Vec2d>& v) {
  SpringLattice lattice;
  frameSpring_.fineFor(v, lattice);
  frameMap_.box = keyMap_.box;
  frameMap_.coverage = keyMap_.coverage;
  SpringMapper::writeMap(lattice, keyMap_.placementCentre, placementOf(config_, texelScale()),
                         frameMap_);
}

void EngineImpl::processDelayed(FrameView& frame, FrameStats& stats) {
  FrameHold incoming;
  incoming.store(frame);
  job_ = Job();
  deferRender_ = true;
  runFrame(frame, stats);
  deferRender_ = false;
  const uint64_t index = stats.frameIndex;
  stats.modified = false;
  stats.outputFrame = -1;
  if (held_.matches(frame)) outputHeld(frame, stats, true);
  before_ = std::move(heldJob_);
  heldJob_ = std::move(job_);
  heldJob_.index = index;
  held_ = std::move(incoming);
  heldIndex_ = index;
}

FrameStats EngineImpl::flush(FrameView& frame) {
  FrameStats stats;
  stats.state = state_;
  stats.frameIndex = frameIndex_;
  if (!frame.valid() || !held_.matches(frame)) return stats;
  try {
    outputHeld(frame, stats, false);
  } catch (const cv::Exception& e) {
    stats.event = FrameEvent::Error;
    stats.message = std::string("OpenCV error: ") + e.what();
  }
  held_.clear();
  heldJob_ = Job();
  before_ = Job();
  return stats;
}

void EngineImpl::outputHeld(FrameView& out, FrameStats& stats, bool haveNext) {
  stats.outputFrame = static_cast<int64_t>(heldIndex_);
  const Job& j = heldJob_;
  if (!j.rendered) {
    held_.copyTo(out);
    return;
  }
  const Clock::time_point t = Clock::now();
  // X(t) += w/2 (X(t-1) - 2 X(t) + X(t+1)); a missing neighbour (the first or last tracked
  // frame of a key frame) counts as X(t) itself.
  const double w = 0.5 * config_.temporalSmoothing;
  auto same = [&](const Job& o) { return o.rendered && o.epoch == j.epoch; };
  const Job* prev = same(before_) ? &before_ : nullptr;
  const Job* next = haveNext && same(job_) ? &job_ : nullptr;
  std::vector<cv::Vec2d> v = j.v;
  for (size_t i = 0; i < v.size(); ++i) {
    const cv::Vec2d a = prev && prev->v.size() == v.size() ? prev->v[i] : j.v[i];
    const cv::Vec2d b = next && next->v.size() == v.size() ? next->v[i] : j.v[i];
    v[i] += w * (a - 2.0 * j.v[i] + b);
  }
  // The nodes: their neighbours in time by identity (visibility edits renumber nodes).
  auto nodesOf = [](const Job* o) {
    NodeFrame f;
    if (o) f.positions = &o->positions, f.ids = &o->ids, f.global = o->global;
    f.hasGlobal = o && o->hasGlobal;
    return f;
  };
  const NodeFrame pf = nodesOf(prev), cf = nodesOf(&j), nf = nodesOf(next);
  std::vector<cv::Point2f>& p = smoothedNodes_;
  nodeFilter_.smooth(prev ? &pf : nullptr, cf, next ? &nf : nullptr, j.keyPositions,
                     config_.temporalSmoothing, config_.nodeSmoothing, p);
  buildFrameMap(v);
  UvMap map;
  warper_.warp(frameMap_, j.keyPositions, p, j.triangles, size_, map, j.map.box);
  // The coverage stays the one solved for that frame (outline, visibility cut).
  cv::Mat1b coverage(map.box.size(), uchar(0));
  const cv::Rect both = map.box & j.map.box;
  if (!both.empty()) j.map.coverage(both - j.map.box.tl()).copyTo(coverage(both - map.box.tl()));
  map.coverage = coverage;
  stats.us.spring += since(t);
  FrameView hv = held_.view();
  renderAt(hv, stats, map, p, j.triangles, nullptr);  // the held frame: its luma is not kept
  held_.copyTo(out);
}

const UvMap& EngineImpl::keyFrameMap(const FrameView& frame) {
  // Without a cut the tracked frames' outline is the matte's: the key frame's too, so that the
  // outline does not jump at the first tracked frame where the region mask missed the edge.
  if (!config_.outlineMatte || (config_.visibility && visibility_.ready())) return keyMap_;
  currentMap_.box = keyMap_.box;
  currentMap_.uv = keyMap_.uv;  // read only
  currentMap_.placementCentre = keyMap_.placementCentre;
  keyMap_.coverage.copyTo(currentMap_.coverage);
  outlineMatte_.refine(frame, mesh_.positions, mesh_.triangles, currentMap_);
  return currentMap_;
}

void EngineImpl::render(FrameView& frame, FrameStats& stats, const UvMap& map) {
  if (deferRender_) {
    // Recorded: composited when the next frame has been solved (temporal smoothing).
    job_.rendered = true;
    job_.epoch = epoch_;
    job_.v = frameSpring_.ready() ? frameSpring_.v() : std::vector<cv::Vec2d>();
    job_.positions = positions_;
    job_.ids = mesh_.ids;
    job_.keyPositions = mesh_.positions;
    job_.hasGlobal = NodeTimeFilter::fitGlobal(job_.keyPositions, job_.positions, job_.global);
    job_.triangles = drawnTriangles();
    job_.map.box = map.box;
    job_.map.coverage = map.coverage.clone();
    return;
  }
  renderAt(frame, stats, map, positions_, drawnTriangles(),
           frameLuma_.empty() ? nullptr : &frameLuma_);
}

const cv::Mat1b& EngineImpl::lumaOf(const FrameView& frame) {
  if (frameLuma_.empty()) frameLuma_ = FrameLuma::luma(frame, lumaScratch_);
  return frameLuma_;
}

void EngineImpl::renderAt(FrameView& frame, FrameStats& stats, const UvMap& map,
                          const std::vector<cv::Point2f>& positions,
                          const std::vector<cv::Vec3i>& triangles, const cv::Mat1b* luma) {
  const Clock::time_point t = Clock::now();
  compositor_.composite(map, texture_, compositeOptions(config_), frame, luma);
  stats.us.composite = since(t);
  stats.modified = true;
  if (config_.debugOverlay) {
    if (spring_ && drawNormals_) {
      const NormalField& n = spring_->normals();
      DebugOverlay::drawNormals(frame, n.normals(), n.box(), std::max(8, scale_.spacing / 2));
    }
    if (positions.size() == stable_.size())
      DebugOverlay::draw(frame, positions, triangles, stable_, mesh_.onBoundary);
  }
}

void EngineImpl::capture(MeshFrame& out) {
  out = MeshFrame();
  out.tracked = lastTracked_ && state_ == EngineState::Tracking;
  if (!out.tracked) return;
  if (!sharedTopology_) {
    auto topology = std::make_shared<MeshTopology>();
    topology->keyPositions = mesh_.positions;
    topology->triangles = mesh_.triangles;
    topology->ids = mesh_.ids;
    topology->onBoundary = mesh_.onBoundary;
    sharedTopology_ = std::move(topology);
  }
  if (!sharedKeyMap_) sharedKeyMap_ = std::make_shared<const UvMap>(keyMap_);
  out.generation = generation_;
  out.topology = sharedTopology_;
  out.keyMap = sharedKeyMap_;
  out.positions = positions_;
  out.stable = stable_;
  if (&drawnTriangles() != &mesh_.triangles) out.drawn = drawnTriangles();
  if (lastCut_) {
    // The cut's coverage is only valid until the next frame: keep a copy of its box.
    UvMap crop;
    crop.box = visibility_.coverageBox() & cv::Rect(cv::Point(), size_);
    crop.coverage.create(crop.box.size());
    visibility_.applyCoverage(crop);
    out.coverageBox = crop.box;
    out.coverage = crop.coverage;
  }
  if (!occluder_.empty()) {
    out.occluderBox = occluder_.box();
    out.occluder = occluder_.mask().clone();
  }
}

void EngineImpl::warpState(const MeshFrame& state, cv::Size size, UvMap& out) {
  out = UvMap();
  if (!state.tracked || !state.topology || !state.keyMap) return;
  const MeshTopology& topology = *state.topology;
  const bool matte = state.coverage.empty() && config_.outlineMatte;
  warper_.warp(*state.keyMap, topology.keyPositions, state.positions,
               state.drawn.empty() ? topology.triangles : state.drawn, size, out,
               !state.coverage.empty() ? state.coverageBox
               : matte                 ? outlineMatte_.box(state.positions, size)
                                       : cv::Rect());
}

void EngineImpl::matteState(const FrameView& frame, const MeshFrame& state, UvMap& map) {
  if (!state.coverage.empty() || !config_.outlineMatte || !state.topology) return;
  outlineMatte_.refine(frame, state.positions,
                       state.drawn.empty() ? state.topology->triangles : state.drawn, map);
}

void EngineImpl::applyCut(const MeshFrame& state, UvMap& map) {
  if (map.empty()) return;
  if (!state.coverage.empty()) {
    map.coverage.setTo(0);
    const cv::Rect common = map.box & state.coverageBox;
    if (!common.empty())
      state.coverage(common - state.coverageBox.tl()).copyTo(map.coverage(common - map.box.tl()));
  }
  // What was in front of the surface stays untouched.
  OccluderMask::leaveUntouched(map.coverage, map.box, state.occluder, state.occluderBox);
}

void EngineImpl::compositeMap(FrameView& frame, const UvMap& map, FrameStats& stats) {
  const Clock::time_point c = Clock::now();
  if (!map.empty()) compositor_.composite(map, texture_, compositeOptions(config_), frame);
  stats.us.composite = since(c);
  stats.modified = true;
}

void EngineImpl::renderState(FrameView& frame, const MeshFrame& state, FrameStats& stats) {
  if (!state.tracked) return;
  const Clock::time_point t = Clock::now();
  warpState(state, cv::Size(frame.width, frame.height), currentMap_);
  matteState(frame, state, currentMap_);
  applyCut(state, currentMap_);
  stats.us.warp = since(t);
  compositeMap(frame, currentMap_, stats);
}

void EngineImpl::enterLost(FrameStats& stats, const char* why) {
  state_ = EngineState::Lost;
  lostAt_ = stats.frameIndex;
  stats.event = FrameEvent::TrackingLost;
  stats.message = why;
  occluder_.clear();
}

bool EngineImpl::tryRecover(FrameView& frame, FrameStats& stats) {
  const Clock::time_point start = Clock::now();
  const cv::Mat1b& luma = lumaOf(frame);
  const uint64_t lostFor = stats.frameIndex - lostAt_;
  const uint64_t interval = static_cast<uint64_t>(config_.reacquireInterval);
  // Where it was lost first (a hand passing), then where the key frame's features say it is.
  // Only the key frame's appearance counts: the last frame's may be what replaced the surface.
  std::vector<cv::Point2f> guess = positions_;
  RegistrationResult r;
  auto found = [&]() {
    return registerDense(luma, guess, stats, r) && r.keyInlierFraction >= kRecoverFraction &&
           r.correlation >= kRecoverCorrelation && r.visibleFraction >= kRecoverFraction &&
           plausible(guess);
  };
  bool ok = found();
  cv::Matx33d h;
  if (!ok && lostFor % interval == 0 && keyMatcher_.match(luma, h)) {
    cv::perspectiveTransform(mesh_.positions, guess, h);
    ok = found();
  }
  if (!ok) registrar_.resetAppearance();  // the failed fits leave nothing worth keeping
  stats.us.recover = since(start);
  if (ok) {
    positions_.swap(guess);
    velocity_.assign(positions_.size(), cv::Point2f(0.f, 0.f));
    state_ = EngineState::Tracking;
    stats.event = FrameEvent::Reacquired;
    visibility_.showAll();  // what was hidden where it was lost may be in view again
    finishFrame(frame, stats);
    return true;
  }
  // A new key frame is the last resort: the texture then starts again at a new place.
  return config_.rekeyAfter == 0 || lostFor < static_cast<uint64_t>(config_.rekeyAfter);
}

void EngineImpl::tryReacquire(FrameView& frame, FrameStats& stats) {
  if ((stats.frameIndex - lostAt_) % static_cast<uint64_t>(config_.reacquireInterval) != 0) return;
  cv::Mat1b region;
  Status st;
  if (config_.regionSource == RegionSource::Color) {
    st = ColorRegion::select(FrameLuma::toBgr(frame), config_.regionColor, config_.regionTolerance,
                             region);
  } else {
    // Mask and rectangle sources: look again where the region was last seen.
    const int gx = lastBox_.width / 4 + 8, gy = lastBox_.height / 4 + 8;
    const cv::Rect r =
        (lastBox_ + cv::Size(2 * gx, 2 * gy) - cv::Point(gx, gy)) & cv::Rect(cv::Point(), size_);
    st = RectRegion::select(FrameLuma::toBgr(frame), RectI{r.x, r.y, r.width, r.height}, region);
  }
  if (!st) return;
  // Accept only a region that looks like the one we lost, so that GrabCut on empty background
  // does not retexture the wrong thing.
  const cv::Mat hist = KeyFrameBuilder::chromaHistogram(frame, region);
  if (!keyHistogram_.empty() &&
      cv::compareHist(hist, keyHistogram_, cv::HISTCMP_BHATTACHARYYA) > 0.5)
    return;
  startKeyFrame(frame, stats, &region);
}

}  // namespace retexture
