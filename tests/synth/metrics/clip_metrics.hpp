// SPDX-License-Identifier: GPL-3.0-or-later
// FrameMetrics and ClipMetrics: drift, coverage and jitter per frame and over a clip.
#pragma once

#include <vector>

namespace retexture::metrics {

struct FrameMetrics {
  int index = 0;
  double driftMedian = 0;  // texture px; NaN when no pixel could be measured
  double driftP90 = 0;
  double iou = 0;       // retextured (alpha >= 0.5) vs the true region
  double jitter = 0;    // median frame-to-frame change of a surface point's coordinate; NaN at 0
  double measured = 0;  // fraction of the true region whose drift was measured
};

struct ClipMetrics {
  // Means over frames 1..N-1 (frame 0 is the key frame, drift 0 by definition).
  double driftMedianMean = 0, driftP90Mean = 0;
  double driftMedianLast = 0, driftP90Last = 0;
  double iouMin = 0, iouMean = 0;  // over every frame
  double jitterMean = 0;
  double measuredMean = 0;
  std::vector<FrameMetrics> frames;
};

}  // namespace retexture::metrics
