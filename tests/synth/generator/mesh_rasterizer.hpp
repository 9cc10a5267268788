// SPDX-License-Identifier: GPL-3.0-or-later
// MeshRasterizer: z-buffered rasterisation of surface grids, carrying (s, t) and shading.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "generator/pinhole_camera.hpp"
#include "generator/surface_grid.hpp"

namespace retexture::synth {

class MeshRasterizer {
 public:
  static constexpr uint8_t kNone = 255;

  // Clears the buffers for a (supersampled) target of `size`.
  void reset(cv::Size size);
  // Draws every quad of `grid` as two triangles; `shade` and `highlight` (empty = none) have one
  // value per vertex. The camera is for the final image; `supersample` maps its pixel centres
  // onto the target's.
  void draw(const SurfaceGrid& grid, const std::vector<float>& shade,
            const std::vector<float>& highlight, const PinholeCamera& camera, int supersample);

  const cv::Mat1b& material() const { return material_; }  // kNone where nothing was drawn
  const cv::Mat2f& st() const { return st_; }
  const cv::Mat1f& shade() const { return shade_; }
  const cv::Mat1f& highlight() const { return highlight_; }
  // 1 where the region (material 0) covers the sample, whether or not something hides it.
  const cv::Mat1b& regionBehind() const { return regionBehind_; }

 private:
  struct Vertex {
    float x, y, z, s, t, shade, highlight;
  };
  void triangle(const Vertex& a, const Vertex& b, const Vertex& c, uint8_t material);

  cv::Mat1f depth_;
  cv::Mat1b material_;
  cv::Mat2f st_;
  cv::Mat1f shade_;
  cv::Mat1f highlight_;
  cv::Mat1b regionBehind_;
  std::vector<Vertex> projected_;
};

}  // namespace retexture::synth
