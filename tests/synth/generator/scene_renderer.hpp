// SPDX-License-Identifier: GPL-3.0-or-later
// SceneRenderer: renders a scene's frames in memory with exact per-pixel ground truth.
#pragma once

#include <vector>

#include "generator/clip_frame.hpp"
#include "generator/mesh_rasterizer.hpp"
#include "generator/scene_catalog.hpp"
#include "generator/scene_config.hpp"

namespace retexture::synth {

class SceneRenderer {
 public:
  explicit SceneRenderer(const SceneConfig& config);

  const SceneConfig& config() const { return config_; }
  const PinholeCamera& camera() const { return camera_; }
  // The region's albedo, 1 texel per texture px (BGR 0-1): image = 255 * albedo(gt) * shade.
  const cv::Mat3f& albedo() const { return assets_.albedo; }
  cv::Size2d extent() const { return assets_.model->extent(); }

  // Deterministic for (config, index): frames may be rendered in any order. A scene with a codec
  // (h264) encodes and decodes its whole clip (config.frames) on the first call; later frames
  // are then uncompressed. Throws cv::Exception if the codec cannot run.
  ClipFrame render(int index);
  // Exposure and white-balance gain (B, G, R) of the frame at scene time `time`.
  cv::Vec3f gain(double time) const;
  // Bytes of the encoded stream (0 before the first render or without a codec).
  size_t codedBytes() const { return codedBytes_; }
  // The frame as the camera saw it, before any codec (the same as render() without one).
  ClipFrame renderUncompressed(int index);

 private:
  void encodeClip();
  // Adds one instant's colour (1/samples of it) to `accum`; fills gt, mask and shade if `truth`.
  void renderInstant(double time, cv::Mat3f& accum, float weight, ClipFrame* truth);
  void shadeGrid(const SurfaceGrid& grid);
  cv::Vec3f sampleAlbedo(float s, float t) const;

  SceneConfig config_;
  PinholeCamera camera_;
  SceneAssets assets_;
  cv::Vec3d light_;
  MeshRasterizer raster_;
  std::vector<SurfaceGrid> grids_;
  std::vector<float> shade_;
  std::vector<float> highlight_;
  std::vector<cv::Mat3b> decoded_;  // the codec's output per frame (h264)
  size_t codedBytes_ = 0;
};

}  // namespace retexture::synth
