// SPDX-License-Identifier: GPL-3.0-or-later
// MatClip: a clip held as BGR images, as ClipFrames for the ClipRetexturer and as its ClipOutput.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "retexture/clip_retexturer.hpp"

namespace retexture::bench {

class MatClip : public ClipFrames, public ClipOutput {
 public:
  std::vector<cv::Mat3b> input;   // the frames
  std::vector<cv::Mat3b> output;  // what write() received, by index (left empty: keep nothing)
  bool keep = true;

  uint64_t count() const override { return input.size(); }
  Status frame(uint64_t index, FrameView& view) override {
    if (index >= input.size()) return Status::error("no frame " + std::to_string(index));
    view = viewOf(input[index]);
    return Status::success();
  }
  Status write(uint64_t index, const FrameView& f, const FrameView*) override {
    if (!keep) return Status::success();
    if (output.size() < input.size()) output.resize(input.size());
    const cv::Mat3b m(f.height, f.width, reinterpret_cast<cv::Vec3b*>(f.data[0]), f.stride[0]);
    m.copyTo(output[index]);
    return Status::success();
  }
  static FrameView viewOf(const cv::Mat3b& bgr) {
    FrameView v;
    v.format = PixelFormat::BGR;
    v.width = bgr.cols;
    v.height = bgr.rows;
    v.data[0] = const_cast<uint8_t*>(bgr.data);
    v.stride[0] = static_cast<int>(bgr.step[0]);
    return v;
  }
};

}  // namespace retexture::bench
