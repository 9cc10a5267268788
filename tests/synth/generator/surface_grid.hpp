// SPDX-License-Identifier: GPL-3.0-or-later
// SurfaceGrid: a tessellated surface patch (rows x cols vertices, two triangles per quad).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace retexture::synth {

struct SurfaceGrid {
  int rows = 0;
  int cols = 0;
  std::vector<cv::Vec3f> pos;  // camera space, row-major
  std::vector<cv::Vec2f> st;   // surface coordinate in texture px (region material only)
  int material = 0;            // 0 = the region (albedo texture); k > 0 = occluder colour k

  void resize(int r, int c) {
    rows = r;
    cols = c;
    pos.assign(static_cast<size_t>(r) * c, cv::Vec3f());
    st.assign(static_cast<size_t>(r) * c, cv::Vec2f());
  }
  size_t at(int r, int c) const { return static_cast<size_t>(r) * cols + c; }
};

}  // namespace retexture::synth
