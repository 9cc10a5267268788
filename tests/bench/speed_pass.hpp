// SPDX-License-Identifier: GPL-3.0-or-later
// SpeedPass: one clip at one size through the engine, the compositing floor and DIS, frame by
// frame.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/video/tracking.hpp>

#include "retexture/engine.hpp"
#include "retexture/status.hpp"
#include "speed_row.hpp"

namespace retexture::bench {

class SpeedPass {
 public:
  // `config` has the texture and the key mask (at the frames' size); `keyFrame` is frame 0.
  SpeedPass(const EngineConfig& config, const cv::Mat3b& keyFrame);
  Status start();
  // The three take turns on each frame, so that machine load hits them alike: the engine
  // (allocations counted after the key frame), a second engine fed the key frame again (its
  // mesh never moves: warp + composite of the same region is the floor), and DIS-fast.
  void add(const cv::Mat3b& frame);
  void finish(SpeedRow& row) const;

 private:
  void engineFrame();
  void floorFrame();
  void flowFrame();

  EngineConfig config_;
  cv::Mat3b key_, work_, floorWork_;
  cv::Mat1b gray_, previousGray_;
  cv::Mat2f flow_;
  std::unique_ptr<Engine> engine_, floor_;
  cv::Ptr<cv::DISOpticalFlow> dis_;
  int index_ = 0;
  StageTiming timing_;
  double keyMs_ = -1, maxAllMs_ = 0, floorSum_ = 0, disSum_ = 0, allocBytes_ = 0;
  int floorFrames_ = 0, untracked_ = 0, nodeFrames_ = 0;
  int64_t nodeSum_ = 0;
  uint64_t allocSum_ = 0, allocMax_ = 0;
};

}  // namespace retexture::bench
