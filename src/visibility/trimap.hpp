// SPDX-License-Identifier: GPL-3.0-or-later
// Trimap: Guo et al.'s band along the tracked mesh's outline (boundary triangles + their mirrors).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "retexture/status.hpp"

namespace retexture {

struct TrimapOptions {
  // Also mark the wedge between the two mirrors at a convex outline vertex, which the mirrors
  // alone leave as certain background although the outline may move into it.
  bool fillCorners = true;
  // Every pixel within this distance of the mesh outline is unknown too. The mirrors reach as far
  // as the boundary triangles are high, but interior triangles that touch the outline at one
  // vertex come within a pixel of it between two boundary triangles, and the outline slivers
  // MeshBuilder makes are about 2 px high: without this an outline that moved a few px inwards
  // would cross certain foreground there.
  float minDepth = 6.f;
  // Instead (or as well), make the triangles that touch the outline only at a vertex unknown.
  bool vertexTriangles = false;
  int margin = 2;  // px added around the bounding box of everything drawn
  // > 0: the box grows by this many px more, and the next build() keeps it while it still holds
  // the band with at most 2 * boxSlack px to spare on a side, so that the cells stay where they
  // were and BandCut can reuse its graph (it keys nodes by cell).
  int boxSlack = 0;

  // Labels at 1 / scale resolution (1, 2 or 4): cell (u, v) stands for the frame pixels
  // box.tl() + scale * (u, v) + [0, scale)^2. BandCut cuts a scaled trimap coarse-to-fine, which
  // at 720p is what keeps the cut near a millisecond: use 4 on the frame path.
  int scale = 1;
};

struct Trimap {
  static constexpr uint8_t kBackground = 0, kUnknown = 128, kForeground = 255;

  cv::Rect box;   // frame coordinates; the union's bounding box + margin, clipped to the frame
  int scale = 1;  // frame px per label cell
  // ceil(box.size / scale) cells: kBackground (T_B), kUnknown (T_U), kForeground (T_F).
  cv::Mat1b labels;
  int unknownPixels = 0;           // T_U cells
  std::vector<cv::Point> unknown;  // the T_U cells, row by row
  int boundaryTriangles = 0;       // triangles with an edge that no other triangle shares
  int vertexTriangles = 0;         // other triangles with a node on such an edge (if made unknown)

  // positions: current node positions (px, pixel centres at integers); triangles: the mesh's.
  // T_U = boundary triangles + their reflections across their boundary edges (+ corner wedges,
  // + the minDepth strip, + vertex triangles); T_F = the other triangles minus T_U; T_B = the rest.
  // Fails only on an empty mesh or box (or a bad scale).
  Status build(const std::vector<cv::Point2f>& positions, const std::vector<cv::Vec3i>& triangles,
               cv::Size frameSize, const TrimapOptions& options = {});

  uint8_t at(cv::Point framePixel) const {
    if (!box.contains(framePixel)) return kBackground;
    const cv::Point p = framePixel - box.tl();
    return labels(p.y / scale, p.x / scale);
  }
  // The mesh outline of the last build(): (triangle, k) = edge k -> k + 1 of that triangle.
  const std::vector<cv::Vec2i>& boundaryEdges() const { return boundaryEdges_; }

 private:
  std::vector<cv::Vec3i> topology_;       // the triangles boundaryEdges_ was found for
  std::vector<cv::Vec2i> boundaryEdges_;  // (triangle, k): edge k -> k + 1 has no twin
};

}  // namespace retexture
