// SPDX-License-Identifier: GPL-3.0-or-later
// ClipFrameStore: compact I420 frames, the first ones in memory and the rest in an unlinked file.
#include "clip_frame_store.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace retexture_clip {

using retexture::FrameView;
using retexture::PixelFormat;
using retexture::Status;

ClipFrameStore::ClipFrameStore(int width, int height, retexture::YuvMatrix matrix,
                               bool limitedRange, size_t memoryBudget, std::string spillDir)
    : width_(width),
      height_(height),
      chromaWidth_((width + 1) / 2),
      chromaHeight_((height + 1) / 2),
      matrix_(matrix),
      limitedRange_(limitedRange),
      frameBytes_(static_cast<size_t>(width) * height +
                  2 * static_cast<size_t>(chromaWidth_) * chromaHeight_),
      memoryBudget_(memoryBudget),
      spillDir_(std::move(spillDir)) {}

ClipFrameStore::~ClipFrameStore() {
  if (spillFd_ >= 0) close(spillFd_);
}

FrameView ClipFrameStore::viewOf(uint8_t* data) const {
  FrameView view;
  view.format = PixelFormat::I420;
  view.matrix = matrix_;
  view.limitedRange = limitedRange_;
  view.width = width_;
  view.height = height_;
  const size_t luma = static_cast<size_t>(width_) * height_;
  const size_t chroma = static_cast<size_t>(chromaWidth_) * chromaHeight_;
  view.data[0] = data;
  view.data[1] = data + luma;
  view.data[2] = data + luma + chroma;
  view.stride[0] = width_;
  view.stride[1] = chromaWidth_;
  view.stride[2] = chromaWidth_;
  return view;
}

Status ClipFrameStore::openSpill() {
  std::string dir = spillDir_;
  if (dir.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    dir = tmp && *tmp ? tmp : "/tmp";
  }
  std::string path = dir + "/retexture-clip-frames-XXXXXX";
  spillFd_ = mkstemp(path.data());
  if (spillFd_ < 0)
    return Status::error("cannot create a frame cache in " + dir + ": " + std::strerror(errno));
  // Unlinked at once: the space comes back however the program ends.
  unlink(path.c_str());
  return Status::success();
}

Status ClipFrameStore::add(const FrameView& frame) {
  if (frame.format != PixelFormat::I420 || frame.width != width_ || frame.height != height_)
    return Status::error("frame " + std::to_string(count_) + " is not " + std::to_string(width_) +
                         "x" + std::to_string(height_) + " I420 (the stream changed size?)");
  std::vector<uint8_t> bytes(frameBytes_);
  const FrameView dst = viewOf(bytes.data());
  const int rows[3] = {height_, chromaHeight_, chromaHeight_};
  const int cols[3] = {width_, chromaWidth_, chromaWidth_};
  for (int p = 0; p < 3; ++p)
    for (int y = 0; y < rows[p]; ++y)
      std::memcpy(dst.data[p] + static_cast<size_t>(y) * dst.stride[p],
                  frame.data[p] + static_cast<size_t>(y) * frame.stride[p], cols[p]);
  if ((memory_.size() + 1) * frameBytes_ <= memoryBudget_ && spillFd_ < 0) {
    memory_.push_back(std::move(bytes));
  } else {
    if (spillFd_ < 0)
      if (Status st = openSpill(); !st) return st;
    const off_t offset = static_cast<off_t>((count_ - memory_.size()) * frameBytes_);
    size_t written = 0;
    while (written < frameBytes_) {
      const ssize_t n =
          pwrite(spillFd_, bytes.data() + written, frameBytes_ - written, offset + written);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0)
        return Status::error(std::string("cannot write the frame cache: ") + std::strerror(errno),
                             retexture::StatusCode::Internal);
      written += static_cast<size_t>(n);
    }
  }
  ++count_;
  return Status::success();
}

Status ClipFrameStore::frame(uint64_t index, FrameView& view) {
  if (index >= count_)
    return Status::error("frame " + std::to_string(index) + " is beyond the clip (" +
                         std::to_string(count_) + " frames)");
  if (index < memory_.size()) {
    view = viewOf(memory_[index].data());
    return Status::success();
  }
  scratch_.resize(frameBytes_);
  const off_t offset = static_cast<off_t>((index - memory_.size()) * frameBytes_);
  size_t done = 0;
  while (done < frameBytes_) {
    const ssize_t n = pread(spillFd_, scratch_.data() + done, frameBytes_ - done, offset + done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0)
      return Status::error(std::string("cannot read the frame cache: ") +
                               (n < 0 ? std::strerror(errno) : "short file"),
                           retexture::StatusCode::Internal);
    done += static_cast<size_t>(n);
  }
  view = viewOf(scratch_.data());
  return Status::success();
}

}  // namespace retexture_clip
