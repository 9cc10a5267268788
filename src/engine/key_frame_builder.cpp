// SPDX-License-Identifier: GPL-3.0-or-later
// KeyFrameBuilder: the heavy part of a key frame, on whichever thread runs it.
#include "engine/key_frame_builder.hpp"

#include <chrono>
#include <new>
#include <opencv2/imgproc.hpp>

#include "region/color_region.hpp"
#include "region/rect_region.hpp"
#include "region/region_mask.hpp"
#include "render/frame_luma.hpp"
#include "render/swatch_synthesizer.hpp"
#include "visibility/feather.hpp"

namespace retexture {
namespace {

using Clock = std::chrono::steady_clock;

int64_t since(Clock::time_point start) {
  return std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start).count();
}

void addWarning(std::string& to, const std::string& what) {
  to += (to.empty() ? "" : "; ") + what;
}

// The texture a swatch must be synthesized to for this map: as far as the region's coordinates
// reach (with Repeat, their extent, since the texture tiles; otherwise [0, the largest]), from
// 128 px (two patches) to `cap` a side.
cv::Size coverSize(const UvMap& map, bool repeat, int cap) {
  cv::Vec2f lo(1e9f, 1e9f), hi(-1e9f, -1e9f);
  for (int y = 0; y < map.uv.rows; ++y) {
    const cv::Vec2f* uv = map.uv[y];
    const uint8_t* in = map.coverage[y];
    for (int x = 0; x < map.uv.cols; ++x) {
      if (!in[x]) continue;
      for (int k = 0; k < 2; ++k)
        lo[k] = std::min(lo[k], uv[x][k]), hi[k] = std::max(hi[k], uv[x][k]);
    }
  }
  int side[2] = {128, 128};
  for (int k = 0; k < 2 && lo[k] <= hi[k]; ++k) {
    const double reach = repeat ? hi[k] - lo[k] : std::max(hi[k], hi[k] - lo[k]);
    side[k] = static_cast<int>(std::clamp(std::ceil(reach) + 2.0, 128.0, double(cap)));
  }
  return cv::Size(side[0], side[1]);
}

// The inputs with the spacing-dependent options and the trackers' first level for this scale.
KeyFrameInputs scaled(const KeyFrameInputs& in, const ProcessingScale& s) {
  KeyFrameInputs out = in;
  out.mesh.spacing = s.spacing;
  out.frameSpring.featureSpacing = 4.0 * s.spacing;  // one feature per 4 x 4 mesh cells
  out.tracker.baseLevel = s.level;
  out.anchor.level = std::max(in.anchor.level, s.level);
  out.visibility.spacing = s.spacing;
  if (in.config.visibility) out.margin = 4 * s.spacing;
  return out;
}

bool cancelled(const std::atomic<bool>* cancel) {
  return cancel && cancel->load(std::memory_order_relaxed);
}

}  // namespace

void KeyFrameBuilder::build(const KeyFrameInputs& in, const FrameView& frame, KeyFrame& out,
                            const std::atomic<bool>* cancel) {
  // The frame path never throws; on a thread of its own an exception would end the process.
  try {
    run(in, frame, out, cancel);
  } catch (const cv::Exception& e) {
    out.status = Status::error(std::string("OpenCV error: ") + e.what(), StatusCode::Internal);
    out.failure = FrameEvent::Error;
  } catch (const std::bad_alloc&) {
    out.status = Status::error("out of memory", StatusCode::Internal);
    out.failure = FrameEvent::Error;
  } catch (const std::exception& e) {
    out.status = Status::error(std::string("key frame: ") + e.what(), StatusCode::Internal);
    out.failure = FrameEvent::Error;
  }
}

void KeyFrameBuilder::run(const KeyFrameInputs& full, const FrameView& frame, KeyFrame& out,
                          const std::atomic<bool>* cancel) {
  const Clock::time_point start = Clock::now();
  out.failure = FrameEvent::Error;
  if (full.region.empty()) {
    bool isError = false;
    out.status = selectRegion(full, frame, out.region, &out.warning, &isError);
    if (!out.status) {
      out.failure = isError ? FrameEvent::Error : FrameEvent::EmptyRegion;
      return;
    }
  } else {
    out.region = full.region;
  }
  out.scale = ProcessingScale::of(out.region, full.config);
  const KeyFrameInputs in = scaled(full, out.scale);
  out.tracker = NodeTracker(in.tracker);
  out.anchor.setOptions(in.anchor);
  out.visibility.setOptions(in.visibility);
  if (cancelled(cancel)) {
    out.status = Status::error("key frame cancelled");
    return;
  }
  cv::Mat1b scratch;
  const cv::Mat1b luma = FrameLuma::luma(frame, scratch);
  out.status = mapRegion(in, luma, out);
  if (!out.status) return;
  if (cancelled(cancel)) {
    out.status = Status::error("key frame cancelled");
    return;
  }
  learn(in, frame, luma, out);
  out.failure = FrameEvent::None;
  out.us.init = since(start);
}

