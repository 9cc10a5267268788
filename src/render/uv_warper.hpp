// SPDX-License-Identifier: GPL-3.0-or-later
// UvWarper: moves the key frame's UV map onto the current frame through the mesh's triangles.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "mapping/uv_map.hpp"

namespace retexture {

class UvWarper {
 public:
  // For every pixel p inside a current triangle (a, b, c), with A the affine map taking the
  // current triangle onto the key triangle: uv(p) = keyMap.uv(A p), bilinearly. Coverage is
  // keyMap.coverage at A p. The key map is always the source, so nothing is resampled twice.
  // Triangles with a degenerate or flipped current shape are skipped. out.box is clipped to frame.
  // out.box spans the mesh and `extend` (e.g. where the visibility cut found region beyond the
  // mesh); pixels outside every triangle get uv extrapolated from a neighbouring triangle.
  void warp(const UvMap& keyMap, const std::vector<cv::Point2f>& keyPositions,
            const std::vector<cv::Point2f>& currentPositions,
            const std::vector<cv::Vec3i>& triangles, cv::Size frameSize, UvMap& out,
            cv::Rect extend = cv::Rect());

 private:
  cv::Mat1i triIndex_;  // scratch: triangle index + 1 per box pixel, 0 = none
};

}  // namespace retexture
