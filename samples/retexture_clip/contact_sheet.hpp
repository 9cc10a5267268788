// SPDX-License-Identifier: GPL-3.0-or-later
// ContactSheet: a PNG of before/after thumbnails at the key frame and at evenly spaced frames.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "retexture/clip_retexturer.hpp"

namespace retexture_clip {

class ContactSheet {
 public:
  // The frames shown: the key frame and `columns - 1` others spread evenly over 0..count-1.
  static std::vector<uint64_t> pick(uint64_t count, uint64_t keyFrame, int columns);
  // A BGR copy of an I420 or packed RGB frame (odd sizes lose their last row/column).
  static cv::Mat toBgr(const retexture::FrameView& frame);

  ContactSheet(uint64_t count, uint64_t keyFrame, int columns = 6, int thumbWidth = 320);
  const std::vector<uint64_t>& frames() const { return frames_; }
  bool wants(uint64_t index) const;
  // Keeps a thumbnail of the retextured frame if `index` is one of frames().
  void addAfter(uint64_t index, const retexture::FrameView& frame);
  // Reads the "before" thumbnails from `input` and writes the sheet as PNG bytes to `path`.
  retexture::Status write(retexture::ClipFrames& input, const std::string& path);

 private:
  cv::Mat thumbnail(const retexture::FrameView& frame) const;
  cv::Mat cell(const cv::Mat& thumb, const std::string& label) const;

  uint64_t keyFrame_;
  int thumbWidth_;
  std::vector<uint64_t> frames_;
  std::vector<cv::Mat> after_;  // per frames() entry; empty until seen
};

}  // namespace retexture_clip
