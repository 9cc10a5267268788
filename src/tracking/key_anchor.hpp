// SPDX-License-Identifier: GPL-3.0-or-later
// KeyAnchor: pulls tracked nodes onto the key frame's appearance, so that drift cannot accumulate.
#pragma once

#include <Eigen/Sparse>
#include <memory>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "mapping/uv_map.hpp"
#include "render/uv_warper.hpp"
#include "tracking/band_pass.hpp"

namespace retexture {

struct AnchorOptions {
  int level = 1;               // pyramid level the alignment runs at (0 = full resolution)
  int window = 15;             // LK window at that level
  double maxCorrection = 2.0;  // full-resolution px; larger corrections are not trusted
  double highPassSigma = 4.0;  // px at that level; removes slowly varying shading
  double minEigen = 2e-4;      // LK's minimum eigenvalue: textureless nodes are not anchored
};

// Frame-to-frame tracking is a random walk. Each frame, the key frame is warped through the
// current mesh onto the current frame (the same piecewise-affine warp as the texture), and LK
// measures what misalignment is left between the two. That residual is referenced to the key
// frame, so correcting it keeps the error bounded instead of accumulating. Both images are
// high-passed first, because moving shading would otherwise bias the alignment.
class KeyAnchor {
 public:
  explicit KeyAnchor(const AnchorOptions& options = {}) : options_(options) {}

  // keyLuma: full-resolution key frame; region: its 0/255 region mask. onBoundary: per node; the
  // windows of outline nodes see background, so they are measured through their triangles.
  void setKey(const cv::Mat1b& keyLuma, const cv::Mat1b& region,
              const std::vector<cv::Point2f>& keyPositions, const std::vector<uint8_t>& onBoundary,
              const std::vector<cv::Vec3i>& triangles);
  // After a mesh edit: the new mesh over the same key frame (new nodes may lie outside its region).
  void setMesh(const std::vector<cv::Point2f>& keyPositions, const std::vector<uint8_t>& onBoundary,
               const std::vector<cv::Vec3i>& triangles);
  // Takes effect at the next setKey().
  void setOptions(const AnchorOptions& options) {
    options_ = options;
    keyHighPass_.release();
  }
  void reset() { keyHighPass_.release(); }
  bool ready() const { return !keyHighPass_.empty(); }

  // Refines positions in place; returns how many probes measured a usable residual.
  // The residual is measured by LK at probes (interior nodes, and the centroids of triangles with
  // an outline node, which carry those nodes); the node corrections are the smooth least-squares
  // fit to them through the mesh's barycentric weights.
  int refine(const cv::Mat1b& currentLuma, std::vector<cv::Point2f>& positions);

 private:
  struct Observation {
    cv::Vec3i nodes;  // a node probe repeats its node
    int count = 1;    // 1 for a node, 3 for a triangle centroid (equal barycentric weights)
    cv::Point2f d;    // measured residual at the working level
    double weight = 1.0;
  };

  bool solve(int n, Eigen::VectorXd& cx, Eigen::VectorXd& cy);

  AnchorOptions options_;
  cv::Mat1b keyHighPass_;                  // at options_.level
  UvMap keyIdentity_;                      // uv = key position at that level, coverage = key region
  std::vector<cv::Point2f> keyPositions_;  // at that level
  std::vector<cv::Vec3i> triangles_;
  std::vector<int> nodeProbes_;           // interior nodes measured directly
  std::vector<uint8_t> touchesBoundary_;  // per triangle: has an outline node
  std::vector<int> probeTriangles_;       // triangles measured at their centroid
  bool patternReady_ = false;             // solver_ has analysed the mesh's sparsity pattern
  std::vector<std::vector<std::pair<int, int>>> edges_;
  UvWarper warper_;
  UvMap warped_;
  cv::Mat1b current_, currentHighPass_, predicted_, regionMask_, keyed_;
  cv::Mat1b buffers_[2];  // kept under regionMask_ and keyed_
  HighPassBuffers highPass_;
  std::vector<cv::Point2f> scaled_, probes_, found_;
  std::vector<Observation> observations_;
  std::vector<Eigen::Triplet<double>> triplets_;
  // Held by pointer: Eigen's solvers cannot move, and a key frame's state is built aside and
  // moved into the engine.
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> solver_ =
      std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>();
  std::vector<uint8_t> status_;
  std::vector<float> error_;
};

}  // namespace retexture
