// SPDX-License-Identifier: GPL-3.0-or-later
// RegionMask: turns a raw region mask (file or selection) into the key frame's region.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "retexture/status.hpp"

namespace retexture {

class RegionMask {
 public:
  // Reads an 8-bit image (any depth/channels are reduced to 8-bit grey); non-zero = region.
  // A missing or unreadable file is an error naming the path.
  static Status load(const std::string& path, cv::Mat1b& raw);

  // Checks the size against the frame (error naming both sizes, or a nearest-neighbour scale
  // with *warning set when scaleIfMismatched), binarises to 0/255 and keeps the largest
  // 8-connected component. An empty mask is an error.
  static Status prepare(const cv::Mat1b& raw, cv::Size frameSize, bool scaleIfMismatched,
                        cv::Mat1b& region, std::string* warning = nullptr);

  // Keeps only the largest 8-connected non-zero component, as 0/255. Returns its area in px.
  static int keepLargestComponent(cv::Mat1b& mask);
};

}  // namespace retexture
