// SPDX-License-Identifier: GPL-3.0-or-later
// H264Channel: the encode and decode pipelines (through OpenCV's GStreamer backend).
#include "generator/h264_channel.hpp"

#include <unistd.h>

#include <atomic>
#include <filesystem>

namespace retexture::synth {

namespace {
std::atomic<int> counter{0};
}

H264Channel::H264Channel() {
  path_ =
      (std::filesystem::temp_directory_path() /
       ("retexture-h264-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + ".mkv"))
          .string();
}

H264Channel::~H264Channel() {
  writer_.release();
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

Status H264Channel::open(cv::Size size, int kbps) {
  size_ = size;
  // A webcam's encoder: constant bitrate, no B-frames, low latency, one thread (deterministic).
  const std::string pipeline =
      "appsrc ! videoconvert ! video/x-raw,format=I420 ! x264enc bitrate=" + std::to_string(kbps) +
      " speed-preset=veryfast tune=zerolatency threads=1 sliced-threads=false key-int-max=" +
      std::to_string(kKeyInterval) + " ! h264parse ! matroskamux ! filesink location=" + path_;
  try {
    writer_.open(pipeline, cv::CAP_GSTREAMER, 0, kFps, size, true);
  } catch (const cv::Exception& e) {
    return Status::error(std::string("cannot start x264enc: ") + e.what());
  }
  if (!writer_.isOpened())
    return Status::error("cannot start x264enc (needs GStreamer with plugins-ugly)");
  return Status::success();
}

Status H264Channel::write(const cv::Mat3b& frame) {
  if (!writer_.isOpened()) return Status::error("the encoder is not open");
  if (frame.size() != size_) return Status::error("frame size differs from the stream's");
  writer_.write(frame);
  return Status::success();
}

Status H264Channel::finish(std::vector<cv::Mat3b>& decoded) {
  decoded.clear();
  writer_.release();  // sends end-of-stream and waits for the file
  std::error_code ec;
  bytes_ = static_cast<size_t>(std::filesystem::file_size(path_, ec));
  if (ec) return Status::error("no encoded stream at " + path_);
  const std::string pipeline = "filesrc location=" + path_ +
                               " ! matroskademux ! h264parse ! avdec_h264 max-threads=1 ! "
                               "videoconvert ! video/x-raw,format=BGR ! appsink sync=false";
  cv::VideoCapture reader;
  try {
    reader.open(pipeline, cv::CAP_GSTREAMER);
  } catch (const cv::Exception& e) {
    return Status::error(std::string("cannot start avdec_h264: ") + e.what());
  }
  if (!reader.isOpened())
    return Status::error("cannot start avdec_h264 (needs gstreamer1.0-libav)");
  cv::Mat frame;
  while (reader.read(frame)) {
    if (frame.type() != CV_8UC3 || frame.size() != size_)
      return Status::error("the decoder returned an unexpected frame");
    decoded.push_back(frame.clone());
  }
  std::filesystem::remove(path_, ec);
  return Status::success();
}

}  // namespace retexture::synth