Status KeyFrameBuilder::selectRegion(const KeyFrameInputs& in, const FrameView& frame,
                                     cv::Mat1b& region, std::string* warning, bool* isError) {
  *isError = false;
  const EngineConfig& c = in.config;
  const cv::Size size(frame.width, frame.height);
  switch (c.regionSource) {
    case RegionSource::Mask:
      if (in.rawMask.size() != size && !c.scaleMismatchedMask) *isError = true;
      return RegionMask::prepare(in.rawMask, size, c.scaleMismatchedMask, region, warning);
    case RegionSource::Rect:
      return RectRegion::select(FrameLuma::toBgr(frame), c.regionRect, region, warning);
    case RegionSource::Color:
      return ColorRegion::select(FrameLuma::toBgr(frame), c.regionColor, c.regionTolerance, region,
                                 warning);
    case RegionSource::None:
      break;
  }
  *isError = true;
  return Status::error("no region: set one of region-mask, region-rect or region-color");
}

Status KeyFrameBuilder::mapRegion(const KeyFrameInputs& in, const cv::Mat1b& luma, KeyFrame& out) {
  const EngineConfig& c = in.config;
  out.failure = FrameEvent::EmptyRegion;
  Status st = MeshBuilder(in.mesh).build(luma, out.region, out.mesh);
  if (!st) return st;
  const Clock::time_point mapStart = Clock::now();
  if (c.mapping == MappingKind::Spring) {
    out.spring = std::make_unique<SpringMapper>(in.spring, in.poisson);
    st = out.spring->compute(luma, out.region, out.mesh, out.map, nullptr, in.margin);
  } else {
    st = PoissonMapper(in.poisson).compute(luma, out.region, out.mesh, out.map, nullptr, in.margin);
  }
  out.us.mapping = since(mapStart);
  // Anti-aliased outline: the region's staircase feathered across its edge, as the cut's is.
  if (st) st = Feather().apply(out.map.coverage, out.map.coverage);
  if (!st) return st;
  if (!in.swatch.empty()) {
    const Clock::time_point t = Clock::now();
    out.synthesized = in.synthesized;
    st = synthesize(in.swatch, c, out.map, in.haveTexture, out.synthesized, out.texture,
                    &out.newTexture);
    out.us.synthesis = since(t);
    if (!st) {
      out.failure = FrameEvent::Error;
      return st;
    }
  }
  if (in.uvTransform != cv::Matx23d(1, 0, 0, 0, 1, 0)) {
    cv::transform(out.map.uv, out.map.uv, in.uvTransform);
    cv::transform(out.mesh.uvs, out.mesh.uvs, in.uvTransform);
  }
  return Status::success();
}

void KeyFrameBuilder::learn(const KeyFrameInputs& in, const FrameView& frame, const cv::Mat1b& luma,
                            KeyFrame& out) {
  const EngineConfig& c = in.config;
  const cv::Mat1b& region = out.region;
  if (out.spring && c.springPerFrame) {
    const Status fs = out.frameSpring.setKey(out.spring->lattice(), out.spring->normals().light(),
                                             luma, region, out.mesh, in.frameSpring);
    if (!fs)
      addWarning(out.warning,
                 std::string("spring per frame off for this key frame: ") + fs.message());
  }
  const bool lk = c.tracker == TrackerKind::Lk;
  if (lk)
    out.anchor.setKey(luma, region, out.mesh.positions, out.mesh.onBoundary, out.mesh.triangles);
  if (lk && c.outlineSnap) out.outlineSnap.setKey(luma, out.mesh.positions, out.mesh.triangles);
  if (c.visibility) {
    const Status learnt = out.visibility.learn(frame, region);
    if (!learnt)
      addWarning(out.warning,
                 std::string("visibility off for this key frame: ") + learnt.message());
  }
  if (const Status learnt = out.occluder.learn(frame, region); !learnt)
    addWarning(out.warning, learnt.message());
  out.box = cv::boundingRect(region);
  out.histogram = chromaHistogram(frame, region);
  if (lk) {
    PatchSampler::sampleAll(frame, out.mesh.positions, out.patches);
    out.tracker.reset();
    out.tracker.pushFrame(luma);
    out.tracker.reserve();
    out.trackable = out.tracker.trackable(out.mesh.positions);
    out.tracker.restrictTo(out.mesh.positions, out.mesh.triangles);
  }
  if (!lk || in.catchUp) setDenseKey(in, luma, out);
}

