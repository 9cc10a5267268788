// SPDX-License-Identifier: GPL-3.0-or-later
// RetextureMethod: anything that retextures a clip with the coordinate textures (engine,
// baselines).
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "generator/clip_frame.hpp"
#include "metrics/coordinate_texture.hpp"
#include "retexture/frame_stats.hpp"
#include "retexture/status.hpp"

namespace retexture::metrics {

struct MethodContext {
  const CoordinateTexture* texture = nullptr;
  std::string coarsePath, finePath;  // the textures as PNG files
  std::string maskPath;              // the key frame's true region as an 8-bit PNG
  cv::Size size;
  bool measure = true;  // false: speed only, the fine output may be left empty
};

class RetextureMethod {
 public:
  virtual ~RetextureMethod() = default;
  virtual std::string name() const = 0;
  virtual Status start(const MethodContext& context) = 0;
  // Retextures frame.image twice, with the coarse and with the fine texture. Only the perfect
  // reference may read the ground truth; others read frame.image (and nothing else).
  // stats.us.total is the method's own time per frame in microseconds.
  virtual Status process(const synth::ClipFrame& frame, cv::Mat3b& coarse, cv::Mat3b& fine,
                         FrameStats& stats) = 0;
  // Frames of delay: with 1, process() returns the previous frame's output (nothing at the
  // first frame) and flush() the last one's.
  virtual int latency() const { return 0; }
  virtual Status flush(cv::Mat3b& coarse, cv::Mat3b& fine, FrameStats& stats) {
    (void)coarse, (void)fine, (void)stats;
    return Status::success();
  }
};

}  // namespace retexture::metrics
