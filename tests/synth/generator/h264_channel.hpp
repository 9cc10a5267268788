// SPDX-License-Identifier: GPL-3.0-or-later
// H264Channel: passes a clip through H.264 at a webcam's bitrate (GStreamer x264enc, decoded
// with avdec_h264), single-threaded with fixed settings so that the result is reproducible.
#pragma once

#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "retexture/status.hpp"

namespace retexture::synth {

class H264Channel {
 public:
  H264Channel();
  ~H264Channel();
  H264Channel(const H264Channel&) = delete;
  H264Channel& operator=(const H264Channel&) = delete;

  // Starts an encode of `size` frames at `kbps` kbit/s and 30 frames/s into a temporary file.
  Status open(cv::Size size, int kbps);
  Status write(const cv::Mat3b& frame);
  // Ends the stream, decodes every frame into `decoded` (BGR) and removes the file.
  Status finish(std::vector<cv::Mat3b>& decoded);
  // Size of the encoded stream, known after finish().
  size_t bytes() const { return bytes_; }

  static constexpr double kFps = 30;
  static constexpr int kKeyInterval = 60;  // frames between IDR frames, as webcams send

 private:
  std::string path_;
  cv::Size size_;
  cv::VideoWriter writer_;
  size_t bytes_ = 0;
};

}  // namespace retexture::synth
