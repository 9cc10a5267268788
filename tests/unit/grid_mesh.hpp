// SPDX-License-Identifier: GPL-3.0-or-later
// gridMesh: a regular test mesh (nodes every `spacing` px, two triangles per cell) for mapping
// tests.
#pragma once

#include <opencv2/core.hpp>

#include "mesh/mesh.hpp"

namespace retexture {

// Nodes every `spacing` px over r (inclusive corners), two triangles per cell, uvs zero.
inline Mesh gridMesh(const cv::Rect& r, int spacing) {
  Mesh m;
  const int nx = r.width / spacing + 1, ny = r.height / spacing + 1;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.positions.emplace_back(static_cast<float>(r.x + i * spacing),
                               static_cast<float>(r.y + j * spacing));
      m.ids.push_back(m.nextId++);
      m.onBoundary.push_back(0);
    }
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i;
      m.triangles.emplace_back(a, a + 1, a + nx + 1);
      m.triangles.emplace_back(a, a + nx + 1, a + nx);
    }
  m.uvs.assign(m.positions.size(), cv::Point2f(0.f, 0.f));
  return m;
}

}  // namespace retexture
