// SPDX-License-Identifier: GPL-3.0-or-later
// ClipRunner: temp files for the textures and key mask, the frame loop and per-method statistics.
#include "metrics/clip_runner.hpp"

#include <chrono>
#include <opencv2/imgcodecs.hpp>

#include "generator/scene_renderer.hpp"
#include "metrics/code_decoder.hpp"
#include "metrics/drift_meter.hpp"
#include "metrics/temp_dir.hpp"

namespace retexture::metrics {

namespace {
void accumulate(StageTimes& sum, const StageTimes& t) {
  sum.pyramid += t.pyramid;
  sum.track += t.track;
  sum.stabilize += t.stabilize;
  sum.anchor += t.anchor;
  sum.visibility += t.visibility;
  sum.warp += t.warp;
  sum.composite += t.composite;
  sum.spring += t.spring;
  sum.total += t.total;
}

StageTimes divide(const StageTimes& s, int n) {
  StageTimes t;
  if (n <= 0) return t;
  t.pyramid = s.pyramid / n;
  t.track = s.track / n;
  t.stabilize = s.stabilize / n;
  t.anchor = s.anchor / n;
  t.visibility = s.visibility / n;
  t.warp = s.warp / n;
  t.composite = s.composite / n;
  t.spring = s.spring / n;
  t.total = s.total / n;
  return t;
}
}  // namespace

ClipRunner::ClipRunner(const synth::SceneConfig& config, bool measure)
    : config_(config), measure_(measure) {}

void ClipRunner::add(std::unique_ptr<RetextureMethod> method) {
  methods_.push_back(std::move(method));
}

Status ClipRunner::run() {
  try {
    return runFrames();
  } catch (const cv::Exception& e) {
    return Status::error(std::string("clip run failed: ") + e.what());
  }
}

Status ClipRunner::runFrames() {
  results_.assign(methods_.size(), MethodResult());
  images_.clear();
  synth::SceneRenderer renderer(config_);
  const cv::Size size(config_.width, config_.height);
  CoordinateTexture texture(CoordinateTexture::sizeFor(size));
  const CodeDecoder decoder(texture.size());
  TempDir tmp;
  MethodContext ctx;
  ctx.texture = &texture;
  ctx.coarsePath = tmp.file("coarse.png");
  ctx.finePath = tmp.file("fine.png");
  ctx.maskPath = tmp.file("key_mask.png");
  ctx.size = size;
  ctx.measure = measure_;
  if (Status st = texture.write(ctx.coarsePath, ctx.finePath); !st) return st;

  std::vector<DriftMeter> meters(methods_.size());
  std::vector<StageTimes> sums(methods_.size());
  std::vector<double> nodeSums(methods_.size() * 6, 0.0);
  double renderUs = 0;
  cv::Mat3b coarse, fine;
  // A method with one frame of latency returns frame i - 1's output at frame i (and the last
  // one when flushed): it is measured against that frame's truth.
  synth::ClipFrame previous;
  for (int i = 0; i < config_.frames; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const synth::ClipFrame frame = renderer.render(i);
    renderUs +=
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    if (keepImages_) images_.push_back(frame.image);
    if (i == 0) {
      keyMask_ = frame.mask.clone();
      if (!cv::imwrite(ctx.maskPath, frame.mask))
        return Status::error("cannot write " + ctx.maskPath);
      for (size_t m = 0; m < methods_.size(); ++m) {
        results_[m].name = methods_[m]->name();
        if (Status st = methods_[m]->start(ctx); !st) results_[m].error = st.message();
      }
    }
    for (size_t m = 0; m < methods_.size(); ++m) {
      MethodResult& r = results_[m];
      if (!r.error.empty()) continue;
      FrameStats stats;
      if (Status st = methods_[m]->process(frame, coarse, fine, stats); !st) {
        r.error = st.message();
        continue;
      }
      if (stats.state != EngineState::Tracking) ++r.untrackedFrames;
      if (i == 0) {
        r.initUs = stats.us.init;
        r.mappingUs = stats.us.mapping;
      } else {
        accumulate(sums[m], stats.us);
        double* n = &nodeSums[m * 6];
        n[0] += stats.nodes;
        n[1] += stats.trackedNodes;
        n[2] += stats.unstable;
        n[3] += stats.repaired;
        n[4] += stats.bandPixels;
        n[5] += static_cast<double>(stats.cutUs);
        r.nodesAdded += stats.nodesAdded;
        r.nodesRemoved += stats.nodesRemoved;
      }
      if (!measure_) continue;
      if (methods_[m]->latency() == 0)
        meters[m].add(frame, decoder.decode(coarse, fine));
      else if (i > 0)
        meters[m].add(previous, decoder.decode(coarse, fine));
    }
    previous = frame;
  }
  for (size_t m = 0; m < methods_.size(); ++m) {
    if (!results_[m].error.empty() || methods_[m]->latency() == 0 || config_.frames == 0) continue;
    FrameStats stats;
    if (Status st = methods_[m]->flush(coarse, fine, stats); !st)
      results_[m].error = st.message();
    else if (measure_)
      meters[m].add(previous, decoder.decode(coarse, fine));
  }
  const int n = std::max(1, config_.frames - 1);
  for (size_t m = 0; m < methods_.size(); ++m) {
    MethodResult& r = results_[m];
    r.meanUs = divide(sums[m], n);
    r.meanUs.init = r.initUs;
    const double* s = &nodeSums[m * 6];
    r.nodes = s[0] / n;
    r.trackedNodes = s[1] / n;
    r.unstable = s[2] / n;
    r.repaired = s[3] / n;
    r.bandPixels = s[4] / n;
    r.cutUs = s[5] / n;
    if (measure_) r.metrics = meters[m].summary();
  }
  renderMs_ = renderUs / 1000.0 / std::max(1, config_.frames);
  return Status::success();
}

}  // namespace retexture::metrics
