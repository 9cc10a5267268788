// SPDX-License-Identifier: GPL-3.0-or-later
// MeshEditor: visibility shift on the tracked mesh: append, delete and locally remesh nodes.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "mesh/mesh.hpp"
#include "retexture/status.hpp"

namespace retexture {

struct MeshEditOptions {
  int spacing = 16;          // px, as for MeshBuilder
  double minCoverage = 0.9;  // a triangle stays while this fraction of its pixels is region
  double appendDistance =
      -1.0;  // px the outline must lie outside the mesh to get nodes; < 0: spacing / 4
  // Old outline nodes that end up inside the grown region and closer than this to a new node are
  // dropped, so repeated small growth does not pile up rows of nodes; < 0: spacing / 2, 0: off.
  double thinDistance = -1.0;
  // Hidden, not deleted: no triangle or node of the key frame (id below keyIds) is dropped,
  // whatever its coverage or orientation (the visibility stage hides them instead, and they come
  // back with their key-frame coordinates). Nodes appended since carry only extrapolated
  // coordinates: they go as before when the region leaves them, and thinning may drop them.
  bool keepAll = false;
  int keyIds = 0;
};

struct MeshEditReport {
  int added = 0;      // new nodes in the result
  int removed = 0;    // input nodes not in the result
  int triangles = 0;  // triangles of the result that were not in the input
  // Per result node: its index in the input mesh, or -1 for a new node (survivors come first, in
  // their input order), to carry per-node state such as tracker points across the edit.
  std::vector<int> source;

  bool changed = false;
  int64_t us = 0;
};

class MeshEditor {
 public:
  explicit MeshEditor(const MeshEditOptions& options = {}) : options_(options) {}

  // mesh.positions are the current positions and keyPositions their key-frame positions
  // (parallel). region: 8-bit, non-zero = the new region, region(0, 0) at frame pixel
  // regionOrigin; outside it counts as background. Triangles < minCoverage covered (or not
  // counter-clockwise) go, nodes left without any triangle go; the outline where it lies more than
  // appendDistance outside the mesh gets nodes every `spacing` px (and the newly visible area fill
  // nodes on the spacing lattice); the affected area is re-triangulated: Delaunay over the key
  // positions (where the old mesh is Delaunay, so untouched triangles stay), then over current
  // positions where holes remain. New nodes take key position and uv from the affine map of
  // their nearest surviving triangle (extrapolated beyond the key frame's region). Surviving
  // nodes keep id, position, key position and uv; onBoundary is recomputed from the triangles.
  Status edit(const cv::Mat1b& region, cv::Point regionOrigin, Mesh& mesh,
              std::vector<cv::Point2f>& keyPositions, MeshEditReport& report) const;

 private:
  MeshEditOptions options_;
};

}  // namespace retexture
