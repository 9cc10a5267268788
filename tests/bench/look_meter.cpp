// SPDX-License-Identifier: GPL-3.0-or-later
// LookMeter: engines on rendered clips, measured against the generator's shade and coverage.
#include "look_meter.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine_method.hpp"
#include "generator/scene_renderer.hpp"
#include "metrics/temp_dir.hpp"
#include "retexture/engine.hpp"

namespace retexture::bench {

namespace {

double median(std::vector<float>& v) {
  if (v.empty()) return -1;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

using FrameFn =
    std::function<void(size_t, const std::vector<cv::Mat3b>&, const std::vector<FrameStats>&)>;

// Runs one engine per config (key mask = frame 0's true mask, texture written to a temp file)
// over every frame, in lockstep, and hands each frame's outputs to `fn`.
// With `i420`, the engines see each frame converted to I420 (what webcams give), and `out` holds
// the BGR input unchanged.
Status runEngines(const std::vector<synth::ClipFrame>& frames, const cv::Mat3b& texture,
                  std::vector<EngineConfig> configs, const FrameFn& fn, bool i420 = false) {
  if (frames.empty()) return Status::error("no frames");
  metrics::TempDir tmp;
  const std::string mask = tmp.file("mask.png"), tex = tmp.file("texture.png");
  if (!cv::imwrite(mask, frames[0].mask) || !cv::imwrite(tex, texture))
    return Status::error("cannot write the look meter's inputs");
  std::vector<std::unique_ptr<Engine>> engines;
  for (EngineConfig& c : configs) {
    c.texturePath = tex;
    c.regionSource = RegionSource::Mask;
    c.regionMaskPath = mask;
    engines.push_back(std::make_unique<Engine>(c));
    if (!engines.back()->valid()) return engines.back()->error();
  }
  std::vector<cv::Mat3b> out(engines.size());
  std::vector<FrameStats> stats(engines.size());
  cv::Mat yuv;
  for (size_t i = 0; i < frames.size(); ++i) {
    for (size_t e = 0; e < engines.size(); ++e) {
      out[e] = frames[i].image.clone();
      FrameView v = EngineMethod::viewOf(out[e]);
      if (i420) {
        cv::cvtColor(frames[i].image, yuv, cv::COLOR_BGR2YUV_I420);
        const int w = v.width, h = v.height;
        v.format = PixelFormat::I420;
        v.data[0] = yuv.data, v.data[1] = yuv.data + w * h, v.data[2] = v.data[1] + w * h / 4;
        v.stride[0] = w, v.stride[1] = v.stride[2] = w / 2;
      }
      stats[e] = engines[e]->process(v);
    }
    fn(i, out, stats);
  }
  return Status::success();
}

cv::Mat1f lumaOf(const cv::Mat3b& bgr) {
  cv::Mat1f y;
  cv::Mat1b g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  g.convertTo(y, CV_32F);
  return y;
}

// Pixels whose true coverage is fractional, and their 8-neighbours; where the outline falls on
// pixel edges (no fractional pixel), the pixels on either side of it.
cv::Mat1b outlineBand(const cv::Mat1f& coverage) {
  cv::Mat1b band = (coverage > 0.f) & (coverage < 1.f), half = coverage >= 0.5f, edge;
  cv::dilate(band, band, cv::Mat());
  cv::morphologyEx(half, edge, cv::MORPH_GRADIENT, cv::Mat());
  return band | edge;
}

}  // namespace

Status LookMeter::render(const synth::SceneConfig& config, std::vector<synth::ClipFrame>& frames) {
  synth::SceneRenderer renderer(config);
  frames.clear();
  for (int i = 0; i < config.frames; ++i) frames.push_back(renderer.render(i));
  return Status::success();
}

cv::Mat3b LookMeter::blobTexture(int size) {
  cv::RNG rng(20);
  cv::Mat3b small(16, 16);
  rng.fill(small, cv::RNG::UNIFORM, 50, 230);
  cv::Mat3b big;
  cv::resize(small, big, cv::Size(size, size), 0, 0, cv::INTER_CUBIC);
  return big;
}

cv::Mat3b LookMeter::checkerTexture(int size, int cell) {
  cv::Mat3b t(size, size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x)
      t(y, x) = ((x / cell + y / cell) & 1) ? cv::Vec3b(230, 230, 230) : cv::Vec3b(25, 25, 25);
  return t;
}

ShadingResult LookMeter::shading(const std::vector<synth::ClipFrame>& frames, ShadingModel model) {
  EngineConfig transfer, own;
  transfer.shading = own.shading = model;
  transfer.shadingWeight = 0.0;
  own.shadingWeight = 1.0;
  ShadingResult r;
  std::vector<float> keyRatios, ratios;
  const Status st = runEngines(
      frames, blobTexture(512), {transfer, own},
      [&](size_t i, const std::vector<cv::Mat3b>& out, const std::vector<FrameStats>&) {
        const synth::ClipFrame& f = frames[i];
        cv::Mat1b inside = f.coverage >= 1.f;
        cv::erode(inside, inside, cv::Mat(), cv::Point(-1, -1), 3);
        const cv::Mat1f yo = lumaOf(out[0]), yt = lumaOf(out[1]);
        for (int y = 0; y < inside.rows; ++y)
          for (int x = 0; x < inside.cols; ++x)
            if (inside(y, x) && yt(y, x) >= 40.f && f.shade(y, x) > 0.f)
              (i == 0 ? keyRatios : ratios).push_back(yo(y, x) / yt(y, x) / f.shade(y, x));
      });
  if (!st || keyRatios.empty()) return r;
  r.gain = median(keyRatios);
  ratios.insert(ratios.end(), keyRatios.begin(), keyRatios.end());
  for (float& q : ratios) q = std::abs(q / static_cast<float>(r.gain) - 1.f);
  r.pixels = static_cast<long>(ratios.size());
  r.medianError = median(ratios);
  return r;
}

OutlineResult LookMeter::outline(const std::vector<synth::ClipFrame>& frames, bool visibility,
                                 const Tweak& tweak) {
  EngineConfig c;
  c.visibility = visibility;
  if (tweak) tweak(c);
  c.shadingWeight = 1.0;
  const cv::Vec3f colour(255, 0, 255);  // magenta: far from the warm surfaces and the background
  OutlineResult r;
  double trackedSum = 0, trackedBinarySum = 0;
  int tracked = 0;
  const Status st =
      runEngines(frames, cv::Mat3b(64, 64, cv::Vec3b(255, 0, 255)), {c},
                 [&](size_t i, const std::vector<cv::Mat3b>& out, const std::vector<FrameStats>&) {
                   const synth::ClipFrame& f = frames[i];
                   const cv::Mat1b band = outlineBand(f.coverage);
                   double sum = 0, binarySum = 0;
                   long n = 0;
                   for (int y = 0; y < band.rows; ++y)
                     for (int x = 0; x < band.cols; ++x) {
                       if (!band(y, x)) continue;
                       const cv::Vec3f in(f.image(y, x)), o(out[0](y, x)), d = colour - in;
                       const float dd = d.dot(d);
                       if (dd < 100.f * 100.f)
                         continue;  // too close to the texture to read alpha back
                       const float alpha = std::min(std::max((o - in).dot(d) / dd, 0.f), 1.f);
                       sum += std::abs(alpha - f.coverage(y, x));
                       binarySum += std::abs((alpha >= 0.5f ? 1.f : 0.f) - f.coverage(y, x));
                       ++n;
                     }
                   if (!n) return;
                   if (i == 0)
                     r.keyMae = sum / n, r.keyBinaryMae = binarySum / n;
                   else
                     trackedSum += sum / n, trackedBinarySum += binarySum / n, ++tracked;
                 });
  if (st && tracked)
    r.trackedMae = trackedSum / tracked, r.trackedBinaryMae = trackedBinarySum / tracked;
  return r;
}

ShimmerResult LookMeter::shimmer(const std::vector<synth::ClipFrame>& frames, TextureFilter filter,
                                 double textureScale) {
  EngineConfig c;
  c.textureFilter = filter;
  c.textureScale = textureScale;
  ShimmerResult r;
  if (frames.size() < 3) return r;
  const cv::Size size = frames[0].image.size();
  cv::Mat1d inSum = cv::Mat1d::zeros(size), inSq = inSum.clone(), outSum = inSum.clone(),
            outSq = inSum.clone();
  const Status st =
      runEngines(frames, checkerTexture(512, 1), {c},
                 [&](size_t i, const std::vector<cv::Mat3b>& out, const std::vector<FrameStats>&) {
                   cv::Mat1d yi, yo;
                   lumaOf(frames[i].image).convertTo(yi, CV_64F);
                   lumaOf(out[0]).convertTo(yo, CV_64F);
                   inSum += yi, inSq += yi.mul(yi), outSum += yo, outSq += yo.mul(yo);
                 });
  if (!st) return r;
  cv::Mat1b inside = frames[0].coverage >= 1.f;
  cv::erode(inside, inside, cv::Mat(), cv::Point(-1, -1), 3);
  const double n = static_cast<double>(frames.size());
  auto meanStd = [&](const cv::Mat1d& s, const cv::Mat1d& q) {
    double total = 0;
    long count = 0;
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x)
        if (inside(y, x)) {
          const double mean = s(y, x) / n;
          total += std::sqrt(std::max(0.0, (q(y, x) / n - mean * mean) * n / (n - 1)));
          ++count;
        }
    return count ? total / count : -1.0;
  };
  r.inputStd = meanStd(inSum, inSq);
  r.outputStd = meanStd(outSum, outSq);
  return r;
}

CostResult LookMeter::cost(const std::vector<synth::ClipFrame>& frames, bool i420) {
  // Six engines on the same frames, alternately, so that load hits them alike: the four
  // combinations of shading and filter, then before and after without visibility.
  std::vector<EngineConfig> configs(6);
  for (size_t e = 0; e < configs.size(); ++e) {
    const bool ratio = e < 4 ? (e & 1) : e == 5, trilinear = e < 4 ? (e & 2) : e == 5;
    configs[e].shading = ratio ? ShadingModel::Ratio : ShadingModel::Guo;
    configs[e].textureFilter = trilinear ? TextureFilter::Trilinear : TextureFilter::Bilinear;
    configs[e].visibility = e < 4;
    configs[e].outlineMatte = e != 4;
  }
  double sums[6] = {0, 0, 0, 0, 0, 0};
  // Per frame, after minus before: the engines ran on it one after the other, so that the median
  // of these differences leaves out what load did to a frame, which a difference of means keeps.
  std::vector<float> added, noCutAdded;
  const Status st = runEngines(
      frames, blobTexture(512), configs,
      [&](size_t i, const std::vector<cv::Mat3b>&, const std::vector<FrameStats>& s) {
        if (i == 0) return;
        double ms[6];
        for (int e = 0; e < 6; ++e) ms[e] = (s[e].us.warp + s[e].us.composite) / 1000.0;
        for (int e = 0; e < 6; ++e) sums[e] += ms[e];
        added.push_back(static_cast<float>(ms[3] - ms[0]));
        noCutAdded.push_back(static_cast<float>(ms[5] - ms[4]));
      },
      i420);
  CostResult r;
  const double n = static_cast<double>(added.size());
  if (!st || added.empty()) return r;
  r.beforeMs = sums[0] / n, r.ratioMs = sums[1] / n, r.trilinearMs = sums[2] / n,
  r.afterMs = sums[3] / n, r.noCutBeforeMs = sums[4] / n, r.noCutAfterMs = sums[5] / n;
  r.addedMs = median(added), r.noCutAddedMs = median(noCutAdded);
  return r;
}

}  // namespace retexture::bench
