// SPDX-License-Identifier: GPL-3.0-or-later
// SceneRenderer: supersampled rasterisation, Lambertian shading, motion blur and sensor noise.
#include "generator/scene_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "generator/h264_channel.hpp"
#include "generator/pose_math.hpp"

namespace retexture::synth {

namespace {
constexpr float kAmbient = 0.3f;
constexpr float kDiffuse = 0.7f;
constexpr double kShutter = 0.6;  // of a frame interval, for motion blur
}  // namespace

SceneRenderer::SceneRenderer(const SceneConfig& config)
    : config_(config), assets_(SceneCatalog::make(config)) {
  if (config_.supersample < 1) config_.supersample = 1;
  if (config_.supersample % 2 == 0) ++config_.supersample;
  const double k = config_.scale();
  // World units are 640x480 px at depth 600: texture px = image px there.
  camera_.focal = 600 * k;
  camera_.cx = (config_.width - 1) / 2.0;
  camera_.cy = (config_.height - 1) / 2.0;
  light_ = cv::normalize(cv::Vec3d(-0.35, -0.45, -0.82));  // from upper left, in front
}

cv::Vec3f SceneRenderer::sampleAlbedo(float s, float t) const {
  const cv::Mat3f& a = assets_.albedo;
  const float x = std::clamp(s, 0.0f, static_cast<float>(a.cols - 1.001));
  const float y = std::clamp(t, 0.0f, static_cast<float>(a.rows - 1.001));
  const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
  const float fx = x - x0, fy = y - y0;
  const cv::Vec3f* r0 = a.ptr<cv::Vec3f>(y0);
  const cv::Vec3f* r1 = a.ptr<cv::Vec3f>(y0 + 1);
  return (r0[x0] * (1 - fx) + r0[x0 + 1] * fx) * (1 - fy) +
         (r1[x0] * (1 - fx) + r1[x0 + 1] * fx) * fy;
}

void SceneRenderer::shadeGrid(const SurfaceGrid& g) {
  shade_.resize(g.pos.size());
  const bool sheen = g.material == 0 && assets_.sheen > 0;
  highlight_.assign(sheen ? g.pos.size() : 0, 0.0f);
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const cv::Vec3f du =
          g.pos[g.at(r, std::min(c + 1, g.cols - 1))] - g.pos[g.at(r, std::max(c - 1, 0))];
      const cv::Vec3f dv =
          g.pos[g.at(std::min(r + 1, g.rows - 1), c)] - g.pos[g.at(std::max(r - 1, 0), c)];
      cv::Vec3d n = cv::Vec3d(du).cross(cv::Vec3d(dv));
      const double len = cv::norm(n);
      float shade = kAmbient;
      if (len > 1e-12) {
        n /= len;
        if (n.dot(cv::Vec3d(g.pos[g.at(r, c)])) > 0) n = -n;  // face the camera
        shade += kDiffuse * static_cast<float>(std::max(0.0, n.dot(light_)));
        if (sheen) {
          // Blinn-Phong: the half vector depends on the view, so the sheen slides over the folds.
          const cv::Vec3d half =
              cv::normalize(light_ - cv::normalize(cv::Vec3d(g.pos[g.at(r, c)])));
          highlight_[g.at(r, c)] =
              assets_.sheen *
              static_cast<float>(std::pow(std::max(0.0, n.dot(half)), assets_.shininess));
        }
      }
      shade_[g.at(r, c)] = shade;
    }
  }
}

