// SPDX-License-Identifier: GPL-3.0-or-later
// Mesh: node bookkeeping and adjacency queries over the triangle list.
#include "mesh/mesh.hpp"

#include <algorithm>

namespace retexture {

int Mesh::addNode(cv::Point2f position, bool boundary, cv::Point2f uv) {
  positions.push_back(position);
  uvs.push_back(uv);
  ids.push_back(nextId++);
  onBoundary.push_back(boundary ? 1 : 0);
  return static_cast<int>(positions.size()) - 1;
}

std::vector<std::vector<int>> Mesh::oneRings() const {
  std::vector<std::vector<int>> rings(positions.size());
  for (const cv::Vec3i& t : triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      rings[a].push_back(b);
      rings[b].push_back(a);
    }
  }
  for (std::vector<int>& ring : rings) {
    std::sort(ring.begin(), ring.end());
    ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
  }
  return rings;
}

std::vector<std::vector<int>> Mesh::incidentTriangles() const {
  std::vector<std::vector<int>> incident(positions.size());
  for (size_t i = 0; i < triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k) incident[triangles[i][k]].push_back(static_cast<int>(i));
  }
  return incident;
}

double Mesh::signedArea(const std::vector<cv::Point2f>& positions, const cv::Vec3i& t) {
  const cv::Point2d a = positions[t[0]], b = positions[t[1]], c = positions[t[2]];
  return 0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x));
}

}  // namespace retexture
