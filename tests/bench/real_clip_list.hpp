// SPDX-License-Identifier: GPL-3.0-or-later
// RealClipList: tests/real/clips.txt (public real clips, their licences and committed masks).
#pragma once

#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace retexture::bench {

struct RealClip {
  std::string name, repository, path, licence, frames, size, surface;
  std::string maskDir;  // absolute: key.png, ref_NNNN.png (visible surface), occ_NNNN.png
};

class RealClipList {
 public:
  // One clip a line, fields separated by '|':
  //   name | repository | path | licence | frames FIRST-LAST | WxH | surface | mask folder
  // '#' starts a comment line. The mask folder is relative to the list's folder.
  static bool read(const std::string& path, std::vector<RealClip>& clips, std::string& error);
  // DIR/frame_0000.png, frame_0001.png, ... up to the first missing one.
  static std::vector<std::string> framePaths(const std::string& dir);
  // The clip's key mask, scaled (nearest) to `size`; empty if missing.
  static cv::Mat1b keyMask(const RealClip& clip, cv::Size size);
  // Frame index -> mask, for "ref" or "occ" files, scaled (nearest) to `size`.
  static std::map<int, cv::Mat1b> masks(const RealClip& clip, const std::string& kind,
                                        cv::Size size);
};

}  // namespace retexture::bench