void SceneRenderer::renderInstant(double time, cv::Mat3f& accum, float weight, ClipFrame* truth) {
  const int ss = config_.supersample;
  const int w = config_.width, h = config_.height;
  assets_.model->build(time, grids_);
  raster_.reset(cv::Size(w * ss, h * ss));
  for (const SurfaceGrid& g : grids_) {
    shadeGrid(g);
    raster_.draw(g, shade_, highlight_, camera_, ss);
  }
  const cv::Mat1b& mat = raster_.material();
  const cv::Mat2f& st = raster_.st();
  const cv::Mat1f& shade = raster_.shade();
  const cv::Mat1f& highlight = raster_.highlight();
  const cv::Mat1b& behind = raster_.regionBehind();
  const bool sheen = assets_.sheen > 0;
  const float norm = weight / static_cast<float>(ss * ss);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      cv::Vec3f sum(0, 0, 0);
      int inRegion = 0;
      for (int j = 0; j < ss; ++j) {
        const int yy = y * ss + j;
        for (int i = 0; i < ss; ++i) {
          const int xx = x * ss + i;
          const uint8_t m = mat(yy, xx);
          inRegion += m == 0;
          if (m == MeshRasterizer::kNone)
            sum += assets_.background(y, x);
          else if (m == 0 && sheen)
            sum += sampleAlbedo(st(yy, xx)[0], st(yy, xx)[1]) * shade(yy, xx) +
                   cv::Vec3f::all(highlight(yy, xx));
          else if (m == 0)
            sum += sampleAlbedo(st(yy, xx)[0], st(yy, xx)[1]) * shade(yy, xx);
          else
            sum += assets_.occluders[m] * shade(yy, xx);
        }
      }
      accum(y, x) += sum * norm;
      if (truth) {
        const int cy = y * ss + ss / 2, cx = x * ss + ss / 2;
        const bool region = mat(cy, cx) == 0;
        truth->mask(y, x) = region ? 255 : 0;
        truth->gt(y, x) = region ? st(cy, cx) : cv::Vec2f(nan, nan);
        truth->shade(y, x) = region ? shade(cy, cx) : 0.0f;
        truth->highlight(y, x) = region && sheen ? highlight(cy, cx) : 0.0f;
        const uint8_t front = mat(cy, cx);
        truth->occluder(y, x) =
            front != 0 && front != MeshRasterizer::kNone && behind(cy, cx) ? 255 : 0;
        truth->coverage(y, x) = static_cast<float>(inRegion) / static_cast<float>(ss * ss);
      }
    }
  }
}

cv::Vec3f SceneRenderer::gain(double time) const {
  if (assets_.exposureSwing == 0) return {1, 1, 1};
  // Auto exposure hunting over the clip; the white balance follows a little later.
  const double g = 1 + assets_.exposureSwing * std::sin(2 * kPi * time / 90);
  const double wb = assets_.whiteBalanceSwing * std::sin(2 * kPi * time / 90 - 0.8);
  return cv::Vec3f(static_cast<float>(g * (1 + wb)), static_cast<float>(g),
                   static_cast<float>(g * (1 - wb)));
}

void SceneRenderer::encodeClip() {
  H264Channel codec;
  const double area = double(config_.width) * config_.height / (640.0 * 480.0);
  const int kbps = static_cast<int>(std::lround(assets_.codecKbps * area));
  Status st = codec.open(cv::Size(config_.width, config_.height), kbps);
  for (int i = 0; st && i < config_.frames; ++i) st = codec.write(renderUncompressed(i).image);
  if (st) st = codec.finish(decoded_);
  if (st && static_cast<int>(decoded_.size()) != config_.frames)
    st = Status::error("the decoder returned " + std::to_string(decoded_.size()) + " of " +
                       std::to_string(config_.frames) + " frames");
  if (!st) CV_Error(cv::Error::StsError, "h264 scene: " + st.message());
  codedBytes_ = codec.bytes();
}

ClipFrame SceneRenderer::render(int index) {
  if (assets_.codecKbps > 0 && decoded_.empty()) encodeClip();
  ClipFrame f = renderUncompressed(index);
  if (index >= 0 && index < static_cast<int>(decoded_.size())) f.image = decoded_[index].clone();
  return f;
}

ClipFrame SceneRenderer::renderUncompressed(int index) {
  ClipFrame f;
  f.index = index;
  const int w = config_.width, h = config_.height;
  f.gt.create(h, w);
  f.mask.create(h, w);
  f.shade.create(h, w);
  f.highlight.create(h, w);
  f.occluder.create(h, w);
  f.coverage.create(h, w);
  cv::Mat3f accum = cv::Mat3f::zeros(h, w);
  int samples = config_.effectiveBlurSamples();
  if (samples % 2 == 0) ++samples;  // the centre instant carries the ground truth
  const double time = index * config_.speed;
  for (int i = 0; i < samples; ++i) {
    const double offset =
        samples > 1 ? kShutter * config_.speed * (double(i) / (samples - 1) - 0.5) : 0;
    renderInstant(time + offset, accum, 1.0f / samples, i == samples / 2 ? &f : nullptr);
  }
  f.gain = gain(time);
  if (f.gain == cv::Vec3f(1, 1, 1))
    accum *= 255.0f;
  else
    accum = accum.mul(cv::Mat3f(h, w, 255.0f * f.gain));
  const double sigma = config_.effectiveNoise();
  if (sigma > 0) {
    cv::RNG rng(config_.seed * 0xD1B54A32D192ED03ull + static_cast<uint64_t>(index) * 7919 + 3);
    cv::Mat3f noise(h, w);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, sigma);
    accum += noise;
  }
  accum.convertTo(f.image, CV_8UC3);  // rounds and saturates
  return f;
}

}  // namespace retexture::synth
