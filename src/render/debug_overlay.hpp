// SPDX-License-Identifier: GPL-3.0-or-later
// DebugOverlay: draws the tracked mesh, flagged nodes and the region outline onto a frame.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "retexture/frame_view.hpp"

namespace retexture {

class DebugOverlay {
 public:
  // Mesh edges in white, nodes flagged 0 in `stable` as red dots, outline (boundary nodes) in
  // green.
  static void draw(FrameView& frame, const std::vector<cv::Point2f>& positions,
                   const std::vector<cv::Vec3i>& triangles, const std::vector<uint8_t>& stable,
                   const std::vector<uint8_t>& onBoundary);

  // The outline of the visibility band (cells of `labels` equal to 128, each `scale` px square,
  // labels(0, 0) at frame pixel box.tl()) in yellow.
  // The normal field (box-sized, unit, x right, y down, z to the viewer; box in frame
  // coordinates) as cyan needles every `step` px, each the normal's image-plane part at 2 step
  // px per unit, and a dot where it faces the viewer.
  static void drawNormals(FrameView& frame, const cv::Mat3f& normals, cv::Rect box, int step);

  static void drawBand(FrameView& frame, const cv::Mat1b& labels, cv::Rect box, int scale);
};

}  // namespace retexture
