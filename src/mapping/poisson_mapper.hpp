// SPDX-License-Identifier: GPL-3.0-or-later
// PoissonMapper: Guo et al. 2005 texture coordinates, eq. 2-9, solved on the region's pixels.
#pragma once

#include <opencv2/core.hpp>

#include "mapping/uv_map.hpp"
#include "mesh/mesh.hpp"
#include "retexture/engine_config.hpp"
#include "retexture/status.hpp"

namespace retexture {

struct PoissonOptions {
  double k1 = 0.6;
  double k2 = 0.3;
  PoissonBoundary boundary = PoissonBoundary::MeshEdges;
  double tolerance = 1e-8;
  int maxIterations = 4000;
  // Placement of the initial coordinates u0 = x - x_min, v0 = y - y_min.
  double scale = 1.0;
  double angleDeg = 0.0;  // about the region's centre
  double offsetX = 0.0;
  double offsetY = 0.0;
  // Loaded texels per file texel (Texture::texelScale): multiplies the placed coordinates.
  double texelScale = 1.0;
};

struct SolveReport {
  int unknowns = 0;
  int iterations = 0;     // max over the u and v solves
  double residual = 0.0;  // max relative residual |Ax - b| / |b|
};

class PoissonMapper {
 public:
  explicit PoissonMapper(const PoissonOptions& options) : options_(options) {}

  // luma: 8-bit frame luma (I = luma / 255); mask: 0/255 region; mesh: its triangles give the
  // mesh-edge pixels (Dirichlet, eq. 7) in MeshEdges mode. Writes map.uv over the region's
  // bounding box grown by `margin` px (extrapolated outside the region so that bilinear lookups at
  // the outline are sound), map.coverage from the mask, and every node's uv into mesh.uvs.
  Status compute(const cv::Mat1b& luma, const cv::Mat1b& mask, Mesh& mesh, UvMap& map,
                 SolveReport* report = nullptr, int margin = 4) const;

  // Re-places a map computed with `from`'s placement (scale, angle, offsets, texel scale) as if
  // computed with `to`'s: the placement is an affine map of the solved coordinates, so this is
  // one affine transform of map.uv and of the nodes' uvs, with no new solve or mesh.
  static void replace(const PoissonOptions& from, const PoissonOptions& to, UvMap& map,
                      std::vector<cv::Point2f>& uvs);
  // That affine map, for coordinates placed by `from` about `centre`.
  static cv::Matx23d replacement(const PoissonOptions& from, const PoissonOptions& to,
                                 cv::Point2d centre);
  static bool samePlacement(const PoissonOptions& a, const PoissonOptions& b);

 private:
  PoissonOptions options_;
};

}  // namespace retexture
