// SPDX-License-Identifier: GPL-3.0-or-later
// SpringFrameSolver: per-frame RotoTexture mapping: the texture re-deforms to each frame's normal
// field while tracked mesh nodes, as feature points, keep it from swimming (Fang & Hart III-C).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "mapping/spring_lattice.hpp"
#include "mapping/spring_network.hpp"
#include "mesh/mesh.hpp"
#include "retexture/status.hpp"
#include "shape/normal_field.hpp"

namespace retexture {

struct FrameSpringOptions {
  double coarseSpacing = 32.0;  // px: the per-frame network is the key frame's coarse lattice
  int iterations = 1;           // Gauss-Newton steps per frame, from the last frame's solution
  double featureWeight = 50.0;  // the paper's alpha
  // Feature points: at most one tracked node per cell of this many px (the paper tracks few).
  double featureSpacing = 64.0;
  double outsideWeight = 0.05;
  // Each coarse node drawn to its last solution with this weight (0: off): a temporal prior on
  // the per-frame solve, whose normals are re-estimated from each frame's noisy shading.
  double temporalWeight = 0.0;
  ShapeOptions shape;  // its sigmas are scaled to the quarter-resolution luma the frame uses
};

// Everything lives on the key frame's box: the coarse lattice's nodes are key-frame points that
// the tracked mesh carries into the frame (through the key triangle each lies in), so a node's
// coordinate V is the texture coordinate of a surface point and its change over time is what
// the temporal smoothing filters. The fine lattice follows as U = U_key + B (V - V_key): the key
// frame's detail stays and the frame's own shape deforms it at the coarse scale.
class SpringFrameSolver {
 public:
  // fine: the key frame's solved lattice (unplaced); light: the key frame's; keyLuma and keyMask
  // the key frame's, mesh at its key positions.
  Status setKey(const SpringLattice& fine, const LightModel& light, const cv::Mat1b& keyLuma,
                const cv::Mat1b& keyMask, const Mesh& mesh, const FrameSpringOptions& options);
  // After a mesh edit: which key triangle carries each coarse node, and the feature nodes.
  void setMesh(const Mesh& mesh);
  bool ready() const { return !vKey_.empty(); }

  // One frame: normals of luma inside coverage (box-sized, frame box `box`), rest lengths at the
  // nodes' current positions (from the mesh's `positions`), features at the stable nodes, then
  // Gauss-Newton from the last solution. v() is the result.
  Status solve(const cv::Mat1b& luma, const cv::Mat1b& coverage, cv::Rect box,
               const std::vector<cv::Point2f>& positions, const std::vector<uint8_t>& stable);
  const std::vector<cv::Vec2d>& v() const { return v_; }
  void setV(const std::vector<cv::Vec2d>& v) { v_ = v; }
  // The fine lattice for the coarse state v.
  void fineFor(const std::vector<cv::Vec2d>& v, SpringLattice& out) const;
  const NormalField& normals() const { return normals_; }
  cv::Point2f nodeAt(size_t i, const std::vector<cv::Point2f>& positions) const;

 private:
  void anchors(const std::vector<uint8_t>& stable, std::vector<SpringAnchor>& out) const;
  Status solveOn(const cv::Mat1b& luma, const cv::Mat1b& coverage, cv::Rect box,
                 const std::vector<cv::Point2f>& positions, const std::vector<uint8_t>& stable,
                 int iterations);

  FrameSpringOptions options_;
  LightModel light_;
  SpringLattice fine_, coarse_;
  Eigen::SparseMatrix<double> basis_;
  SpringNetwork network_;
  std::vector<cv::Vec2d> vKey_, v_;
  std::vector<cv::Vec3i> triangles_;
  std::vector<int> carrier_;         // per coarse node: triangle index
  std::vector<cv::Vec3d> bary_;      // its barycentric coordinates (may be negative outside)
  std::vector<int> features_;        // mesh node indices
  std::vector<cv::Point2f> keyPos_;  // mesh key positions
  NormalField normals_;
};

}  // namespace retexture
