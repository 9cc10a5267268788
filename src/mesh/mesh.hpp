// SPDX-License-Identifier: GPL-3.0-or-later
// Mesh: nodes (image position, texture coordinate, identity) and triangles over the region.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace retexture {

struct Mesh {
  std::vector<cv::Point2f> positions;  // image px (pixel centres at integer coordinates)
  std::vector<cv::Point2f> uvs;        // texture px
  std::vector<int> ids;                // stable identity, survives remeshing
  std::vector<uint8_t> onBoundary;     // 1 if the node lies on the region outline
  // Node indices; counter-clockwise means signedArea() > 0 in image coordinates (x right, y down).
  std::vector<cv::Vec3i> triangles;
  int nextId = 0;

  size_t size() const { return positions.size(); }
  bool empty() const { return positions.empty() || triangles.empty(); }

  // Appends a node and returns its index.
  int addNode(cv::Point2f position, bool boundary, cv::Point2f uv = {0.f, 0.f});

  // Neighbours of every node through triangle edges, sorted, without duplicates.
  std::vector<std::vector<int>> oneRings() const;

  // Triangles incident to every node.
  std::vector<std::vector<int>> incidentTriangles() const;

  // 0.5 * cross(b - a, c - a) for triangle t over the given positions.
  static double signedArea(const std::vector<cv::Point2f>& positions, const cv::Vec3i& t);
};

}  // namespace retexture
