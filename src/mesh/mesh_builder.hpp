// SPDX-License-Identifier: GPL-3.0-or-later
// MeshBuilder: boundary samples + Canny nodes + fill nodes, Delaunay-triangulated inside the
// region.
#pragma once

#include <opencv2/core.hpp>

#include "mesh/mesh.hpp"
#include "retexture/status.hpp"

namespace retexture {

struct MeshOptions {
  int spacing = 16;  // px between boundary samples and fill nodes
  double cannyLow = 50.0;
  double cannyHigh = 150.0;
};

class MeshBuilder {
 public:
  explicit MeshBuilder(const MeshOptions& options) : options_(options) {}

  // luma: 8-bit frame luma; mask: 8-bit, non-zero = region, in one part or several (each part
  // is meshed with its holes, into the one node and triangle list; parts share no triangle).
  // On success every triangle is counter-clockwise, lies inside the region, and the union of
  // triangles covers the region up to its outline. uvs are left zero (the mapper fills them).
  Status build(const cv::Mat1b& luma, const cv::Mat1b& mask, Mesh& mesh) const;

 private:
  MeshOptions options_;
};

}  // namespace retexture
