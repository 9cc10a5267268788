// SPDX-License-Identifier: GPL-3.0-or-later
// FrameMetrics and ClipMetrics: drift, coverage and jitter per frame and over a clip.
#pragma once

#include <vector>

namespace retexture::metrics {

struct FrameMetrics {
  int index = 0;
  double driftMedian = 0;  // texture px; NaN when no pixel could be measured
  double driftP90 = 0;
  double iou = 0;     // retextured (alpha >= 0.5) vs the true region
  double jitter = 0;  // median frame-to-frame change of a surface point's coordinate; NaN at 0
  // The same with the change averaged over 5x5 pixels first: the code's quarter-pixel
  // quantisation is white from pixel to pixel (a perfect tracker's `jitter` is about 0.1 px),
  // a tracker's change is smooth over the surface, so the mean keeps the one and not the other.
  double jitterSmooth = 0;
  double measured = 0;  // fraction of the true region whose drift was measured
  // Occluder pixels (in front of the region, from the ground truth) with alpha >= 0.5, as a
  // fraction of them; NaN when fewer than kMinPixels are occluded.
  double occluderTextured = 0;
  int occluderPixels = 0;
  // Drift of the returning surface only: key-frame points that were out of view at some frame
  // since the key frame and are visible now. NaN when fewer than kMinPixels were measured.
  double returnedMedian = 0, returnedP90 = 0;
  int returnedPixels = 0;
  static constexpr int kMinPixels = 100;
};

struct ClipMetrics {
  // Means over frames 1..N-1 (frame 0 is the key frame, drift 0 by definition).
  double driftMedianMean = 0, driftP90Mean = 0;
  double driftMedianLast = 0, driftP90Last = 0;
  double iouMin = 0, iouMean = 0;  // over every frame
  double jitterMean = 0, jitterSmoothMean = 0;
  double measuredMean = 0;
  // Over the frames that have occluder pixels / returning surface (NaN if none has).
  double occluderTexturedMax = 0, occluderTexturedMean = 0;
  double returnedMedianMean = 0, returnedP90Mean = 0, returnedMedianLast = 0;
  double returnedMedianMax = 0;
  int occludedFrames = 0, returnedFrames = 0;
  std::vector<FrameMetrics> frames;
};

}  // namespace retexture::metrics
