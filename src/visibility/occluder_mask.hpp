// SPDX-License-Identifier: GPL-3.0-or-later
// OccluderMask: what is in front of the tracked surface, from the tracker's outliers cleaned by a
// graph cut with its own colour model.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "mapping/uv_map.hpp"
#include "retexture/frame_view.hpp"
#include "retexture/status.hpp"
#include "visibility/feather.hpp"

namespace retexture {

struct OccluderOptions {
  int cell = 4;               // frame px per cell of the cut
  int reachPx = 80;           // frame px around the outliers within which the cut may find occluder
  int minOutlierCells = 4;    // fewer outlier cells: nothing in front, nothing is done
  double outlierShare = 0.5;  // a cell with this share of outlier px is an outlier cell
  // Data terms, nats per cell. An outlier cell pulls towards the occluder, a cell that fits the
  // key (weakly: a flat occluder on flat fabric fits too) towards the surface; without evidence
  // the surface is favoured by `bias`.
  double outlierEvidence = 4.0;
  double inlierEvidence = 1.0;
  double bias = 1.0;
  double smoothness = 2.5;  // across an edge between cells of equal colour (contrast-sensitive)
  double maxCost = 12.0;    // colour costs are clamped to this
  // Occluder colours: from outlier cells whose colour the surface seldom shows (rarer than this
  // share of the key region's pixels), blended in with this weight each frame, forgotten after
  // forgetAfter frames without an occluder.
  double confidentShare = 0.97;
  double minConfident = 0.2;  // of the outlier cells, or it is a surface that changed
  double refresh = 0.5;
  int forgetAfter = 15;
  int grow = 1;  // px the occluder grows by before it is feathered (its cells are coarse)
  FeatherOptions feather;

  Status check() const;
};

struct OccluderReport {
  bool ran = false;        // there were outliers and an occluder colour model: the cut ran
  int outlierCells = 0;    // cells inside the outline with outlier evidence
  int confidentCells = 0;  // of those: coloured unlike the surface (the occluder model's samples)
  int nodes = 0;           // cells of the cut
  int occluderCells = 0;   // cells the cut labels occluder
  int pixels = 0;          // frame px of the mask at >= 1/2
  int64_t us = 0;
};

// Pixels inside the tracked outline whose appearance contradicts the registered key appearance
// (the dense tracker's outliers) and whose colour matches an occluder (a hand, a cup) form the
// mask. The cut runs on cells over the outline's interior near the outliers: data = colour (the
// key region's histogram against the occluder's, learnt from the confident outliers) + the
// outlier evidence; smoothness is contrast-sensitive. The composite leaves the mask untouched;
// the mesh under it stays.
class OccluderMask {
 public:
  explicit OccluderMask(const OccluderOptions& options = {});
  ~OccluderMask();
  OccluderMask(const OccluderMask&) = delete;
  OccluderMask& operator=(const OccluderMask&) = delete;
  // Movable: a key frame's mask is learnt aside and moved into the engine.
  OccluderMask(OccluderMask&&) noexcept;
  OccluderMask& operator=(OccluderMask&&) noexcept;

  void setOptions(const OccluderOptions& options) { options_ = options; }
  // At the key frame: the surface's colours from the region (8-bit, non-zero = region).
  Status learn(const FrameView& keyFrame, const cv::Mat1b& region);
  bool ready() const { return learnt_; }
  // Forget the occluder (its colours and the mask).
  void clear();

  // positions, triangles: the tracked mesh (its outline bounds the mask). outliers: 255 where the
  // tracker's samples fit neither the key nor the previous frame, over outlierBox (frame px).
  Status update(const FrameView& frame, const std::vector<cv::Point2f>& positions,
                const std::vector<cv::Vec3i>& triangles, const cv::Mat1b& outliers,
                const cv::Rect& outlierBox, OccluderReport& report);

  bool empty() const { return box_.empty(); }
  cv::Rect box() const { return box_; }            // frame px
  const cv::Mat1b& mask() const { return mask_; }  // box-sized, 0..255 feathered
  // The cut's cells of the last update (255 = occluder) over cellBox() (frame px), for tests.
  const cv::Mat1b& cells() const { return labels_; }
  cv::Rect cellBox() const { return cellBox_; }
  // map.coverage *= 1 - mask, where they overlap.
  void apply(UvMap& map) const;
  // coverage (over coverageBox, frame px) *= 1 - mask (over maskBox), where they overlap.
  static void leaveUntouched(cv::Mat1b& coverage, const cv::Rect& coverageBox,
                             const cv::Mat1b& mask, const cv::Rect& maskBox);

 private:
  static constexpr int kBins = 8 * 16 * 16;  // Y' 8 levels, Cr and Cb 16
  using Histogram = std::array<float, kBins>;
  static int binOf(const uint8_t* c) { return (c[0] >> 5) << 8 | (c[1] >> 4) << 4 | (c[2] >> 4); }
  // costs = -log of the histogram smoothed over neighbouring bins, clamped.
  void tabulate(const Histogram& h, std::vector<float>& costs) const;
  void noOccluder();
  // Outline cells (inside_) and outlier shares (share_) over the cell grid gridBox_.
  bool buildGrid(const FrameView& frame, const std::vector<cv::Point2f>& positions,
                 const std::vector<cv::Vec3i>& triangles, const cv::Mat1b& outliers,
                 const cv::Rect& outlierBox);
  // Cells near the outliers (active_) and their mean colours; false: nothing to cut.
  Status cellColours(const FrameView& frame, OccluderReport& report);
  void learnOccluder(OccluderReport& report);
  void cut(OccluderReport& report);
  void dropUnsupported();
  Status render(const FrameView& frame, OccluderReport& report);

  OccluderOptions options_;
  bool learnt_ = false;
  std::vector<float> surfaceCost_, occluderCost_;
  float confidentCost_ = 0.f;  // surface cost above which a colour is the occluder's
  Histogram occluder_{};
  bool hasOccluder_ = false;
  int framesWithout_ = 0;

  cv::Rect gridBox_;                            // frame px, aligned to the cells
  cv::Rect cellBox_;                            // the active part of the grid, frame px
  cv::Mat1b inside_, share_, active_, labels_;  // cells of gridBox_ / cellBox_
  cv::Mat3b colour_, cellColour_;
  cv::Mat1i nodeOf_, components_;
  std::vector<int> node_;     // cell index (in cellBox_) of each graph node
  std::vector<int> support_;  // outlier cells per occluder piece
  struct Graph;
  std::unique_ptr<Graph> graph_;
  Feather feather_;
  cv::Mat1b hard_;
  cv::Rect box_;
  cv::Mat1b mask_;
  // Grow-only buffers that the per-frame views above live in (no allocation once warmed up).
  cv::Mat1b buffers_[7];
  cv::Mat3b colourBuffer_, cellColourBuffer_;
  cv::Mat1i nodeBuffer_, componentBuffer_;
};

}  // namespace retexture
