// SPDX-License-Identifier: GPL-3.0-or-later
// RegionMask: turns a raw region mask (file or selection) into the key frame's region.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "retexture/status.hpp"

namespace retexture {

// Which 8-connected parts of a region stay: the largest always, the others when they have at
// least minArea px and minShare of the largest's area.
struct PartRule {
  int minArea = 64;
  double minShare = 0.01;
};

// What RegionMask::keepParts kept and dropped.
struct PartsKept {
  int area = 0;  // px kept
  int kept = 0;  // parts kept
  int dropped = 0;
  int droppedArea = 0;  // px dropped

  // "" when nothing was dropped, else a warning naming the counts and the rule.
  std::string warning(const PartRule& rule) const;
};

class RegionMask {
 public:
  // Reads an 8-bit image (any depth/channels are reduced to 8-bit grey); non-zero = region.
  // A missing or unreadable file is an error naming the path.
  static Status load(const std::string& path, cv::Mat1b& raw);

  // Checks the size against the frame (error naming both sizes, or a nearest-neighbour scale
  // with *warning set when scaleIfMismatched), binarises to 0/255 and keeps every part the mask
  // rule keeps (kMaskRule; *warning names the dropped ones). An empty mask is an error.
  static Status prepare(const cv::Mat1b& raw, cv::Size frameSize, bool scaleIfMismatched,
                        cv::Mat1b& region, std::string* warning = nullptr);

  // A painted mask's parts are all meant (a shirt on both sides of a tie, two cushions); what is
  // not meant are specks: brush spatter, anti-aliasing islands, the slivers of a nearest-neighbour
  // scale. They are a few px, and a part under 8 x 8 px cannot hold a triangle of any useful
  // mesh, so it must not get its own mesh (nor its own Poisson gauge, tracking and edits).
  static constexpr PartRule kMaskRule{64, 0.01};

  // Keeps the parts `rule` keeps, as 0/255 (in place: mask may be a view into a frame).
  static PartsKept keepParts(cv::Mat1b& mask, const PartRule& rule);

  // Appends `text` to *warning ("; " between), when both are non-empty / non-null.
  static void addWarning(std::string* warning, const std::string& text);
};

}  // namespace retexture
