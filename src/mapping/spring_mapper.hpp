// SPDX-License-Identifier: GPL-3.0-or-later
// SpringMapper: RotoTexture mapping (Fang & Hart sec. III): texture coordinates that foreshorten
// with the normal field recovered from shading, coarse to fine.
#pragma once

#include <opencv2/core.hpp>

#include "mapping/poisson_mapper.hpp"
#include "mapping/spring_lattice.hpp"
#include "mapping/spring_network.hpp"
#include "mapping/uv_map.hpp"
#include "mesh/mesh.hpp"
#include "retexture/status.hpp"
#include "shape/normal_field.hpp"

namespace retexture {

struct SpringOptions {
  // The paper's two stages: the coarse lattice's affine interpolation first, then every node.
  double coarseSpacing = 32.0;  // px
  double fineSpacing = 6.0;     // px
  int iterations = 5;           // Gauss-Newton steps per stage
  // Springs with an end outside the region only carry the extrapolation along.
  double outsideWeight = 0.05;
  ShapeOptions shape;

  Status check() const;
};

struct SpringReport {
  int nodes = 0;
  double energyStart = 0.0, energyEnd = 0.0;  // of the fine lattice
  int64_t normalsUs = 0, coarseUs = 0, fineUs = 0;
};

class SpringMapper {
 public:
  // placement: the Poisson options' placement fields (scale, angle, offsets, texel scale).
  SpringMapper(const SpringOptions& options, const PoissonOptions& placement)
      : options_(options), placement_(placement) {}

  // As PoissonMapper::compute: map over the region's box grown by `margin`, extrapolated outside
  // the region, coverage from the mask, every node's uv into mesh.uvs. The normal field and the
  // solved lattice stay available (per-frame mode starts from them).
  Status compute(const cv::Mat1b& luma, const cv::Mat1b& mask, Mesh& mesh, UvMap& map,
                 SpringReport* report = nullptr, int margin = 4);

  const NormalField& normals() const { return normals_; }
  const SpringLattice& lattice() const { return lattice_; }

  // The rigid motion (rotation + translation) that best takes u onto `reference` over the
  // selected nodes, applied to u: the energy leaves the texture's orientation free, the
  // initial placement fixes it.
  static void alignRigidly(std::vector<cv::Vec2d>& u, const std::vector<cv::Vec2d>& reference,
                           const std::vector<uint8_t>& select);
  // Writes map.uv over map.box from the lattice and places it (see PoissonMapper::replace).
  static void writeMap(const SpringLattice& lattice, cv::Point2d centre,
                       const PoissonOptions& placement, UvMap& map);

 private:
  SpringOptions options_;
  PoissonOptions placement_;
  NormalField normals_;
  SpringLattice lattice_;
  SpringNetwork network_;
};

}  // namespace retexture
