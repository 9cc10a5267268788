// SPDX-License-Identifier: GPL-3.0-or-later
// VisibilityStage: per frame trimap -> band cut -> mesh edit -> feathered coverage (Guo et al.,
// Fig. 4).
#pragma once

#include <algorithm>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "mapping/uv_map.hpp"
#include "mesh/mesh.hpp"
#include "mesh/mesh_editor.hpp"
#include "retexture/frame_view.hpp"
#include "retexture/status.hpp"
#include "visibility/band_cut.hpp"
#include "visibility/color_model.hpp"
#include "visibility/feather.hpp"
#include "visibility/local_models.hpp"
#include "visibility/triangle_visibility.hpp"
#include "visibility/trimap.hpp"

namespace retexture {

struct VisibilityOptions {
  int spacing = 16;     // the mesh's node spacing, px
  bool reuse = true;    // incremental cut (false: rebuild the graph every frame)
  int trimapScale = 4;  // the cut runs coarse-to-fine from this scale
  // The mesh is edited only when the cut and the mesh disagree by more than this many pixels
  // beyond editSlack px of each other: the edit costs milliseconds and a 1 px wobble of the
  // outline needs none (the feathered cut draws the outline either way).
  // Outline nodes whose windows see a moving occluder edge drift with it; editing as soon as
  // the outline moves 2 px replaces them with fresh nodes on the cut before that adds up.
  int editSlack = 2;
  int editPixels = 24;
  // At the key frame, the colour models must tell this fraction of the region's pixels and of
  // its surroundings' apart, or the stage stays off for that key frame.
  double minSeparation = 0.8;
  // Without local windows (window 0): a cut larger than the tracked mesh (drawn and hidden
  // triangles) by more than this fraction is not trusted for that frame (a lighting flash, a flood
  // onto look-alike surroundings). A smaller cut is always used: it only hides triangles. The
  // windows' shape prior makes it unnecessary (see update()).
  double maxAreaChange = 0.25;
  // Side in px of the local colour windows along the outline (LocalModels); 0 = one global
  // colour model for the whole band. Off by default: on the lookalike scene the table is an
  // occluder the windows never saw at the key frame, and they texture it (see EngineConfig).
  int window = 0;
};

struct VisibilityReport {
  int bandPixels = 0;
  int64_t cutUs = 0;
  bool edited = false;  // the mesh changed; source maps its nodes to the old ones
  int added = 0, removed = 0;
  std::vector<int> source;
  int hiddenNodes = 0;     // nodes whose triangles are all outside the cut
  int occluderPixels = 0;  // inside the tracked outline, left untouched (something in front)
  int windows = 0;         // local colour windows along the outline
  float separabilityMin = 0.f, separabilityMean = 0.f;
};

class VisibilityStage {
 public:
  explicit VisibilityStage(const VisibilityOptions& options = {});

  // At the key frame: learns the colour models from the region and a band around it.
  Status learn(const FrameView& keyFrame, const cv::Mat1b& region);
  void setOptions(const VisibilityOptions& options);
  // Every triangle drawn again and judged afresh by the next update (after a jump: recovery).
  void showAll() { meshKnown_ = false; }
  bool ready() const { return ready_; }

  // mesh: key positions (mesh.positions) and topology; positions: the current ones, parallel.
  // Cuts the outline in the band around the tracked mesh and, where it moved, edits the mesh
  // (both arrays) so that its triangles cover the new region. coverage() is then the feathered
  // cut.
  Status update(const FrameView& frame, Mesh& mesh, std::vector<cv::Point2f>& positions,
                VisibilityReport& report);

  // What is in front of the surface this frame (OccluderMask, 0-255 over box, frame px): the
  // next update() keeps the mesh under it. The mask must stay valid until then.
  void keepUnder(const cv::Mat1b& occluder, const cv::Rect& box) {
    occluder_ = occluder;
    occluderBox_ = box;
  }

  // Replaces map.coverage by the feathered cut (0 outside the trimap's box).
  void applyCoverage(UvMap& map) const;
  // Frame pixels the feathered cut touches: the UV map must reach that far.
  cv::Rect coverageBox() const { return coverageBox_; }

  const Trimap& trimap() const { return trimap_; }
  // The mesh's triangles that this frame's cut shows (after update()); the others are hidden.
  const std::vector<cv::Vec3i>& drawnTriangles() const { return visible_.drawn(); }
  // Per node: 1 = hidden (none of its triangles is drawn).
  const std::vector<uint8_t>& hiddenNodes() const { return visible_.hiddenNodes(); }

 private:
  void keepAttached();
  // The cut's labels feathered into coverage_ (and its box).
  Status featherCoverage();
  void rasterizeMesh(const std::vector<cv::Vec3i>& triangles,
                     const std::vector<cv::Point2f>& positions);
  // Pixels of `what` farther than (size - 1) / 2 px (a square) from every pixel of `from`;
  // both box sized. Uses scratch_ and grown_.
  int pixelsBeyond(const cv::Mat1b& what, const cv::Mat1b& from, int size);
  // After rasterizeMesh(all triangles); overwrites meshMask_.
  bool needsEdit(const Mesh& mesh, const std::vector<cv::Point2f>& positions);
  void classify(const Mesh& mesh, const std::vector<cv::Point2f>& positions);
  void editMesh(Mesh& mesh, std::vector<cv::Point2f>& positions, VisibilityReport& report);
  int keepOccluded();  // after rasterizeMesh(): region_ |= occluder within the mesh; its px
  Status separable(const cv::Mat1b& region, int band) const;
  int slack() const { return std::max(options_.editSlack, 0); }

  VisibilityOptions options_;
  bool ready_ = false;
  ColorModel model_;
  LocalModels local_;
  cv::Mat1w probability_;  // local foreground probabilities, trimap box sized
  BandCut cut_;
  Trimap trimap_;
  Feather feather_;
  TriangleVisibility visible_;
  bool meshKnown_ = false;  // visible_ describes the mesh update() was given last
  int keyNextId_ = -1;      // node ids below this are the key frame's (never thinned)
  std::vector<double> keyAreas_;
  std::vector<cv::Vec3i> appended_;  // scratch: triangles with a node appended since the key
  cv::Mat3b colour_;
  cv::Mat1b region_, coverage_;  // trimap box sized, full resolution; coverage_ a view of:
  cv::Mat1b coverageBuffer_;
  cv::Rect coverageBox_;
  cv::Mat1b meshMask_, grown_, scratch_;  // views of the buffers below
  cv::Mat1b meshBuffer_, grownBuffer_, scratchBuffer_;
  cv::Mat1i components_;
  std::vector<uint8_t> attached_;
  cv::Mat1b occluder_;  // keepUnder()'s, for one update()
  cv::Rect occluderBox_;
};

}  // namespace retexture
