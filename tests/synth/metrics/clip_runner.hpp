// SPDX-License-Identifier: GPL-3.0-or-later
// ClipRunner: renders a scene once per frame, feeds every method and measures each of them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "generator/scene_config.hpp"
#include "metrics/clip_metrics.hpp"
#include "metrics/retexture_method.hpp"

namespace retexture::metrics {

struct MethodResult {
  std::string name;
  std::string error;      // the first failure; the method was dropped from then on
  ClipMetrics metrics;    // empty unless measuring
  StageTimes meanUs;      // per frame, frames 1..N-1
  int64_t initUs = 0;     // frame 0's initialisation
  int64_t mappingUs = 0;  // of which the texture coordinates
  double nodes = 0, trackedNodes = 0, unstable = 0, repaired = 0, bandPixels = 0;  // means
  double cutUs = 0;                      // mean graph-cut time
  int nodesAdded = 0, nodesRemoved = 0;  // totals
  int untrackedFrames = 0;               // frames whose state was not Tracking
};

class ClipRunner {
 public:
  // measure = false: speed only (no fine output, no decoding).
  explicit ClipRunner(const synth::SceneConfig& config, bool measure = true);
  void add(std::unique_ptr<RetextureMethod> method);
  Status run();
  const std::vector<MethodResult>& results() const { return results_; }
  double renderMsPerFrame() const { return renderMs_; }
  // Keeps every rendered image (e.g. for a palindrome run afterwards).
  void keepImages(bool keep) { keepImages_ = keep; }
  const std::vector<cv::Mat3b>& images() const { return images_; }
  const cv::Mat1b& keyMask() const { return keyMask_; }

 private:
  Status runFrames();

  synth::SceneConfig config_;
  bool measure_;
  std::vector<std::unique_ptr<RetextureMethod>> methods_;
  std::vector<MethodResult> results_;
  double renderMs_ = 0;
  bool keepImages_ = false;
  std::vector<cv::Mat3b> images_;
  cv::Mat1b keyMask_;
};

}  // namespace retexture::metrics
