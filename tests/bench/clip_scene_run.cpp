// SPDX-License-Identifier: GPL-3.0-or-later
// ClipSceneRun: render, two ClipRetexturer runs (coarse and fine code), decode and measure.
#include "clip_scene_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "engine_method.hpp"
#include "generator/scene_renderer.hpp"
#include "mat_clip.hpp"
#include "metrics/code_decoder.hpp"
#include "metrics/coordinate_texture.hpp"
#include "metrics/drift_meter.hpp"
#include "metrics/surface_lookup.hpp"
#include "metrics/temp_dir.hpp"

namespace retexture::bench {
namespace {

using Clock = std::chrono::steady_clock;
const double kNan = std::numeric_limits<double>::quiet_NaN();

double msSince(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

double quantile(std::vector<float>& v, double q) {
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// Drift of the surface the key frame never saw, against what the extra key frame showed there.
class ExtraSurfaceDrift {
 public:
  void setKey(const synth::ClipFrame& key) { seen_.build(key.gt, key.mask, key.gt); }
  void setExtraKey(const synth::ClipFrame& truth, const metrics::DecodedFrame& decoded) {
    cv::Mat1b use;
    cv::bitwise_and(truth.mask, decoded.valid, use);
    reference_.build(truth.gt, use, decoded.coord);
  }
  void add(const synth::ClipFrame& truth, const metrics::DecodedFrame& decoded) {
    if (reference_.empty()) return;
    std::vector<float> drift;
    cv::Vec2f ref, unused;
    for (int y = 0; y < truth.mask.rows; ++y)
      for (int x = 0; x < truth.mask.cols; ++x) {
        if (!truth.mask(y, x) || !decoded.valid(y, x)) continue;
        const cv::Vec2f st = truth.gt(y, x);
        if (seen_.lookup(st, unused) || !reference_.lookup(st, ref)) continue;
        drift.push_back(static_cast<float>(cv::norm(decoded.coord(y, x) - ref)));
      }
    if (drift.size() < size_t(metrics::FrameMetrics::kMinPixels)) return;
    median_ += quantile(drift, 0.5);
    p90_ += quantile(drift, 0.9);
    ++frames_;
  }
  void summarise(ClipSceneResult& r) const {
    r.extraFrames = frames_;
    r.extraDriftMedian = frames_ ? median_ / frames_ : kNan;
    r.extraDriftP90 = frames_ ? p90_ / frames_ : kNan;
  }

 private:
  metrics::SurfaceLookup seen_, reference_;
  double median_ = 0, p90_ = 0;
  int frames_ = 0;
};

// Mean of a jitter field over both passes' frames, and its value at key-1 and key+1.
void jitterOf(const ClipSceneResult& r, double metrics::FrameMetrics::*field, double& mean,
              double& before, double& after) {
  double sum = 0;
  int n = 0;
  auto take = [&](const std::vector<metrics::FrameMetrics>& frames) {
    for (size_t i = 1; i < frames.size(); ++i)
      if (std::isfinite(frames[i].*field)) sum += frames[i].*field, ++n;
  };
  take(r.forward.frames);
  take(r.backward.frames);
  mean = n ? sum / n : kNan;
  after = r.forward.frames.size() > 1 ? r.forward.frames[1].*field : kNan;
  before = r.backward.frames.size() > 1 ? r.backward.frames[1].*field : kNan;
}

void summarise(const metrics::DriftMeter& fwd, const metrics::DriftMeter& bwd, ClipSceneResult& r) {
  r.forward = fwd.summary();
  r.backward = bwd.summary();
  double iou = 0;
  int ni = 0;
  r.iouMin = 1.0;
  auto take = [&](const std::vector<metrics::FrameMetrics>& frames, size_t from) {
    for (size_t i = from; i < frames.size(); ++i) {
      iou += frames[i].iou, ++ni;
      r.iouMin = std::min(r.iouMin, frames[i].iou);
    }
  };
  take(r.forward.frames, 0);
  take(r.backward.frames, 1);
  r.iouMean = ni ? iou / ni : kNan;
  using F = metrics::FrameMetrics;
  jitterOf(r, &F::jitter, r.jitterMean, r.jitterBefore, r.jitterAfter);
  jitterOf(r, &F::jitterSmooth, r.jitterSmoothMean, r.jitterSmoothBefore, r.jitterSmoothAfter);
}

}  // namespace

double excessJitter(double jitter, double floor) {
  return std::sqrt(std::max(0.0, jitter * jitter - floor * floor));
}

ClipSceneResult ClipSceneRun::run() {
  ClipSceneResult r;
  const synth::SceneConfig& scene = options_.scene;
  const uint64_t n = static_cast<uint64_t>(scene.frames), key = options_.keyFrame;
  if (key >= n) {
    r.error = "key frame beyond the clip";
    return r;
  }
  synth::SceneRenderer renderer(scene);
  const bool reversed = options_.reversed;
  auto frameAt = [&](uint64_t i) {
    return renderer.render(static_cast<int>(reversed ? n - 1 - i : i));
  };
  const cv::Size size(scene.width, scene.height);
  metrics::CoordinateTexture texture(metrics::CoordinateTexture::sizeFor(size));
  metrics::TempDir tmp;
  metrics::MethodContext ctx;
  ctx.texture = &texture;
  ctx.coarsePath = tmp.file("coarse.png");
  ctx.finePath = tmp.file("fine.png");
  ctx.maskPath = tmp.file("key_mask.png");
  ctx.size = size;
  if (Status st = texture.write(ctx.coarsePath, ctx.finePath); !st) {
    r.error = st.message();
    return r;
  }
  MatClip clip;
  clip.input.resize(n);
  ClipConfig config;
  for (uint64_t i = 0; i < n; ++i) {
    synth::ClipFrame f = frameAt(i);
    clip.input[i] = f.image;
    if (i == key) cv::imwrite(ctx.maskPath, f.mask);
    for (uint64_t k : options_.extraKeys)
      if (k == i) {
        config.extraKeys.push_back({k, tmp.file("extra_" + std::to_string(k) + ".png")});
        cv::imwrite(config.extraKeys.back().maskPath, f.mask);
      }
  }
  config.engine = EngineMethod::benchConfig(ctx, ctx.coarsePath);
  config.engine.keyFrame = key;
  if (options_.tweak) options_.tweak(config);

  // Coarse run, timed by pass.
  clip.keep = options_.measure;
  ClipRetexturer coarse(config);
  double renderStart = -1;
  const Clock::time_point t0 = Clock::now();
  const std::clock_t c0 = std::clock();
  Status st = coarse.run(clip, clip, [&](const ClipProgress& p) {
    if (p.pass == ClipPass::Render && renderStart < 0) renderStart = msSince(t0);
    return true;
  });
  const double total = msSince(t0);
  r.cpuMs = 1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC / n;
  if (!st) {
    r.error = st.message();
    return r;
  }
  // The first render callback comes after frame 0's render: count that one as rendering.
  const double perRender = (total - renderStart) / std::max<double>(1, n - 1);
  r.trackMs = (renderStart - perRender) / n;
  r.renderMs = perRender;
  for (const FrameStats& s : coarse.stats()) r.untrackedFrames += s.state != EngineState::Tracking;
  if (!options_.measure) return r;

  std::vector<cv::Mat3b> coarseOut = std::move(clip.output);
  clip.output.clear();
  config.engine.texturePath = ctx.finePath;
  ClipRetexturer fine(config);
  st = fine.run(clip, clip);
  if (!st) {
    r.error = st.message();
    return r;
  }
  const metrics::CodeDecoder decoder(texture.size());
  auto decode = [&](uint64_t i) { return decoder.decode(coarseOut[i], clip.output[i]); };
  ExtraSurfaceDrift extra;
  if (!options_.extraKeys.empty()) {
    extra.setKey(frameAt(key));
    const uint64_t k2 = options_.extraKeys.back();
    extra.setExtraKey(frameAt(k2), decode(k2));
  }
  metrics::DriftMeter fwd, bwd;
  for (uint64_t i = key; i < n; ++i) {
    const synth::ClipFrame truth = frameAt(i);
    const metrics::DecodedFrame d = decode(i);
    fwd.add(truth, d);
    extra.add(truth, d);
    if (i == key) bwd.add(truth, d);
  }
  for (uint64_t i = key; i-- > 0;) {
    const synth::ClipFrame truth = frameAt(i);
    const metrics::DecodedFrame d = decode(i);
    bwd.add(truth, d);
    extra.add(truth, d);
  }
  summarise(fwd, bwd, r);
  extra.summarise(r);
  return r;
}

}  // namespace retexture::bench
