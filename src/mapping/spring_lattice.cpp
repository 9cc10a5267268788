// SPDX-License-Identifier: GPL-3.0-or-later
// SpringLattice: node layout, bilinear weights and the per-pixel fill of the UV map.
#include "mapping/spring_lattice.hpp"

#include <algorithm>
#include <cmath>

namespace retexture {

void SpringLattice::cover(cv::Rect b, double h) {
  box = b;
  spacing = h;
  cols = static_cast<int>(std::ceil(std::max(0, b.width - 1) / h)) + 1;
  rows = static_cast<int>(std::ceil(std::max(0, b.height - 1) / h)) + 1;
  u.resize(static_cast<size_t>(rows) * cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) u[index(r, c)] = cv::Vec2d(c * h, r * h);
}

cv::Point2f SpringLattice::node(int i) const {
  return {static_cast<float>(box.x + (i % cols) * spacing),
          static_cast<float>(box.y + (i / cols) * spacing)};
}

void SpringLattice::weights(cv::Point2f p, int idx[4], double w[4]) const {
  const double gx = std::clamp((p.x - box.x) / spacing, 0.0, cols - 1.0);
  const double gy = std::clamp((p.y - box.y) / spacing, 0.0, rows - 1.0);
  const int c0 = std::min(static_cast<int>(gx), std::max(cols - 2, 0));
  const int r0 = std::min(static_cast<int>(gy), std::max(rows - 2, 0));
  const int c1 = std::min(c0 + 1, cols - 1), r1 = std::min(r0 + 1, rows - 1);
  const double fx = c1 > c0 ? gx - c0 : 0.0, fy = r1 > r0 ? gy - r0 : 0.0;
  idx[0] = index(r0, c0), idx[1] = index(r0, c1), idx[2] = index(r1, c0), idx[3] = index(r1, c1);
  w[0] = (1 - fx) * (1 - fy), w[1] = fx * (1 - fy), w[2] = (1 - fx) * fy, w[3] = fx * fy;
}

cv::Vec2d SpringLattice::at(cv::Point2f p) const {
  int idx[4];
  double w[4];
  weights(p, idx, w);
  cv::Vec2d v(0, 0);
  for (int k = 0; k < 4; ++k) v += w[k] * u[idx[k]];
  return v;
}

// Bilinear interpolation is separable and commutes with an affine map (its weights sum to 1):
// each row blends its two lattice rows once per node column, then each pixel blends two of those
// values from a per-column table, and the placement is applied to the nodes, not to the pixels.
// Against a per-pixel double bilinear and cv::transform over the box this took the per-frame
// spring map (lattice and fill) from 1.8 to 0.5 ms at 720p (the shape bench, cost rows).
void SpringLattice::fill(cv::Rect area, cv::Mat2f& uv, const cv::Matx23d& affine) const {
  uv.create(area.size());
  if (rows < 1 || cols < 1) return;
  // Per output column: the lattice column to its left (clamped as weights() does) and its share.
  struct Column {
    int c0, step;  // lattice column to the left, and 1 (0 on a one-column lattice)
    float f;       // share of column c0 + step
  };
  std::vector<Column> column(static_cast<size_t>(area.width));
  std::vector<cv::Vec2f> blend(static_cast<size_t>(cols));  // the row's blended, placed nodes
  for (int x = 0; x < area.width; ++x) {
    const double gx = std::clamp((area.x + x - box.x) / spacing, 0.0, cols - 1.0);
    const int c0 = std::min(static_cast<int>(gx), std::max(cols - 2, 0));
    const int c1 = std::min(c0 + 1, cols - 1);
    column[x] = {c0, c1 - c0, static_cast<float>(c1 > c0 ? gx - c0 : 0.0)};
  }
  for (int y = 0; y < area.height; ++y) {
    const double gy = std::clamp((area.y + y - box.y) / spacing, 0.0, rows - 1.0);
    const int r0 = std::min(static_cast<int>(gy), std::max(rows - 2, 0));
    const int r1 = std::min(r0 + 1, rows - 1);
    const double fy = r1 > r0 ? gy - r0 : 0.0;
    for (int c = 0; c < cols; ++c) {
      const cv::Vec2d v = u[index(r0, c)] * (1 - fy) + u[index(r1, c)] * fy;
      blend[c] =
          cv::Vec2f(static_cast<float>(affine(0, 0) * v[0] + affine(0, 1) * v[1] + affine(0, 2)),
                    static_cast<float>(affine(1, 0) * v[0] + affine(1, 1) * v[1] + affine(1, 2)));
    }
    cv::Vec2f* out = uv.ptr<cv::Vec2f>(y);
    for (int x = 0; x < area.width; ++x) {
      const Column& k = column[x];
      const cv::Vec2f& a = blend[k.c0];
      const cv::Vec2f& b = blend[k.c0 + k.step];
      out[x] = cv::Vec2f(a[0] + (b[0] - a[0]) * k.f, a[1] + (b[1] - a[1]) * k.f);
    }
  }
}

Eigen::SparseMatrix<double> SpringLattice::basisFrom(const SpringLattice& coarse) const {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(u.size() * 8);
  for (int i = 0; i < rows * cols; ++i) {
    int idx[4];
    double w[4];
    coarse.weights(node(i), idx, w);
    for (int k = 0; k < 4; ++k) {
      if (w[k] == 0.0) continue;
      t.emplace_back(2 * i, 2 * idx[k], w[k]);
      t.emplace_back(2 * i + 1, 2 * idx[k] + 1, w[k]);
    }
  }
  Eigen::SparseMatrix<double> b(2 * rows * cols, 2 * coarse.rows * coarse.cols);
  b.setFromTriplets(t.begin(), t.end());
  return b;
}

}  // namespace retexture
