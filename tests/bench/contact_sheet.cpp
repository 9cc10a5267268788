// SPDX-License-Identifier: GPL-3.0-or-later
// ContactSheet: outlines traced at the image's size, then everything scaled to the cell.
#include "contact_sheet.hpp"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace retexture::bench {

ContactSheet::ContactSheet(int cellWidth, int columns)
    : cellWidth_(std::max(32, cellWidth)), columns_(std::max(1, columns)) {}

void ContactSheet::add(const cv::Mat3b& image, const std::string& label,
                       const std::vector<Outline>& outlines) {
  if (image.empty()) return;
  const double s = double(cellWidth_) / image.cols;
  cv::Mat3b cell;
  cv::resize(image, cell, cv::Size(cellWidth_, std::max(1, int(image.rows * s + 0.5))), 0, 0,
             cv::INTER_AREA);
  for (const Outline& o : outlines) {
    if (o.mask.empty()) continue;
    cv::Mat1b m;
    cv::resize(o.mask, m, cell.size(), 0, 0, cv::INTER_NEAREST);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(m > 0, contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
    cv::drawContours(cell, contours, -1, o.colour, 1, cv::LINE_8);
  }
  cv::putText(cell, label, {4, 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 3);
  cv::putText(cell, label, {4, 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 255}, 1);
  cells_.push_back(cell);
}

cv::Mat3b ContactSheet::render() const {
  if (cells_.empty()) return {};
  int rowHeight = 0;
  for (const cv::Mat3b& c : cells_) rowHeight = std::max(rowHeight, c.rows);
  const int n = static_cast<int>(cells_.size());
  const int cols = std::min(columns_, n), rows = (n + columns_ - 1) / columns_;
  cv::Mat3b sheet(rows * (rowHeight + 2), cols * (cellWidth_ + 2), cv::Vec3b(40, 40, 40));
  for (int i = 0; i < n; ++i) {
    const cv::Rect at((i % columns_) * (cellWidth_ + 2), (i / columns_) * (rowHeight + 2),
                      cellWidth_, cells_[i].rows);
    cells_[i].copyTo(sheet(at));
  }
  return sheet;
}

bool ContactSheet::write(const std::string& path) const {
  const cv::Mat3b sheet = render();
  return !sheet.empty() && cv::imwrite(path, sheet);
}

}  // namespace retexture::bench
