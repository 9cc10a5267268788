// SPDX-License-Identifier: GPL-3.0-or-later
// RegistrationSamples: the key frame's region pixels per pyramid level, each bound to its triangle.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "tracking/box_pyramid.hpp"

namespace retexture {

// One pixel of the key region at one pyramid level. Its current position is the barycentric
// combination of its triangle's current node positions: the same piecewise-affine warp as the
// texture, so registering these pixels registers exactly what is drawn.
struct RegistrationSample {
  int triangle = 0;
  cv::Vec3f bary;         // weights of the triangle's three nodes
  float keyValue = 0.f;   // key luma at this level
  float prevValue = 0.f;  // the previous frame's registered appearance of this pixel
  bool hasPrev = false;   // prevValue holds a trusted value
  float weight = 1.f;     // the robust weight of the last solve (0 = outlier)
};

struct SampleLevel {
  int level = 0;         // pyramid level (px at this level = full-res px / 2^level)
  cv::Rect box;          // the key region's box at this level, in this level's px of the frame
  float contrast = 0.f;  // robust spread of the key values: 1.4826 * median |value - median|
  int step = 1;          // level px between samples (the thinning grid)
  std::vector<RegistrationSample> samples;
};

class RegistrationSamples {
 public:
  // keyPyramid: the key luma over the region's box; region: full-frame 0/255 mask. Pixels of the
  // region that no triangle covers are not sampled. Levels coarser than minSamples are dropped;
  // finer levels are thinned on a regular grid to at most maxSamples.
  static std::vector<SampleLevel> build(const BoxPyramid& keyPyramid, const cv::Mat1b& region,
                                        const std::vector<cv::Point2f>& keyPositions,
                                        const std::vector<cv::Vec3i>& triangles, int finestLevel,
                                        int maxSamples, int minSamples);

 private:
  static float robustSpread(const std::vector<RegistrationSample>& samples);
  static SampleLevel buildLevel(const BoxPyramid::Level& key, const cv::Mat1b& region, int level,
                                const std::vector<cv::Point2f>& keyPositions,
                                const std::vector<cv::Vec3i>& triangles, int maxSamples);
};

}  // namespace retexture
