// SPDX-License-Identifier: GPL-3.0-or-later
// MeshRasterizer: edge-function rasteriser; triangles are about a pixel, so affine interpolation
// of the attributes is exact to well below a hundredth of a pixel.
#include "generator/mesh_rasterizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace retexture::synth {

void MeshRasterizer::reset(cv::Size size) {
  depth_.create(size);
  depth_.setTo(std::numeric_limits<float>::infinity());
  material_.create(size);
  material_.setTo(kNone);
  st_.create(size);
  shade_.create(size);
  highlight_.create(size);
  regionBehind_.create(size);
  regionBehind_.setTo(0);
}

void MeshRasterizer::draw(const SurfaceGrid& grid, const std::vector<float>& shade,
                          const std::vector<float>& highlight, const PinholeCamera& camera,
                          int supersample) {
  projected_.resize(grid.pos.size());
  const double ss = supersample;
  for (size_t i = 0; i < grid.pos.size(); ++i) {
    const cv::Vec3f& p = grid.pos[i];
    const cv::Point2d q = camera.project(cv::Vec3d(p));
    Vertex& v = projected_[i];
    // Image pixel centre x maps to target pixel centre (x + 0.5) * ss - 0.5.
    v.x = static_cast<float>((q.x + 0.5) * ss - 0.5);
    v.y = static_cast<float>((q.y + 0.5) * ss - 0.5);
    v.z = p[2] > 1e-3f ? p[2] : -1.0f;
    v.s = grid.st.empty() ? 0.0f : grid.st[i][0];
    v.t = grid.st.empty() ? 0.0f : grid.st[i][1];
    v.shade = shade[i];
    v.highlight = highlight.empty() ? 0.0f : highlight[i];
  }
  const uint8_t m = static_cast<uint8_t>(grid.material);
  for (int r = 0; r + 1 < grid.rows; ++r) {
    for (int c = 0; c + 1 < grid.cols; ++c) {
      const Vertex& v00 = projected_[grid.at(r, c)];
      const Vertex& v01 = projected_[grid.at(r, c + 1)];
      const Vertex& v10 = projected_[grid.at(r + 1, c)];
      const Vertex& v11 = projected_[grid.at(r + 1, c + 1)];
      if (v00.z < 0 || v01.z < 0 || v10.z < 0 || v11.z < 0) continue;
      triangle(v00, v01, v10, m);
      triangle(v10, v01, v11, m);
    }
  }
}

void MeshRasterizer::triangle(const Vertex& a, const Vertex& b, const Vertex& c, uint8_t material) {
  const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  if (std::fabs(area) < 1e-9f) return;
  const int x0 = std::max(0, static_cast<int>(std::ceil(std::min({a.x, b.x, c.x}))));
  const int x1 = std::min(depth_.cols - 1, static_cast<int>(std::floor(std::max({a.x, b.x, c.x}))));
  const int y0 = std::max(0, static_cast<int>(std::ceil(std::min({a.y, b.y, c.y}))));
  const int y1 = std::min(depth_.rows - 1, static_cast<int>(std::floor(std::max({a.y, b.y, c.y}))));
  if (x0 > x1 || y0 > y1) return;
  const float inv = 1.0f / area;
  // A little slack so that shared edges never leave cracks; the z-test resolves double hits.
  constexpr float eps = -1e-5f;
  for (int y = y0; y <= y1; ++y) {
    float* depth = depth_.ptr<float>(y);
    for (int x = x0; x <= x1; ++x) {
      const float wa = ((b.x - x) * (c.y - y) - (b.y - y) * (c.x - x)) * inv;
      const float wb = ((c.x - x) * (a.y - y) - (c.y - y) * (a.x - x)) * inv;
      const float wc = 1.0f - wa - wb;
      if (wa < eps || wb < eps || wc < eps) continue;
      if (material == 0) regionBehind_(y, x) = 1;
      const float z = wa * a.z + wb * b.z + wc * c.z;
      if (z >= depth[x]) continue;
      depth[x] = z;
      material_(y, x) = material;
      st_(y, x) = cv::Vec2f(wa * a.s + wb * b.s + wc * c.s, wa * a.t + wb * b.t + wc * c.t);
      shade_(y, x) = wa * a.shade + wb * b.shade + wc * c.shade;
      highlight_(y, x) = wa * a.highlight + wb * b.highlight + wc * c.highlight;
    }
  }
}

}  // namespace retexture::synth
