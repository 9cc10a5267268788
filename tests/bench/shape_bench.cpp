// SPDX-License-Identifier: GPL-3.0-or-later
// ShapeBench: key-frame decoding for the distortion, clip runs for drift, 720p timing.
#include "shape_bench.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "retexture/engine.hpp"

#include "generator/scene_renderer.hpp"
#include "metrics/clip_runner.hpp"
#include "metrics/code_decoder.hpp"
#include "metrics/perfect_tracker.hpp"
#include "metrics/temp_dir.hpp"

namespace retexture::bench {

namespace {

// mapping=spring, then the bench's --engine-opt pairs.
EngineMethod::Tweak spring(const EngineOptions& extra) {
  return [extra](EngineConfig& c) {
    c.mapping = MappingKind::Spring;
    extra.apply(c);
  };
}

// Per-frame spring with temporal smoothing w, then the --engine-opt pairs.
EngineMethod::Tweak perFrame(const EngineOptions& extra, double w) {
  return [extra, w](EngineConfig& c) {
    c.mapping = MappingKind::Spring;
    c.springPerFrame = true;
    c.temporalSmoothing = w;
    extra.apply(c);
  };
}

void driftRows(const ShapeBench::Row& row, int frames, uint64_t seed, const EngineOptions& x) {
  for (synth::SceneKind kind : synth::allScenes()) {
    synth::SceneConfig c;
    c.kind = kind, c.seed = seed;
    c.frames = frames > 0 ? frames : synth::sceneFrames(kind);
    metrics::ClipRunner runner(c, true);
    runner.add(std::make_unique<EngineMethod>("poisson"));
    runner.add(std::make_unique<EngineMethod>("spring", spring(x)));
    if (Status st = runner.run(); !st) {
      row(synth::sceneName(kind), "drift run failed: " + st.message(), 0.0);
      continue;
    }
    for (const metrics::MethodResult& m : runner.results())
      row(synth::sceneName(kind),
          "drift median mean px, mapping=" + m.name + (m.error.empty() ? "" : " (" + m.error + ")"),
          m.metrics.driftMedianMean);
  }
}

// Per-frame mode on the low-texture cloth: jitter (frame-to-frame change of a surface point's
// coordinate) without and with the temporal smoothing.
void jitterRows(const ShapeBench::Row& row, int frames, uint64_t seed, const EngineOptions& x) {
  synth::SceneConfig c;
  c.kind = synth::SceneKind::ClothPlain, c.seed = seed;
  c.frames = frames > 0 ? frames : synth::sceneFrames(c.kind);
  metrics::ClipRunner runner(c, true);
  // The metric's own floor: the code texture painted from the ground truth.
  runner.add(std::make_unique<metrics::PerfectTracker>());
  runner.add(std::make_unique<EngineMethod>("spring key frame", spring(x)));
  for (double w : {0.0, 0.1, 0.5, 1.0})
    runner.add(
        std::make_unique<EngineMethod>(cv::format("spring per frame, w=%.1f", w), perFrame(x, w)));
  if (Status st = runner.run(); !st) {
    row("cloth-plain", "jitter run failed: " + st.message(), 0.0);
    return;
  }
  for (const metrics::MethodResult& m : runner.results()) {
    const std::string tag = m.name + (m.error.empty() ? "" : " (" + m.error + ")");
    row("cloth-plain", "jitter mean px, " + tag, m.metrics.jitterMean);
    row("cloth-plain", "jitter (5x5 mean) px, " + tag, m.metrics.jitterSmoothMean);
    row("cloth-plain", "drift median mean px, " + tag, m.metrics.driftMedianMean);
  }
}

void costRows(const ShapeBench::Row& row, uint64_t seed, const EngineOptions& x) {
  for (synth::SceneKind kind : {synth::SceneKind::Cylinder, synth::SceneKind::ClothFabric}) {
    synth::SceneConfig c;
    c.kind = kind, c.width = 1280, c.height = 720, c.frames = 30, c.supersample = 1;
    c.seed = seed;
    metrics::ClipRunner runner(c, false);
    runner.add(std::make_unique<EngineMethod>("poisson"));
    runner.add(std::make_unique<EngineMethod>("spring", spring(x)));
    runner.add(std::make_unique<EngineMethod>("spring per frame, w=0.1", perFrame(x, 0.1)));
    if (Status st = runner.run(); !st) continue;
    const std::string name = std::string(synth::sceneName(kind)) + "-720p";
    for (const metrics::MethodResult& m : runner.results()) {
      row(name, "key-frame mapping ms, " + m.name, m.mappingUs / 1000.0);
      row(name, "per-frame spring ms, " + m.name, m.meanUs.spring / 1000.0);
      row(name, "frame total ms, " + m.name, m.meanUs.total / 1000.0);
    }
  }
}

}  // namespace

metrics::DistortionResult ShapeBench::distortion(synth::SceneKind kind,
                                                 const EngineMethod::Tweak& tweak, uint64_t seed) {
  synth::SceneConfig c;
  c.kind = kind, c.seed = seed, c.frames = 1;
  synth::SceneRenderer renderer(c);
  const synth::ClipFrame frame = renderer.render(0);
  const cv::Size size(c.width, c.height);
  metrics::CoordinateTexture texture(metrics::CoordinateTexture::sizeFor(size));
  metrics::TempDir tmp;
  metrics::MethodContext ctx;
  ctx.texture = &texture;
  ctx.coarsePath = tmp.file("coarse.png");
  ctx.finePath = tmp.file("fine.png");
  ctx.maskPath = tmp.file("key_mask.png");
  ctx.size = size;
  if (!texture.write(ctx.coarsePath, ctx.finePath) || !cv::imwrite(ctx.maskPath, frame.mask))
    return {};
  EngineMethod method("m", tweak);
  if (!method.start(ctx)) return {};
  cv::Mat3b coarse, fine;
  FrameStats stats;
  if (!method.process(frame, coarse, fine, stats)) return {};
  const metrics::CodeDecoder decoder(texture.size());
  return metrics::DistortionMeter(c).measure(frame, decoder.decode(coarse, fine));
}

Status ShapeBench::picture(const std::string& path, uint64_t seed) {
  synth::SceneConfig c;
  c.kind = synth::SceneKind::Cylinder, c.seed = seed, c.frames = 1;
  synth::SceneRenderer renderer(c);
  const synth::ClipFrame frame = renderer.render(0);
  metrics::TempDir tmp;
  cv::Mat3b checker(512, 512);
  for (int y = 0; y < checker.rows; ++y)
    for (int x = 0; x < checker.cols; ++x)
      checker(y, x) = ((x / 16) + (y / 16)) % 2 ? cv::Vec3b(230, 230, 230) : cv::Vec3b(40, 60, 200);
  const std::string texture = tmp.file("checker.png"), mask = tmp.file("mask.png");
  if (!cv::imwrite(texture, checker) || !cv::imwrite(mask, frame.mask))
    return Status::error("cannot write the picture's inputs");
  std::vector<cv::Mat3b> panels;
  for (MappingKind m : {MappingKind::Poisson, MappingKind::Spring}) {
    EngineConfig e;
    e.texturePath = texture;
    e.regionSource = RegionSource::Mask;
    e.regionMaskPath = mask;
    e.mapping = m;
    cv::Mat3b out = frame.image.clone();
    FrameView v = EngineMethod::viewOf(out);
    if (Status st = retextureImage(e, v); !st) return st;
    const cv::Rect box = cv::boundingRect(frame.mask);
    const cv::Rect crop = cv::Rect(box.x - 8, box.y - 8, box.width + 16, box.height + 16) &
                          cv::Rect(0, 0, out.cols, out.rows);
    cv::Mat3b half;
    cv::resize(out(crop), half, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
    cv::putText(half, toString(m), {6, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1,
                cv::LINE_AA);
    panels.push_back(half);
  }
  cv::Mat3b both;
  cv::hconcat(panels, both);
  return cv::imwrite(path, both) ? Status::success() : Status::error("cannot write " + path);
}

void ShapeBench::run(const Row& row, int frames, uint64_t seed, bool drift, bool cost,
                     const std::string& only, const EngineOptions& extra) {
  if (only == "jitter") return jitterRows(row, frames, seed, extra);
  if (only == "cost") return costRows(row, seed, extra);
  using K = synth::SceneKind;
  for (K kind : {K::Cylinder, K::Sphere, K::ClothFabric, K::ClothPlain, K::Panel}) {
    const std::string name = synth::sceneName(kind);
    const metrics::DistortionResult p = distortion(kind, {}, seed);
    const metrics::DistortionResult s = distortion(kind, spring(extra), seed);
    row(name, "key distortion median, poisson", p.median);
    row(name, "key distortion median, spring", s.median);
    row(name, "key distortion p90, poisson", p.p90);
    row(name, "key distortion p90, spring", s.p90);
    row(name, "key distortion pixels, poisson / spring", double(p.pixels) / std::max(1, s.pixels));
  }
  if (only == "distortion") return;
  if (drift) driftRows(row, frames, seed, extra);
  jitterRows(row, frames, seed, extra);
  if (cost) costRows(row, seed, extra);
}

}  // namespace retexture::bench
