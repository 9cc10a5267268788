// SPDX-License-Identifier: GPL-3.0-or-later
// SeamBlender: seam gradients from the patches' own pixels, one Poisson solve per channel.
#include "render/seam_blender.hpp"

#include <algorithm>
#include <cmath>
#include <new>
#include <opencv2/core/utility.hpp>

namespace retexture {
namespace {

// Patch p's own pixel at canvas position q, if q is in its footprint.
bool patchPixel(const PatchPlacement& p, cv::Point q, int side, const cv::Mat3b& swatch,
                cv::Size canvas, bool wrap, cv::Vec3f& out) {
  int dx = q.x - p.at.x, dy = q.y - p.at.y;
  if (wrap) {
    dx = cv::borderInterpolate(dx, canvas.width, cv::BORDER_WRAP);
    dy = cv::borderInterpolate(dy, canvas.height, cv::BORDER_WRAP);
  }
  if (dx < 0 || dy < 0 || dx >= side || dy >= side) return false;
  out = swatch(p.from.y + dy, p.from.x + dx);
  return true;
}

// The eigenvalues of the 1-D second difference: periodic 2 cos(2 pi k / n) - 2, Neumann (the
// DCT-II's) 2 cos(pi k / n) - 2.
std::vector<float> eigenvalues(int n, bool periodic) {
  std::vector<float> e(n);
  for (int k = 0; k < n; ++k)
    e[k] = static_cast<float>(2.0 * std::cos((periodic ? 2.0 : 1.0) * CV_PI * k / n) - 2.0);
  return e;
}

}  // namespace

void SeamBlender::divergence(const cv::Mat3b& swatch, int side,
                             const std::vector<PatchPlacement>& patches, const cv::Mat1i& labels,
                             bool wrap, const cv::Mat3b& canvas) {
  const cv::Size size = canvas.size();
  const int n = static_cast<int>(patches.size());
  // Each pair (p, q) across a seam asks for c(q) - c(p) = h, h = a patch's own step minus the
  // quilt's: it adds h to div(p) and takes it from div(q). The step is p's patch's (else q's),
  // not the two patches' mean: the mean of two unrelated steps is a smoother one, which leaves
  // a faint line (coarse noise: seam ratio 0.65 against 0.95 for one patch's; docs/swatch.md).
  const auto pair = [&](cv::Point p, cv::Point q, cv::Point to, cv::Point toQ) {
    const int a = labels(p), b = labels(q);
    if (a == b || a < 0 || b < 0 || a >= n || b >= n) return;
    cv::Vec3f ap, aq;
    bool found = false;
    for (const int id : {a, b})
      if (patchPixel(patches[id], p, side, swatch, size, wrap, ap) &&
          patchPixel(patches[id], q, side, swatch, size, wrap, aq)) {
        found = true;
        break;
      }
    if (!found) return;
    const cv::Vec3f h = (aq - ap) - (cv::Vec3f(canvas(q)) - cv::Vec3f(canvas(p)));
    for (int c = 0; c < 3; ++c) div_[c](to) += h[c], div_[c](toQ) -= h[c];
  };
  // Over the solved grid: a spare row or column (see blend) repeats the last one's pairs, so that
  // the correction's jump across a seam runs on through it.
  const cv::Size solved = div_[0].size();
  for (int y = 0; y < solved.height; ++y)
    for (int x = 0; x < solved.width; ++x) {
      const cv::Point p(std::min(x, size.width - 1), std::min(y, size.height - 1));
      const int x1 = (x + 1) % solved.width, y1 = (y + 1) % solved.height;
      if (x + 1 < solved.width || wrap)
        pair(p, {std::min(x1, size.width - 1), p.y}, {x, y}, {x1, y});
      if (y + 1 < solved.height || wrap)
        pair(p, {p.x, std::min(y1, size.height - 1)}, {x, y}, {x, y1});
    }
}

void SeamBlender::solve(bool wrap) {
  const cv::Size size = div_[0].size();
  if (inverse_.size() != size || inverseWrap_ != wrap) inverseEigenvalues(size, wrap);
  // The three channels are independent solves: one per worker, each with its own spectrum.
  cv::parallel_for_(cv::Range(0, 3), [&](const cv::Range& r) {
    for (int c = r.start; c < r.end; ++c) {
      cv::Mat& spectrum = spectrum_[c];
      if (wrap)
        cv::dft(div_[c], spectrum);
      else
        cv::dct(div_[c], spectrum);
      cv::multiply(spectrum, inverse_, spectrum);
      if (wrap)
        cv::dft(spectrum, div_[c], cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
      else
        cv::idct(spectrum, div_[c]);
    }
  });
}

void SeamBlender::inverseEigenvalues(cv::Size size, bool wrap) {
  // 1 / (the Laplacian's eigenvalue - the screen) per coefficient. A real forward DFT packs its
  // spectrum (CCS): a row holds Re 0, Re 1, Im 1, Re 2, ... (and Re W/2 last when W is even);
  // the first column (and the last, when W is even) are real sequences, packed the same way
  // down the rows, while every other column holds complex rows 0..H-1. Both parts of a
  // coefficient take the same real factor, so the packed spectrum is divided in place. The DCT's
  // coefficients are plain: (y, x) is frequency (y, x).
  const std::vector<float> ex = eigenvalues(size.width, wrap), ey = eigenvalues(size.height, wrap);
  const auto packed = [](int i, int n, bool real) {
    if (!real) return i;
    if (i == 0) return 0;
    if (n % 2 == 0 && i == n - 1) return n / 2;
    return (i + 1) / 2;
  };
  const float screen = static_cast<float>(1.0 / (reach_ * reach_));
  inverse_.create(size);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const int kx = wrap ? packed(x, size.width, true) : x;
      const bool realColumn = x == 0 || (size.width % 2 == 0 && x == size.width - 1);
      const int ky = wrap ? packed(y, size.height, realColumn) : y;
      const float l = ex[kx] + ey[ky];
      inverse_(y, x) = l - screen < -1e-9f ? 1.f / (l - screen) : 0.f;
    }
  inverseWrap_ = wrap;
}

Status SeamBlender::blend(const cv::Mat3b& swatch, int side,
                          const std::vector<PatchPlacement>& patches, const cv::Mat1i& labels,
                          bool wrap, cv::Mat3b& canvas) {
  if (canvas.empty() || labels.size() != canvas.size())
    return Status::error("seam blend: labels do not cover the canvas", StatusCode::Internal);
  try {
    // cv::dct takes even sizes only: without wrap, a spare row or column, a copy of the last,
    // pads the domain and is dropped again.
    const cv::Size solved =
        wrap ? canvas.size()
             : cv::Size(canvas.cols + canvas.cols % 2, canvas.rows + canvas.rows % 2);
    for (cv::Mat1f& d : div_) d.create(solved), d.setTo(0.f);
    divergence(swatch, side, patches, labels, wrap, canvas);
    solve(wrap);
    for (int y = 0; y < canvas.rows; ++y) {
      cv::Vec3b* row = canvas[y];
      const float *c0 = div_[0][y], *c1 = div_[1][y], *c2 = div_[2][y];
      for (int x = 0; x < canvas.cols; ++x)
        row[x] = cv::Vec3b(cv::saturate_cast<uint8_t>(row[x][0] + c0[x]),
                           cv::saturate_cast<uint8_t>(row[x][1] + c1[x]),
                           cv::saturate_cast<uint8_t>(row[x][2] + c2[x]));
    }
    return Status::success();
  } catch (const cv::Exception& e) {
    return Status::error(std::string("seam blend: ") + e.what(), StatusCode::Internal);
  } catch (const std::bad_alloc&) {
    return Status::error("seam blend: out of memory", StatusCode::Internal);
  }
}

}  // namespace retexture
