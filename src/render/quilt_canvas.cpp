// SPDX-License-Identifier: GPL-3.0-or-later
// QuiltCanvas: window reads and writes, wrapping around the edges or not.
#include "render/quilt_canvas.hpp"

#include "render/seam_cut.hpp"

namespace retexture {

QuiltCanvas::QuiltCanvas(cv::Size size, bool wrap)
    : colour_(size, cv::Vec3b(0, 0, 0)),
      state_(size, SeamCut::kEmpty),
      label_(size, -1),
      wrap_(wrap) {}

void QuiltCanvas::index(int from, int count, int length, std::vector<int>& out) const {
  out.resize(count);
  for (int i = 0; i < count; ++i) {
    const int c = from + i;
    out[i] =
        wrap_ ? cv::borderInterpolate(c, length, cv::BORDER_WRAP) : (c >= 0 && c < length ? c : -1);
  }
}

void QuiltCanvas::gather(cv::Point at, int side, QuiltWindow& w) const {
  index(at.x - 1, side + 2, colour_.cols, w.xs);
  index(at.y - 1, side + 2, colour_.rows, w.ys);
  w.colour.create(side + 2, side + 2);
  w.state.create(side + 2, side + 2);
  for (int y = 0; y < side + 2; ++y) {
    for (int x = 0; x < side + 2; ++x) {
      const bool in = w.xs[x] >= 0 && w.ys[y] >= 0;
      w.colour(y, x) = in ? colour_(w.ys[y], w.xs[x]) : cv::Vec3b(0, 0, 0);
      w.state(y, x) = in ? state_(w.ys[y], w.xs[x]) : SeamCut::kOutside;
    }
  }
}

void QuiltCanvas::scatter(const QuiltWindow& w, const cv::Mat3b& patch, const cv::Mat1b& take,
                          int id) {
  for (int y = 0; y < patch.rows; ++y) {
    for (int x = 0; x < patch.cols; ++x) {
      const int cx = w.xs[x + 1], cy = w.ys[y + 1];
      if (!take(y, x) || cx < 0 || cy < 0) continue;
      colour_(cy, cx) = patch(y, x);
      state_(cy, cx) = SeamCut::kFilled;
      label_(cy, cx) = id;
    }
  }
}

}  // namespace retexture
