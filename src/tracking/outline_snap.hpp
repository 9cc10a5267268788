// SPDX-License-Identifier: GPL-3.0-or-later
// OutlineSnap: moves the mesh's outline nodes along their normals onto the key frame's edge.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace retexture {

struct OutlineSnapOptions {
  int reach = 4;              // px of the edge profile on either side of a node
  int search = 3;             // px a node may move along its normal per frame
  double minContrast = 12.0;  // luma levels across the key edge; weaker edges are not snapped
  double minMatch = 0.8;      // normalised cross-correlation of the best shift
  // Share of the found shift applied per frame; the rest is found again on the next. A node's
  // normal follows its neighbours, so taking all of it made neighbours zigzag on a textured edge.
  double rate = 0.5;
};

// Without the visibility stage, the drawn outline is the tracked mesh's, and LK moves outline
// nodes with the texture next to them: on a surface that turns, or a plain one, they slide off
// the silhouette. Each outline node keeps the key frame's luma profile across the outline (along
// the outward normal, averaged over three parallel lines); each frame the profile is found again
// along the node's current normal, within `search` px, by normalised cross-correlation (so that
// exposure and shading changes do not matter), and the node moves there. The shifts are
// median-filtered along the outline so that one false match cannot make a spike, and half of it
// is applied (the edge is found again next frame: a damped loop). Nodes whose key
// edge is weak (a region that looks like its surroundings) are left to the tracker.
class OutlineSnap {
 public:
  explicit OutlineSnap(const OutlineSnapOptions& options = {}) : options_(options) {}

  // keyLuma: the key frame (8-bit); the mesh at the key frame.
  void setKey(const cv::Mat1b& keyLuma, const std::vector<cv::Point2f>& keyPositions,
              const std::vector<cv::Vec3i>& triangles);
  bool ready() const { return !nodes_.empty(); }
  void reset() { nodes_.clear(); }
  // Moves the snapped outline nodes of `positions` (the same mesh) in place; returns how many
  // moved. Does nothing if the mesh's size changed since setKey().
  int refine(const cv::Mat1b& luma, std::vector<cv::Point2f>& positions);

 private:
  struct Edge {
    int a, b;  // an outline edge; at the key, its triangle lies on the left of a -> b
  };
  struct Node {
    int index;                   // mesh node
    std::vector<int> edges;      // into edges_
    int prev = -1, next = -1;    // neighbouring snapped nodes along the outline (into nodes_)
    std::vector<float> profile;  // key luma at -reach..reach along the outward normal
  };

  cv::Point2f normalAt(const Node& n, const std::vector<cv::Point2f>& positions) const;
  void profileAt(const cv::Mat1b& luma, cv::Point2f p, cv::Point2f normal, int half,
                 std::vector<float>& out) const;
  // The shift along the normal at which current_ (the profile at -reach-search..reach+search)
  // matches n's key profile best; false where no shift matches well enough.
  bool bestShift(const Node& n, float& shift);

  OutlineSnapOptions options_;
  size_t meshSize_ = 0;
  std::vector<Edge> edges_;
  std::vector<Node> nodes_;
  // refine()'s per-node measurements and buffers, kept so that a frame allocates nothing.
  struct Probe {
    cv::Point2f normal;  // zero where the node's outline edges are degenerate
    float shift = 0.f;
    bool found = false;
  };
  std::vector<Probe> probes_;
  std::vector<float> current_, scores_;
};

}  // namespace retexture
