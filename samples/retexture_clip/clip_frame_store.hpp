// SPDX-License-Identifier: GPL-3.0-or-later
// ClipFrameStore: a decoded clip's I420 frames, in memory up to a budget and then in a temp file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "retexture/clip_retexturer.hpp"

namespace retexture_clip {

class ClipFrameStore : public retexture::ClipFrames {
 public:
  // Frames beyond `memoryBudget` bytes go to an unlinked file in `spillDir` (empty: $TMPDIR or
  // /tmp), so that a long clip needs disk, not RAM, for every frame.
  ClipFrameStore(int width, int height, retexture::YuvMatrix matrix, bool limitedRange,
                 size_t memoryBudget, std::string spillDir = {});
  ~ClipFrameStore() override;
  ClipFrameStore(const ClipFrameStore&) = delete;
  ClipFrameStore& operator=(const ClipFrameStore&) = delete;

  // Appends a copy of an I420 frame of the store's size.
  retexture::Status add(const retexture::FrameView& frame);

  uint64_t count() const override { return count_; }
  retexture::Status frame(uint64_t index, retexture::FrameView& view) override;

  int width() const { return width_; }
  int height() const { return height_; }
  uint64_t framesInMemory() const { return memory_.size(); }
  size_t frameBytes() const { return frameBytes_; }

 private:
  retexture::Status openSpill();
  retexture::FrameView viewOf(uint8_t* data) const;

  int width_;
  int height_;
  int chromaWidth_;
  int chromaHeight_;
  retexture::YuvMatrix matrix_;
  bool limitedRange_;
  size_t frameBytes_;
  size_t memoryBudget_;
  std::string spillDir_;
  std::vector<std::vector<uint8_t>> memory_;
  int spillFd_ = -1;
  uint64_t count_ = 0;
  std::vector<uint8_t> scratch_;  // the spilled frame last read
};

}  // namespace retexture_clip
