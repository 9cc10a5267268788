// SPDX-License-Identifier: GPL-3.0-or-later
// UvWarper: moves the key frame's UV map onto the current frame through the mesh's triangles.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "mapping/uv_map.hpp"

namespace retexture {

class UvWarper {
 public:
  // Per frame, for the implementation: a usable current triangle and its map onto the key one.
  struct Affine {
    float a, b, c, d, e, f;  // key = (a x + b y + c, d x + e y + f)
  };
  struct Triangle {
    cv::Point2f p[3];  // current position, box coordinates
    float ymin, ymax;
  };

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
  // Fills affines_ and tris_ (box coordinates) from the triangles that can be drawn.
  void collectTriangles(const std::vector<cv::Point2f>& keyPositions,
                        const std::vector<cv::Point2f>& currentPositions,
                        const std::vector<cv::Vec3i>& triangles, cv::Point keyTl, cv::Point boxTl);

  cv::Mat1i triIndex_;  // scratch: triangle index + 1 per box pixel, 0 = none
  // Scratch kept across frames, so that a warp allocates nothing once they have grown.
  std::vector<Affine> affines_;
  std::vector<Triangle> tris_;
  std::vector<int> firstId_;  // per box row: its first triangle index + 1, 0 = none
};

}  // namespace retexture
