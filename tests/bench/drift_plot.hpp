// SPDX-License-Identifier: GPL-3.0-or-later
// DriftPlot: median drift over frames, one line per method, drawn with OpenCV.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "bench_row.hpp"

namespace retexture::bench {

class DriftPlot {
 public:
  // One panel for `scene` from its measured rows at `width` x `height`.
  static cv::Mat3b draw(const std::vector<BenchRow>& rows, const std::string& scene, int width,
                        int height);
  // Panels tiled two per line.
  static cv::Mat3b tile(const std::vector<cv::Mat3b>& panels);
};

}  // namespace retexture::bench
