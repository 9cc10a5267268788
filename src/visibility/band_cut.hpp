// SPDX-License-Identifier: GPL-3.0-or-later
// BandCut: the visibility-shift graph cut inside the trimap's unknown band (Guo et al., Fig. 4).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "retexture/status.hpp"
#include "visibility/band_graph.hpp"
#include "visibility/color_model.hpp"
#include "visibility/trimap.hpp"

namespace retexture {

struct BandCutOptions {
  double lambda = 1.0;        // weight of the colour data term (nats)
  double gamma = 50.0;        // weight of the contrast-sensitive smoothness (GrabCut's value)
  double maxDataCost = 20.0;  // clamp of D_bg - D_fg, nats
  // Cells of slack kept around T_U while the band holds still, so that the jitter of a still
  // subject reuses the graph (at the trimap's scale; see BandGraph).
  int margin = 1;
  bool forceRebuild = false;  // rebuild the graph every call (to measure what reuse saves)
  // A trimap at scale > 1 is cut there first; the outline is then refined by a second cut at
  // full resolution over the pixels within refineRadius px of the coarse outline (scale 2, or
  // scale 4 with midRadius 0).
  int refineRadius = 2;
  // > 0: a scale-4 trimap is cut at 4, then at 2 over the cells within midRadius cells of that
  // outline, then at 1 over the pixels within midRadius px of the scale-2 outline. Each level
  // places the outline to within a cell of the next, so radius 1 suffices and the bands are
  // half as wide as the one refineRadius 2 px needs after scale 4.
  int midRadius = 1;
  // Slack px around the full-resolution band, so that its graph can be reused. The coarse
  // outline moves by whole cells somewhere nearly every frame, so on the rig slack only made the
  // fine graph larger (720p: 1.13 ms CPU per cut without, 1.44 ms with 2 px).
  int fineMargin = 0;
  // Levels of cell-colour change ignored while a graph is reused (see BandGraph); 0 = off.
  int colourHysteresis = 0;
};

struct BandCutReport {
  int bandPixels = 0;  // T_U area in frame pixels (cells * scale^2)

  int nodes = 0;                      // graph nodes of every level together
  bool reused = false;                // every level reused its graph
  int64_t us = 0;                     // the whole call
  BandSolveReport coarse, mid, fine;  // coarse is empty at scale 1, mid unless 4 -> 2 -> 1
};

class BandCut {
 public:
  explicit BandCut(const BandCutOptions& options = {}) : options_(options) { setOptions(options); }

  // Tabulates the integer capacities; call once per key frame (and after setOptions).
  Status setModel(const ColorModel& model);
  void setOptions(const BandCutOptions& options);
  const BandCutOptions& options() const { return options_; }

  // colour: the current frame (same colour space as the model), colour(0, 0) = frame pixel
  // colourOrigin, covering trimap.box. region: trimap.box-sized at full resolution, 255 = T_F +
  // T_U cut foreground. probability (optional): colour-sized local foreground probabilities
  // (LocalModels::probability), the data term wherever they reach (see BandGraph::solve).
  Status solve(const Trimap& trimap, const cv::Mat3b& colour, cv::Point colourOrigin,
               cv::Mat1b& region, BandCutReport& report, const cv::Mat1w* probability = nullptr);

  const CutCosts& costs() const { return costs_; }

 private:
  void tabulate();
  // The full-resolution problem along the coarse outline: fineTrimap_ from coarse_ result.
  // The next level's trimap (at `scale`, band `radius` cells) from a coarser level's result.
  void refineProblem(const Trimap& coarse, const cv::Mat1b& coarseForeground, int scale, int radius,
                     Trimap& out);

  BandCutOptions options_;
  ColorModel model_;
  CutCosts costs_;
  BandGraph coarse_, mid_, fine_;
  Trimap midTrimap_, fineTrimap_;
  cv::Mat1b coarseForeground_, midForeground_;
  std::vector<int> rowStart_;
  std::vector<cv::Point> sorted_;
};

}  // namespace retexture
