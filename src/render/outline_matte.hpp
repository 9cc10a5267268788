// SPDX-License-Identifier: GPL-3.0-or-later
// OutlineMatte: sub-pixel coverage along the mesh's outline from each edge's two local colours.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "mapping/uv_map.hpp"
#include "retexture/frame_view.hpp"
#include "retexture/status.hpp"

namespace retexture {

struct OutlineMatteOptions {
  int reach = 6;  // px either side of the mesh's outline whose coverage may change
  int depth = 4;  // px of colour samples beyond the reach, inside and outside
  // Separation (Fisher distance of the two sides' colours, in pooled standard deviations) below
  // which an edge keeps the mesh's coverage, and at which its colours get their full say.
  double minSeparation = 3.0;
  double fullSeparation = 6.0;

  Status check() const;
};

class OutlineMatte {
 public:
  explicit OutlineMatte(const OutlineMatteOptions& options = {}) : options_(options) {}

  // The box the warp must cover so that the pixels the matte may draw have texture coordinates:
  // the nodes' box grown on each side by as far as the last refine() drew beyond it (plus a
  // pixel), or by the whole reach before the first one. A colour edge that moves out faster than
  // a pixel a frame is drawn up to the box's border that frame and wholly the next.
  cv::Rect box(const std::vector<cv::Point2f>& positions, cv::Size frameSize) const;

  // Without a visibility cut the drawn outline is the mesh's, off the true edge by what the
  // tracker got wrong. For each outline edge of `triangles` (at `positions`, frame coordinates)
  // this learns the colours just inside and just outside it in `frame` (a two-colour model:
  // each pixel's place on the line between them), finds how far the colour edge lies from the
  // mesh's edge (the pixels' mean place across the band, which averages their noise out), and
  // redraws map.coverage within `reach` as the outline moved by that much: an anti-aliased
  // line, however textured the sides. The offset shrinks towards 0 as the two colours separate
  // less; edges whose colours do not separate keep the mesh's outline.
  void refine(const FrameView& frame, const std::vector<cv::Point2f>& positions,
              const std::vector<cv::Vec3i>& triangles, UvMap& map);

  int edgesUsed() const { return used_; }

  // Moves the outline nodes of the last refine()'s mesh `rate` of the way to the colour edge
  // found there, along their outward normals (for the tracker: it keeps the nodes within reach).
  // Nothing if `positions` is another mesh's.
  void pullNodes(std::vector<cv::Point2f>& positions, float rate) const;
  // The mesh changed: nothing to pull until refine(), and box() grows by the whole reach.
  void forgetNodes() {
    nodes_.clear();
    grown_ = false;
  }

 private:
  // One outline edge, its two-colour model alpha(I) = w . (I - background), and how far the
  // colour edge lies outside it.
  struct Edge {
    int i = 0, j = 0;     // its nodes
    cv::Point2f a, t, n;  // node i, unit tangent, unit outward normal (frame coordinates)
    float length = 0.f;
    float inverseTx = 0.f, inverseNx = 0.f;  // 1 / t.x and 1 / n.x, 0 where that is ~0 (span())
    cv::Vec3f background, w;
    float confidence = 0.f;              // 0 (the colours do not separate: no model) to 1
    float offset = 0.f;                  // px, along n, of this edge's colour edge from the mesh's
    float offset0 = 0.f, offset1 = 0.f;  // at nodes i and j, shared with their other edges
    bool drawn = false;
    int y0 = 0, y1 = -1;  // frame rows its drawn pixels span
  };

  // Pixels of an edge with s in [s0, s1] along it and d in [d0, d1] along its normal.
  struct Slab {
    float s0, s1, d0, d1;
  };

  // The pixels [x0, x1] of row y in the slab, within [xLo, xHi]; false if none.
  static bool span(const Edge& e, int y, const Slab& slab, int xLo, int xHi, int& x0, int& x1);
  static void rows(const Edge& e, const Slab& slab, int& y0, int& y1);
  static Slab drawSlab(const Edge& e);
  void findOutline(const std::vector<cv::Vec3i>& triangles);
  void collectEdges(const std::vector<cv::Point2f>& positions,
                    const std::vector<cv::Vec3i>& triangles);
  bool learnModel(const FrameView& frame, const UvMap& map, Edge& e) const;
  double offsetFrom(const FrameView& frame, const Edge& e, float centre, float half,
                    int sampleStep) const;
  void locate(const FrameView& frame, Edge& e) const;
  void joinOffsets(size_t nodes);
  void measureGrowth(const std::vector<cv::Point2f>& positions);
  // Rows [r0, r1) of map.box (box coordinates): every edge's pixels there, nearest edge first.
  struct DrawScratch;
  void drawRows(const FrameView& frame, int r0, int r1, UvMap& map, DrawScratch& scratch) const;
  // nearest: the row's entries in the band's nearest-edge buffer, stamp that band's stamp.
  void drawRow(const FrameView& frame, const Edge& e, int y, UvMap& map, uint16_t* nearest,
               int stamp) const;

  OutlineMatteOptions options_;
  int used_ = 0;
  // Scratch kept across frames (no allocation once grown).
  std::vector<cv::Vec3i> triangles_;  // the mesh outline_ was found in
  std::vector<uint64_t> keys_;        // per triangle side: (min node, max node, third node)
  std::vector<cv::Vec3i> outline_;    // outline sides: their nodes, then the inside node
  std::vector<Edge> edges_;
  // Per node of the last refine(): what its outline edges say of it.
  struct OutlineNode {
    float offset = 0.f;            // the mean of its edges' offsets
    int edges = 0;                 // outline edges it is on
    cv::Point2f normal{0.f, 0.f};  // the sum of their outward normals
    bool seen = false;             // one of them has a colour model
  };
  std::vector<OutlineNode> nodes_;
  // Px the last refine() drew beyond its nodes' box: left, top, right, bottom.
  cv::Vec4f growth_{0.f, 0.f, 0.f, 0.f};
  bool grown_ = false;  // growth_ holds a refine()'s measure
  // Per thread's chunk of bands: per pixel of the band being drawn, (stamp << 8) | 8 x |d| of the
  // edge that drew it in the band with that stamp. A band-sized buffer stays in cache; a
  // box-sized one, touched only along the outline, missed it on nearly every row (most of the
  // matte's time).
  struct DrawScratch {
    cv::Mat1w nearest;  // kBandRows x (at least) the box's width; only grows
    int stamp = 0;
  };
  std::vector<DrawScratch> drawScratch_;
};

}  // namespace retexture
