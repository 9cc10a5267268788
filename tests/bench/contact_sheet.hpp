// SPDX-License-Identifier: GPL-3.0-or-later
// ContactSheet: frames tiled in a grid, each with mask outlines and a label, to check by eye.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace retexture::bench {

class ContactSheet {
 public:
  struct Outline {
    cv::Mat1b mask;  // any size: scaled (nearest) to the image first
    cv::Scalar colour;
  };
  explicit ContactSheet(int cellWidth = 320, int columns = 4);
  // Adds one cell: `image` scaled to the cell width, the outlines drawn over it, `label` on top.
  void add(const cv::Mat3b& image, const std::string& label,
           const std::vector<Outline>& outlines = {});
  bool empty() const { return cells_.empty(); }
  cv::Mat3b render() const;
  bool write(const std::string& path) const;

 private:
  int cellWidth_, columns_;
  std::vector<cv::Mat3b> cells_;
};

}  // namespace retexture::bench
