// SPDX-License-Identifier: GPL-3.0-or-later
// QuiltCanvas: the texture quilted so far, with each pixel's state and patch, read and written
// a patch window at a time.
#pragma once

#include <opencv2/core.hpp>
#include <vector>

namespace retexture {

// A patch's window on the canvas: (side + 2)^2 cells, the patch at offset (1, 1) and a one-pixel
// ring, with the canvas column and row of each (-1 beyond a canvas that does not wrap).
struct QuiltWindow {
  std::vector<int> xs, ys;
  cv::Mat3b colour;
  cv::Mat1b state;  // SeamCut's kEmpty / kFilled / kOutside
};

// Where a patch of the quilt came from: its top-left corner on the canvas and in the swatch.
struct PatchPlacement {
  cv::Point at;
  cv::Point from;
};

class QuiltCanvas {
 public:
  QuiltCanvas(cv::Size size, bool wrap);

  // The window of a patch of `side` px whose top-left corner is at `at`.
  void gather(cv::Point at, int side, QuiltWindow& window) const;
  // The patch's taken pixels onto the canvas, through the window's last gather.
  void scatter(const QuiltWindow& window, const cv::Mat3b& patch, const cv::Mat1b& take, int id);

  const cv::Mat3b& colour() const { return colour_; }
  cv::Mat3b& colour() { return colour_; }
  const cv::Mat1i& label() const { return label_; }  // patch index per pixel, -1 = none
  bool wrap() const { return wrap_; }

 private:
  void index(int from, int count, int length, std::vector<int>& out) const;

  cv::Mat3b colour_;
  cv::Mat1b state_;
  cv::Mat1i label_;
  bool wrap_ = false;
};

}  // namespace retexture
