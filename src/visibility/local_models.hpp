// SPDX-License-Identifier: GPL-3.0-or-later
// LocalModels: Video SnapCut's colour windows along the outline, each blended with a shape prior.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "mesh/mesh.hpp"
#include "retexture/status.hpp"
#include "visibility/band_graph.hpp"
#include "visibility/color_model.hpp"
#include "visibility/trimap.hpp"

namespace retexture {

struct LocalModelsOptions {
  int window = 48;             // px side of a square window; 0 = none (the global model only)
  double overlap = 1.0 / 3.0;  // of the side, shared by neighbouring windows along the outline
  int gap = 2;                 // px either side of the key outline left out of the colour samples
  // Samples' worth of the global model's answer in every bin: a colour the window saw little of
  // at the key frame (a table that comes into view later) gets the global model's answer.
  double prior = 1.0;
  // Shape confidence (Bai et al. 2009, eq. 3): sigma_s = sigmaMin up to colour confidence
  // fCutoff, then rising as (f_c - fCutoff)^2 to the window's side at f_c = 1. A window whose
  // colours do not separate follows the tracked shape; one whose colours do follows the colours.
  double sigmaMin = 2.0;  // px
  double fCutoff = 0.85;

  Status check() const;
};

// One window: attached at the key frame to a point of the region's outline, carried by the mesh.
struct LocalWindow {
  cv::Point2f key;              // centre in the key frame
  cv::Point2f centre;           // centre in the current frame (place())
  cv::Vec3i nodes{-1, -1, -1};  // the key mesh's nodes nearest to key: it moves as they do
  cv::Vec3f weights;            // their inverse-distance weights, summing to 1
  float separability = 0.f;     // f_c: how well the window's colours tell its own key pixels apart
  float sigma = 0.f;            // sigma_s, px
  std::vector<uint8_t> probability;  // per colour bin: p_c(foreground) * 255
};

class LocalModels {
 public:
  // Y' 4 bits, Cr and Cb 5 bits: chroma tells white from cream, luma varies with the light.
  static constexpr int kBins = 1 << 14;
  static int binOf(const uint8_t* c) { return (c[0] >> 4) << 10 | (c[1] >> 3) << 5 | c[2] >> 3; }
  static constexpr uint16_t kOne = CutCosts::kProbabilityOne;  // probability 1 in the map
  static constexpr uint16_t kNone = CutCosts::kNoProbability;  // no window reaches the pixel

  // colour: the key frame's Y'CrCb crop (see FrameColour), colour(0, 0) = frame pixel origin;
  // region: crop-sized, non-zero = the region. Places windows along every outline of the region
  // and learns each window's colour model from the region's and the background's pixels in it.
  // global (optional): the stage's global model, the prior of every window.
  Status learn(const cv::Mat3b& colour, cv::Point origin, const cv::Mat1b& region,
               const LocalModelsOptions& options, const ColorModel* global = nullptr);
  void clear() { windows_.clear(); }
  bool empty() const { return windows_.empty(); }

  // Moves the windows with the mesh (mesh.positions: key positions, positions: current ones).
  // A changed topology re-attaches every window to the key mesh.
  void place(const Mesh& mesh, const std::vector<cv::Point2f>& positions);

  // SnapCut's merged foreground probability over the pixels of the trimap's T_U cells:
  // p = f_s M + (1 - f_s) p_c per window, blended over the windows that reach a pixel with
  // weights 1 / (|x - c_k| + 1). colour: trimap.box's Y'CrCb crop; meshMask: the tracked mesh
  // rasterised over trimap.box (M); positions and triangles: the mesh the trimap was built from
  // (the outline the distance d is measured to). out: trimap.box sized, p * kOne, kNone where no
  // window reaches (and outside T_U).
  void probability(const Trimap& trimap, const std::vector<cv::Point2f>& positions,
                   const std::vector<cv::Vec3i>& triangles, const cv::Mat3b& colour,
                   const cv::Mat1b& meshMask, cv::Mat1w& out);

  const std::vector<LocalWindow>& windows() const { return windows_; }
  float separabilityMin() const;
  float separabilityMean() const;

 private:
  void learnWindow(const cv::Mat3b& colour, cv::Point origin, const cv::Mat1b& region,
                   const cv::Mat1f& distance, LocalWindow& w);
  void globalPrior(const ColorModel* global);
  void attach(const Mesh& mesh);
  // Farthest distance to the outline measured; beyond, every pixel counts as this far (f_s is
  // near 1 there for a tight prior, and a loose one lets the colours decide either way).
  float shapeReach(int scale) const { return 0.25f * options_.window + scale; }
  void nearestSegments(const Trimap& trimap, const std::vector<cv::Point2f>& positions,
                       const std::vector<cv::Vec3i>& triangles);
  void blendWindow(const LocalWindow& w, const Trimap& trimap, const cv::Mat3b& colour,
                   const cv::Mat1b& meshMask);

  LocalModelsOptions options_;
  std::vector<LocalWindow> windows_;
  std::vector<float> offsetWeight_;  // window-sized: 1 / (|x - c| + 1)
  std::vector<float> shape_;  // f_s = 1 - exp(-t) by t = d^2 / sigma_s^2 (kShapeSteps a unit)
  std::vector<cv::Vec3i> topology_;  // the triangles the windows are attached to
  std::vector<float> fg_, bg_;       // learn(): one window's histograms
  std::vector<float> prior_;         // learn(): the global model's p(foreground) by bin
  // Per frame, over trimap.box.
  std::vector<cv::Vec4f> segments_;  // current outline edges (x0, y0, x1, y1)
  cv::Mat1i cellSegment_;            // per trimap cell: nearest outline edge, or -1
  cv::Mat1f cellDistance2_;
  std::vector<float> distance2_, sum_, weight_;  // per pixel of trimap.box (T_U cells only)
};

}  // namespace retexture
