// SPDX-License-Identifier: GPL-3.0-or-later
// BandGraph: Boykov-Kolmogorov min cut over a trimap's unknown band, reused across frames.
#pragma once

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "retexture/status.hpp"
#include "visibility/trimap.hpp"

namespace retexture {

// Integer capacities of the cut (BandCut derives them from the ColorModel and its weights).
struct CutCosts {
  std::vector<int> data;  // per ColorModel bin: source minus sink capacity (> 0: foreground)
  // The same by foreground probability, kProbabilitySteps + 1 levels, for probability maps
  // (LocalModels): 16-bit, kProbabilityOne = 1, kNoProbability = no estimate at that pixel.
  static constexpr int kProbabilitySteps = 4096;
  static constexpr uint16_t kProbabilityOne = 0xfffe, kNoProbability = 0xffff;
  std::vector<int> probability;
  std::vector<int> orthogonal;   // n-link capacity by quantised squared colour difference
  std::vector<int> diagonal;     // the same divided by sqrt(2)
  float smoothIndexScale = 0.f;  // table index = min(d^2 * scale, size - 1)
  int hard = 0;                  // |t-link| of a T_F / T_B pixel: more than all its n-links

  bool empty() const { return data.empty() || orthogonal.empty() || diagonal.empty(); }
};

struct BandSolveReport {
  int bandPixels = 0;  // T_U cells of this call
  int nodes = 0;       // graph nodes: T_U plus the margin that lets later calls reuse the graph
  int marked = 0;      // nodes handed to mark_node on reuse
  bool reused = false;
  int64_t us = 0;
};

class BandGraph {
 public:
  BandGraph();
  ~BandGraph();
  BandGraph(const BandGraph&) = delete;
  BandGraph& operator=(const BandGraph&) = delete;
  // Movable: a key frame's visibility stage is built aside and moved into the engine.
  BandGraph(BandGraph&&) noexcept;
  BandGraph& operator=(BandGraph&&) noexcept;

  // trimap: labels and T_U cell list at any scale. colour: 3-channel 8-bit, colour(0, 0) is frame
  // pixel colourOrigin; a cell's colour is the mean of its scale x scale pixels (clipped to the
  // image). Nodes are the T_U cells and, while the band holds nearly still (all but a few
  // cells of it were nodes of the last rebuild), the cells within `margin` of them (8-connected);
  // a node outside T_U is tied to its terminal by costs.hard, and a T_U node's n-links to fixed
  // cells outside the graph are folded into its t-links, so T_F / T_B act as hard constraints.
  // When every T_U cell of this call is a node of the last rebuild (in label coordinates, which
  // move with the trimap's box), the graph, its flow and its search trees are kept and only the
  // capacities of cells whose label or colour changed are updated (Kohli-Torr dynamic cut);
  // otherwise, and after 240 reuses in a row, it is rebuilt. The data term is weighted by the scale
  // (a cell stands for scale^2 pixels but only scale px of outline).

  // foreground: labels-sized, 255 = T_F or T_U labelled foreground. Labels are the nodes
  // reachable from the source in the residual graph, the same for every maximum flow, so reuse
  // and rebuild agree exactly.
  // probability (optional): colour-sized foreground probabilities (LocalModels: kOne = 1, kNone =
  // no local model there). A cell's data term is then that of its pixels' mean probability, or
  // the colour table's where any of its pixels has none.
  Status solve(const Trimap& trimap, const cv::Mat3b& colour, cv::Point colourOrigin,
               const CutCosts& costs, int margin, bool forceRebuild, cv::Mat1b& foreground,
               BandSolveReport& report, const cv::Mat1w* probability = nullptr);

  void clear();
  // On reuse, a cell whose mean colour moved by at most this many levels in every channel keeps
  // last frame's colour, and one whose data term moved by at most this many capacity units keeps
  // last frame's, so that sensor noise changes no capacity: a still outline then costs almost no
  // augmentation and cannot flicker. 0 = off (reuse then equals a rebuild exactly).
  void setColourHysteresis(int levels) { hysteresis_ = levels; }

 private:
  int hysteresis_ = 0;
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace retexture