void KeyFrameBuilder::setDenseKey(const KeyFrameInputs& in, const cv::Mat1b& luma, KeyFrame& out) {
  RegistrationOptions o;
  o.highPassSigma = in.config.trackHighPass;
  o.finestLevel = std::min(out.scale.level, o.levels - 1);
  out.registrar.setOptions(o);
  out.registrar.setKey(luma, out.region, out.mesh.positions, out.mesh.triangles);
  out.keyMatcher.setKey(luma, out.region);
}

void KeyFrameBuilder::catchUp(const KeyFrameInputs& in, const cv::Mat1b& luma, uint64_t index,
                              KeyFrame& out) {
  if (!out.registrar.ready()) return;
  try {
    // From the last caught-up frame (a few frames back), or from the key frame.
    std::vector<cv::Point2f> p = out.caughtUp ? out.caughtUpPositions : out.mesh.positions;
    bool found = registered(in, luma, out, p);
    cv::Matx33d h;
    if (!found && !out.caughtUp && out.keyMatcher.match(luma, h)) {
      cv::perspectiveTransform(out.mesh.positions, p, h);
      found = registered(in, luma, out, p);
    }
    if (!found) {
      if (!out.caughtUp) out.registrar.resetAppearance();
      return;  // an earlier caught-up frame stays
    }
    if (in.config.tracker == TrackerKind::Lk) {
      out.tracker.reset();
      out.tracker.pushFrame(luma);
      out.tracker.restrictTo(p, out.mesh.triangles);
    }
    out.caughtUpPositions.swap(p);
    out.caughtUpFrame = index;
    out.caughtUp = true;
  } catch (const cv::Exception&) {
    out.caughtUp = false;  // the streaming thread registers its frame instead
  } catch (const std::bad_alloc&) {
    out.caughtUp = false;
  }
}

bool KeyFrameBuilder::registered(const KeyFrameInputs& in, const cv::Mat1b& luma, KeyFrame& out,
                                 std::vector<cv::Point2f>& positions) {
  // As the engine's per-frame registration: the pyramid over the mesh's box and the reach.
  const RegistrationOptions& o = out.registrar.options();
  const int reach = static_cast<int>(o.searchRadius) + (2 << o.levels);
  const cv::Rect box = cv::boundingRect(positions);
  BoxPyramid pyramid;
  out.registrar.buildPyramid(
      luma, cv::Rect(box.x - reach, box.y - reach, box.width + 2 * reach, box.height + 2 * reach),
      pyramid);
  const RegistrationResult r = out.registrar.run(pyramid, positions);
  if (!r.solved || r.visibleFraction < in.minVisible ||
      r.inlierFraction < in.config.minTrackedFraction)
    return false;
  double area = 0.0, keyArea = 0.0;
  for (const cv::Vec3i& t : out.mesh.triangles) {
    area += Mesh::signedArea(positions, t);
    keyArea += Mesh::signedArea(out.mesh.positions, t);
  }
  return area > 0.2 * keyArea && area < 5.0 * keyArea;  // as EngineImpl::plausible
}

Status KeyFrameBuilder::synthesize(const cv::Mat3b& swatch, const EngineConfig& config,
                                   const UvMap& map, bool have, SwatchKey& key, Texture& texture,
                                   bool* made) {
  if (made) *made = false;
  const bool repeat = config.textureWrap == TextureWrap::Repeat;
  const SwatchKey want{coverSize(map, repeat, config.swatchMaxSize), config.swatchSeed, repeat};
  if (want == key && have) return Status::success();  // it would be the same
  SwatchOptions options;
  options.seed = config.swatchSeed;
  options.tileable = repeat;
  cv::Mat3b made3;
  Status st = SwatchSynthesizer(options).synthesize(swatch, want.size, made3);
  if (st) st = texture.fromBgr(made3);
  key = st ? want : SwatchKey{};
  if (made) *made = true;
  return st;
}

cv::Mat KeyFrameBuilder::chromaHistogram(const FrameView& frame, const cv::Mat1b& region) {
  cv::Mat3b ycrcb;
  cv::cvtColor(FrameLuma::toBgr(frame), ycrcb, cv::COLOR_BGR2YCrCb);
  const int channels[] = {1, 2};
  const int bins[] = {32, 32};
  const float range[] = {0, 256};
  const float* ranges[] = {range, range};
  cv::Mat hist;
  cv::calcHist(&ycrcb, 1, channels, region, hist, 2, bins, ranges);
  cv::normalize(hist, hist, 1.0, 0.0, cv::NORM_L1);
  return hist;
}

}  // namespace retexture
