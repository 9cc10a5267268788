// SPDX-License-Identifier: GPL-3.0-or-later
// DistortionMeter: the surface metric from the scene's grid, window plane fits, singular values.
#include "metrics/distortion_meter.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "generator/scene_catalog.hpp"

namespace retexture::metrics {

namespace {

constexpr int kRadius = 3;  // 7x7 windows
constexpr int kMinSamples = 30;

// Least-squares plane over the window's valid pixels: value ~ a + b dx + c dy; (b, c) per
// channel. False when too few pixels are valid.
bool planeFit(const cv::Mat2f& value, const cv::Mat1b& valid, int x, int y, cv::Matx22d& j) {
  cv::Matx33d a = cv::Matx33d::zeros();
  cv::Matx<double, 3, 2> b = cv::Matx<double, 3, 2>::zeros();
  int n = 0;
  for (int dy = -kRadius; dy <= kRadius; ++dy)
    for (int dx = -kRadius; dx <= kRadius; ++dx) {
      const int xx = x + dx, yy = y + dy;
      if (xx < 0 || yy < 0 || xx >= value.cols || yy >= value.rows || !valid(yy, xx)) continue;
      const cv::Vec3d row(1, dx, dy);
      const cv::Vec2f v = value(yy, xx);
      a += row * row.t();
      for (int k = 0; k < 3; ++k) b(k, 0) += row[k] * v[0], b(k, 1) += row[k] * v[1];
      ++n;
    }
  if (n < kMinSamples) return false;
  cv::Matx<double, 3, 2> sol;
  if (!cv::solve(a, b, sol, cv::DECOMP_CHOLESKY)) return false;
  // j(channel, axis): d value_channel / d axis
  j = cv::Matx22d(sol(1, 0), sol(2, 0), sol(1, 1), sol(2, 1));
  return true;
}

}  // namespace

DistortionMeter::DistortionMeter(const synth::SceneConfig& config) {
  const synth::SceneAssets assets = synth::SceneCatalog::make(config);
  std::vector<synth::SurfaceGrid> grids;
  assets.model->build(0.0, grids);
  const synth::SurfaceGrid& g = grids.at(0);
  const double k = config.scale();  // texture px per world unit at the layout's depth
  metric_.create(g.rows, g.cols);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      const int c0 = std::max(c - 1, 0), c1 = std::min(c + 1, g.cols - 1);
      const int r0 = std::max(r - 1, 0), r1 = std::min(r + 1, g.rows - 1);
      const cv::Vec3d ps =
          k * cv::Vec3d(g.pos[g.at(r, c1)] - g.pos[g.at(r, c0)]) / std::max(1, c1 - c0);
      const cv::Vec3d pt =
          k * cv::Vec3d(g.pos[g.at(r1, c)] - g.pos[g.at(r0, c)]) / std::max(1, r1 - r0);
      metric_(r, c) = cv::Vec3d(ps.dot(ps), ps.dot(pt), pt.dot(pt));
    }
}

cv::Vec3d DistortionMeter::metric(cv::Vec2f st) const {
  const int c = std::clamp(static_cast<int>(std::lround(st[0])), 0, metric_.cols - 1);
  const int r = std::clamp(static_cast<int>(std::lround(st[1])), 0, metric_.rows - 1);
  return metric_(r, c);
}

DistortionResult DistortionMeter::measure(const synth::ClipFrame& truth,
                                          const DecodedFrame& decoded) const {
  cv::Mat1b both = truth.mask & decoded.valid;
  std::vector<double> logScale, logAniso;  // per pixel: log sqrt(s1 s2), log sqrt(s1 / s2)
  for (int y = 0; y < both.rows; ++y)
    for (int x = 0; x < both.cols; ++x) {
      if (!both(y, x)) continue;
      cv::Matx22d jm, js;
      if (!planeFit(decoded.coord, both, x, y, jm) || !planeFit(truth.gt, both, x, y, js)) continue;
      const cv::Vec3d g = metric(truth.gt(y, x));
      const cv::Matx22d gs(g[0], g[1], g[1], g[2]);
      const cv::Matx22d m = js.t() * gs * js;
      const cv::Matx22d q = jm.t() * jm;
      // Eigenvalues of M^-1 Q (both symmetric positive definite).
      const double dm = cv::determinant(m);
      if (!(dm > 1e-12)) continue;
      const cv::Matx22d a = m.inv() * q;
      const double tr = a(0, 0) + a(1, 1), det = cv::determinant(a);
      const double disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
      const double l1 = tr / 2 + disc, l2 = tr / 2 - disc;
      if (!(l2 > 1e-12)) continue;
      logScale.push_back(0.25 * (std::log(l1) + std::log(l2)));
      logAniso.push_back(0.25 * (std::log(l1) - std::log(l2)));
    }
  DistortionResult r;
  r.pixels = static_cast<int>(logScale.size());
  if (logScale.empty()) return r;
  std::vector<double> sorted = logScale;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double k = sorted[sorted.size() / 2];
  r.scale = std::exp(k);
  // log s1 = ls + la, log s2 = ls - la after removing k: |.|^2 = 2 (ls^2 + la^2).
  std::vector<double> d(logScale.size());
  for (size_t i = 0; i < d.size(); ++i) {
    const double ls = logScale[i] - k, la = logAniso[i];
    d[i] = std::sqrt(2.0 * (ls * ls + la * la));
  }
  const size_t m = d.size() / 2, p = std::min(d.size() - 1, d.size() * 9 / 10);
  std::nth_element(d.begin(), d.begin() + static_cast<long>(m), d.end());
  r.median = d[m];
  std::nth_element(d.begin(), d.begin() + static_cast<long>(p), d.end());
  r.p90 = d[p];
  return r;
}

}  // namespace retexture::metrics
