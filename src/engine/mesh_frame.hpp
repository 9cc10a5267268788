// SPDX-License-Identifier: GPL-3.0-or-later
// MeshFrame: one frame's tracked mesh as the offline clip passes record and render it.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "mapping/uv_map.hpp"

namespace retexture {

// What changes only when the mesh is built or edited: shared by the frames between edits.
struct MeshTopology {
  std::vector<cv::Point2f> keyPositions;  // node positions at the key frame (the UV map's frame)
  std::vector<cv::Vec3i> triangles;
  std::vector<int> ids;  // Mesh::ids: stable across edits within one key frame
  std::vector<uint8_t> onBoundary;
};

struct MeshFrame {
  bool tracked = false;     // false: the frame passes through (lost, idle, before a key)
  uint32_t generation = 0;  // which key-frame initialisation of the engine this descends from
  std::shared_ptr<const MeshTopology> topology;
  std::shared_ptr<const UvMap> keyMap;
  std::vector<cv::Point2f> positions;  // this frame's node positions, parallel to the topology
  std::vector<uint8_t> stable;         // for the overlay
  // The triangles the visibility stage drew (the rest were hidden); empty: all of topology's.
  std::vector<cv::Vec3i> drawn;
  // The visibility cut's feathered coverage over coverageBox; empty: the key map's coverage.
  cv::Rect coverageBox;
  cv::Mat1b coverage;
  // What was in front of the surface (OccluderMask, 0-255) over occluderBox; empty: nothing.
  cv::Rect occluderBox;
  cv::Mat1b occluder;
};

}  // namespace retexture
