// SPDX-License-Identifier: GPL-3.0-or-later
// DenseRegistrar: registers the mesh to the key frame over every region pixel (robust
// Gauss-Newton).
#include "tracking/dense_registrar.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace retexture {
namespace {

constexpr int K = MeshNormalEquations::K;
constexpr int kTri = MeshNormalEquations::kTri;

inline float tukeyWeight(float r, float c2) {
  const float q = r * r / c2;
  return q < 1.f ? (1.f - q) * (1.f - q) : 0.f;
}

// h += w * j j^T on the upper triangle; mirrored when the block is flushed.
inline void rankOne(MeshNormalEquations::TriangleBlock& h, const float* j, double w) {
  for (int a = 0; a < kTri; ++a) {
    if (j[a] == 0.f) continue;
    const double wa = w * j[a];
    double* row = h.data() + a * kTri;
    for (int b = a; b < kTri; ++b) row[b] += wa * j[b];
  }
}

// fitted = the affine map of `from` that best fits `to` (least squares), applied to `from`.
void fitAffine(const std::vector<cv::Point2f>& from, const std::vector<cv::Point2f>& to,
               std::vector<cv::Point2f>& fitted) {
  cv::Matx33d m = cv::Matx33d::zeros();
  cv::Vec3d bx(0, 0, 0), by(0, 0, 0);
  for (size_t i = 0; i < from.size(); ++i) {
    const cv::Vec3d f(from[i].x, from[i].y, 1.0);
    m += f * f.t();
    bx += f * to[i].x;
    by += f * to[i].y;
  }
  cv::Vec3d ax, ay;
  const bool ok =
      cv::solve(m, bx, ax, cv::DECOMP_CHOLESKY) && cv::solve(m, by, ay, cv::DECOMP_CHOLESKY);
  fitted.resize(from.size());
  for (size_t i = 0; i < from.size(); ++i) {
    const cv::Vec3d f(from[i].x, from[i].y, 1.0);
    fitted[i] =
        ok ? cv::Point2f(static_cast<float>(ax.dot(f)), static_cast<float>(ay.dot(f))) : to[i];
  }
}

// A size x size view of `buffer`, which only ever grows: no allocation once warmed up.
cv::Mat1b viewOf(cv::Mat1b& buffer, cv::Size size) {
  if (buffer.cols < size.width || buffer.rows < size.height)
    buffer.create(std::max(buffer.rows, size.height + size.height / 4),
                  std::max(buffer.cols, size.width + size.width / 4));
  return buffer(cv::Rect(cv::Point(), size));
}

inline float bilinear(const cv::Mat1f& m, float x, float y) {
  const int ix = static_cast<int>(x), iy = static_cast<int>(y);
  const float fx = x - ix, fy = y - iy;
  const float* r0 = m.ptr<float>(iy) + ix;
  const float* r1 = m.ptr<float>(iy + 1) + ix;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) + fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

}  // namespace

Status RegistrationOptions::check() const {
  if (levels < 1 || levels > 8) return Status::error("registration levels must be 1-8");
  if (finestLevel < 0 || finestLevel >= levels)
    return Status::error("the finest registration level must be below the level count");
  if (maxSamples < 16 || minSamples < 1) return Status::error("too few registration samples");
  if (iterations < 1) return Status::error("registration needs at least one iteration");
  if (!(smoothness >= 0 && temporal > 0 && photometricSmoothness >= 0 && photometricDamping > 0))
    return Status::error("registration regularisers must be >= 0 (priors > 0)");
  if (highPassSigma < 0) return Status::error("the registration high-pass sigma must be >= 0");
  if (inlierContrast <= 0 || inlierResidual < 0)
    return Status::error("registration inlier thresholds must be positive");
  if (!(minGain > 0 && maxGain >= 1 && minGain <= 1))
    return Status::error("registration gain bounds must hold 1 (0 < min <= 1 <= max)");
  if (!(prevWeight >= 0 && tukey > 0 && minSigma > 0 && maxSigma >= minSigma && stopPx > 0 &&
        searchRadius >= 0))
    return Status::error("registration weights must be positive");
  return Status::success();
}

void DenseRegistrar::setKey(const cv::Mat1b& keyLuma, const cv::Mat1b& region,
                            const std::vector<cv::Point2f>& keyPositions,
                            const std::vector<cv::Vec3i>& triangles) {
  const int margin = 2 << options_.levels;
  cv::Rect box = cv::boundingRect(region);
  box = cv::Rect(box.x - margin, box.y - margin, box.width + 2 * margin, box.height + 2 * margin);
  key_.build(keyLuma, box, options_.levels, options_.highPassSigma, options_.finestLevel);
  region_ = region.clone();
  gain_.assign(keyPositions.size(), 0.0);
  bias_.assign(keyPositions.size(), 0.0);
  setMesh(keyPositions, triangles, {});
}

void DenseRegistrar::setMesh(const std::vector<cv::Point2f>& keyPositions,
                             const std::vector<cv::Vec3i>& triangles,
                             const std::vector<int>& source) {
  if (!source.empty()) {
    std::vector<double> gain(source.size(), 0.0), bias(source.size(), 0.0);
    for (size_t i = 0; i < source.size(); ++i)
      if (source[i] >= 0 && static_cast<size_t>(source[i]) < gain_.size()) {
        gain[i] = gain_[source[i]];
        bias[i] = bias_[source[i]];
      }
    gain_.swap(gain);
    bias_.swap(bias);
  }
  gain_.resize(keyPositions.size(), 0.0);
  bias_.resize(keyPositions.size(), 0.0);
  keyPositions_ = keyPositions;
  triangles_ = triangles;
  levels_ = RegistrationSamples::build(key_, region_, keyPositions, triangles, options_.finestLevel,
                                       options_.maxSamples, options_.minSamples);
  equations_.setMesh(static_cast<int>(keyPositions.size()), triangles);
  double sum = 0.0;
  for (const cv::Vec3i& t : triangles)
    for (int e = 0; e < 3; ++e) sum += cv::norm(keyPositions[t[e]] - keyPositions[t[(e + 1) % 3]]);
  meanEdge_ = triangles.empty() ? 1.0 : sum / (3.0 * triangles.size());
}

void DenseRegistrar::resetAppearance() {
  std::fill(gain_.begin(), gain_.end(), 0.0);
  std::fill(bias_.begin(), bias_.end(), 0.0);
  for (SampleLevel& l : levels_)
    for (RegistrationSample& s : l.samples) s.hasPrev = false;
}

void DenseRegistrar::observe(const BoxPyramid::Level& image, const SampleLevel& level,
                             const std::vector<cv::Point2f>& p) {
  observed_.resize(level.samples.size());
  for (size_t i = 0; i < level.samples.size(); ++i) {
    const RegistrationSample& s = level.samples[i];
    const cv::Vec3i& t = triangles_[s.triangle];
    const cv::Point2f x = s.bary[0] * p[t[0]] + s.bary[1] * p[t[1]] + s.bary[2] * p[t[2]];
    Observed& o = observed_[i];
    o.inside = BoxPyramid::sample(image, x, o.value, o.gx, o.gy);
  }
}

double DenseRegistrar::keyResidual(const RegistrationSample& s, const Observed& o) const {
  const cv::Vec3i& t = triangles_[s.triangle];
  const double a = s.bary[0] * gain_[t[0]] + s.bary[1] * gain_[t[1]] + s.bary[2] * gain_[t[2]];
  const double b = s.bary[0] * bias_[t[0]] + s.bary[1] * bias_[t[1]] + s.bary[2] * bias_[t[2]];
  return o.value - (1.0 + a) * s.keyValue - b;
}

double DenseRegistrar::robustSigma(const SampleLevel& level) {
  scratch_.clear();
  for (size_t i = 0; i < level.samples.size(); ++i)
    if (observed_[i].inside)
      scratch_.push_back(static_cast<float>(std::abs(keyResidual(level.samples[i], observed_[i]))));
  if (scratch_.empty()) return options_.minSigma;
  auto mid = scratch_.begin() + scratch_.size() / 2;
  std::nth_element(scratch_.begin(), mid, scratch_.end());
  return std::clamp(1.4826 * *mid, options_.minSigma, options_.maxSigma);
}

void DenseRegistrar::weigh(const SampleLevel& level, double sigma) {
  const float c2 = static_cast<float>(options_.tukey * sigma * options_.tukey * sigma);
  const size_t n = level.samples.size();
  residuals_.resize(n);
  for (size_t begin = 0; begin < n;) {
    size_t end = begin;
    double keySum = 0.0, prevSum = 0.0;
    int inside = 0, withPrev = 0;
    for (; end < n && level.samples[end].triangle == level.samples[begin].triangle; ++end) {
      const RegistrationSample& s = level.samples[end];
      const Observed& o = observed_[end];
      Residual& r = residuals_[end];
      r = Residual();
      if (!o.inside) continue;
      r.key = static_cast<float>(keyResidual(s, o));
      r.keyWeight = tukeyWeight(r.key, c2);
      keySum += r.keyWeight;
      ++inside;
      if (!s.hasPrev) continue;
      r.prev = o.value - s.prevValue;
      r.prevWeight = tukeyWeight(r.prev, c2);
      prevSum += r.prevWeight;
      ++withPrev;
    }
    // Occluders are spatially coherent: a triangle whose pixels mostly disagree is hidden as a
    // whole, and its few chance agreements must not pull its nodes onto the occluder.
    const bool keyHidden = inside >= 4 && keySum < options_.coherence * inside;
    const bool prevHidden = withPrev >= 4 && prevSum < options_.coherence * withPrev;
    for (size_t i = begin; i < end; ++i) {
      if (keyHidden) residuals_[i].keyWeight = 0.f;
      if (prevHidden) residuals_[i].prevWeight = 0.f;
    }
    begin = end;
  }
}

void DenseRegistrar::accumulate(const SampleLevel& level) {
  const float beta = static_cast<float>(options_.prevWeight);
  MeshNormalEquations::TriangleBlock h{};
  std::array<double, kTri> g{};
  int current = -1;
  auto flush = [&]() {
    if (current < 0) return;
    for (int a = 0; a < kTri; ++a)
      for (int b = 0; b < a; ++b) h[a * kTri + b] = h[b * kTri + a];
    equations_.addTriangle(current, h, g);
    h.fill(0.0);
    g.fill(0.0);
  };
  float j[kTri];
  for (size_t i = 0; i < level.samples.size(); ++i) {
    const RegistrationSample& s = level.samples[i];
    if (s.triangle != current) {
      flush();
      current = s.triangle;
    }
    const Observed& o = observed_[i];
    const Residual& r = residuals_[i];
    if (!o.inside) continue;
    for (int m = 0; m < 3; ++m) {
      j[K * m] = s.bary[m] * o.gx;
      j[K * m + 1] = s.bary[m] * o.gy;
      j[K * m + 2] = -s.bary[m] * s.keyValue;
      j[K * m + 3] = -s.bary[m];
    }
    const float w1 = r.keyWeight;
    if (w1 > 0.f) {
      rankOne(h, j, w1);
      for (int a = 0; a < kTri; ++a) g[a] -= w1 * r.key * j[a];
    }
    const float w2 = beta * r.prevWeight;
    if (w2 <= 0.f) continue;
    for (int m = 0; m < 3; ++m) j[K * m + 2] = j[K * m + 3] = 0.f;
    rankOne(h, j, w2);
    for (int a = 0; a < kTri; ++a) g[a] -= w2 * r.prev * j[a];
  }
  flush();
}

void DenseRegistrar::addPriors(const std::vector<cv::Point2f>& p,
                               const std::vector<cv::Point2f>& prediction, float scale) {
  // A level whose triangles are a few px across cannot resolve the mesh's deformation, only its
  // gross motion: it is held near affine, and the finer levels add the deformation.
  const double edge = meanEdge_ * scale;
  const double stiffen = edge < 8.0 ? 64.0 / (edge * edge + 1e-6) : 1.0;
  // Regularisers are set against the data's own mean stiffness, so that their weights mean the
  // same at every level, sample density and contrast. The floors keep a region that shows
  // nothing (fully occluded) solvable: the priors alone then hold it.
  const double sp = std::max(1.0, 0.5 * (equations_.meanDiagonal(0) + equations_.meanDiagonal(1)));
  const double sa = std::max(1.0, equations_.meanDiagonal(2));
  const double sb = std::max(1e-2, equations_.meanDiagonal(3));
  const size_t n = p.size();
  scaledKey_.resize(n);
  for (size_t i = 0; i < n; ++i) scaledKey_[i] = keyPositions_[i] * scale;
  fitAffine(scaledKey_, p, fitted_);
  offset_.resize(n);
  for (int axis = 0; axis < 2; ++axis) {
    for (size_t i = 0; i < n; ++i)
      offset_[i] = axis == 0 ? p[i].x - fitted_[i].x : p[i].y - fitted_[i].y;
    equations_.addEdgeSmoothness(axis, options_.smoothness * stiffen * sp, offset_);
  }
  equations_.addEdgeSmoothness(2, options_.photometricSmoothness * sa, gain_);
  equations_.addEdgeSmoothness(3, options_.photometricSmoothness * sb, bias_);
  for (size_t i = 0; i < n; ++i) {
    const int node = static_cast<int>(i);
    equations_.addDiagonal(node, 0, options_.temporal * sp, p[i].x - prediction[i].x);
    equations_.addDiagonal(node, 1, options_.temporal * sp, p[i].y - prediction[i].y);
    equations_.addDiagonal(node, 2, options_.photometricDamping * sa, gain_[i] - prevGain_[i]);
    equations_.addDiagonal(node, 3, options_.photometricDamping * sb, bias_[i] - prevBias_[i]);
  }
}

void DenseRegistrar::updateAppearance(SampleLevel& level) {
  for (size_t i = 0; i < level.samples.size(); ++i) {
    RegistrationSample& s = level.samples[i];
    const Residual& r = residuals_[i];
    s.weight = r.keyWeight;
    // An occluder fits neither, so the appearance under it is kept for when it leaves.
    if (observed_[i].inside && (r.keyWeight > 0.25f || r.prevWeight > 0.25f)) {
      s.prevValue = observed_[i].value;
      s.hasPrev = true;
    }
  }
}

void DenseRegistrar::summarise(const SampleLevel& level, double sigma,
                               RegistrationResult& result) const {
  // Judged against the key's own contrast, not the robust sigma: that grows with a bad fit and
  // must not excuse it. An unrelated image leaves residuals of about the contrast.
  const float fit = fitThreshold(level);
  size_t inside = 0, inliers = 0, keyInliers = 0;
  double sk = 0, so = 0, skk = 0, soo = 0, sko = 0;
  for (size_t i = 0; i < level.samples.size(); ++i) {
    if (!observed_[i].inside) continue;
    ++inside;
    const Residual& r = residuals_[i];
    const bool key = fitsKey(r, fit);
    keyInliers += key;
    inliers += key || fitsPrev(r, fit);
    const double k = level.samples[i].keyValue, o = observed_[i].value;
    sk += k;
    so += o;
    skk += k * k;
    soo += o * o;
    sko += k * o;
  }
  const double total = static_cast<double>(std::max<size_t>(1, level.samples.size()));
  result.visibleFraction = inside / total;
  result.inlierFraction = inside ? static_cast<double>(inliers) / inside : 0.0;
  result.keyInlierFraction = inside ? static_cast<double>(keyInliers) / inside : 0.0;
  if (inside > 1) {
    const double n = static_cast<double>(inside);
    const double vk = skk - sk * sk / n, vo = soo - so * so / n;
    result.correlation = (sko - sk * so / n) / std::sqrt(std::max(1e-9, vk * vo));
  }
  result.sigma = sigma;
}

cv::Point2f DenseRegistrar::searchShift(const BoxPyramid::Level& image, const SampleLevel& level,
                                        const std::vector<cv::Point2f>& p, int radius) {
  // Zero-mean normalised correlation, so that a change of exposure does not move the peak.
  scratch_.clear();
  fitted_.clear();
  double km = 0.0;
  for (const RegistrationSample& s : level.samples) {
    const cv::Vec3i& t = triangles_[s.triangle];
    fitted_.push_back(s.bary[0] * p[t[0]] + s.bary[1] * p[t[1]] + s.bary[2] * p[t[2]] -
                      image.origin);
    km += s.keyValue;
  }
  km /= std::max<size_t>(1, level.samples.size());
  const int cols = image.image.cols - 1, rows = image.image.rows - 1;
  double best = -2.0, atZero = -2.0;
  cv::Point2f shift(0.f, 0.f);
  for (int dy = -radius; dy <= radius; ++dy)
    for (int dx = -radius; dx <= radius; ++dx) {
      double sk = 0, si = 0, sii = 0, skk = 0, ski = 0;
      int n = 0;
      for (size_t i = 0; i < fitted_.size(); ++i) {
        const float x = fitted_[i].x + dx, y = fitted_[i].y + dy;
        if (!(x >= 0.f && y >= 0.f && x < cols && y < rows)) continue;
        const double v = bilinear(image.image, x, y), k = level.samples[i].keyValue - km;
        si += v;
        sii += v * v;
        sk += k;
        skk += k * k;
        ski += k * v;
        ++n;
      }
      if (n < static_cast<int>(fitted_.size()) / 2) continue;
      const double vi = sii - si * si / n, vk = skk - sk * sk / n;
      const double ncc = (ski - sk * si / n) / std::sqrt(std::max(1e-9, vi * vk));
      if (dx == 0 && dy == 0) atZero = ncc;
      // Ties (flat images) keep the prediction: prefer the smaller shift.
      if (ncc > best + 1e-6 || (ncc > best - 1e-6 && dx * dx + dy * dy < shift.dot(shift))) {
        best = std::max(best, ncc);
        shift = cv::Point2f(static_cast<float>(dx), static_cast<float>(dy));
      }
    }
  // A level with little structure correlates by chance: only a clear peak moves the mesh.
  return best > 0.5 && best > atZero + 0.1 ? shift : cv::Point2f(0.f, 0.f);
}

RegistrationResult DenseRegistrar::run(const BoxPyramid& current,
                                       std::vector<cv::Point2f>& positions) {
  RegistrationResult result;
  outliers_.box = cv::Rect();  // until the finest level says otherwise
  outliers_.mask = cv::Mat1b();
  outliers_.outliers = outliers_.samples = 0;
  if (levels_.empty() || positions.size() != keyPositions_.size()) return result;
  result.solved = true;
  prevGain_ = gain_;
  prevBias_ = bias_;
  const size_t n = positions.size();
  std::vector<cv::Point2f> p(n), prediction(n);
  Eigen::VectorXd d;
  bool searched = false;
  for (SampleLevel& level : levels_) {
    if (level.level >= current.levels()) continue;
    const BoxPyramid::Level& image = current.level(level.level);
    const float s = 1.f / static_cast<float>(1 << level.level);
    for (size_t i = 0; i < n; ++i) p[i] = prediction[i] = positions[i] * s;
    if (!searched) {
      searched = true;
      const int radius = std::min(12, static_cast<int>(std::ceil(options_.searchRadius * s)));
      const cv::Point2f shift = radius > 0 ? searchShift(image, level, p, radius) : cv::Point2f();
      for (cv::Point2f& q : p) q += shift;
    }
    for (int it = 0; it < options_.iterations; ++it) {
      observe(image, level, p);
      const double sigma = robustSigma(level);
      equations_.clear();
      weigh(level, sigma);
      accumulate(level);
      addPriors(p, prediction, s);
      if (!equations_.solve(d)) {
        result.solved = false;
        break;
      }
      double step = 0.0;
      for (size_t i = 0; i < n; ++i) {
        p[i] += cv::Point2f(static_cast<float>(d[K * i]), static_cast<float>(d[K * i + 1]));
        // Shading scales the texture's contrast, it never erases it: a gain near -1 would let
        // any flat patch (the background where the surface was) fit the key.
        gain_[i] =
            std::clamp(gain_[i] + d[K * i + 2], options_.minGain - 1.0, options_.maxGain - 1.0);
        bias_[i] += d[K * i + 3];
        step = std::max(step, std::hypot(d[K * i], d[K * i + 1]));
      }
      ++result.iterations;
      if (step < options_.stopPx) break;
    }
    observe(image, level, p);
    const double sigma = robustSigma(level);
    weigh(level, sigma);
    updateAppearance(level);
    for (size_t i = 0; i < n; ++i) positions[i] = p[i] / s;
    if (&level == &levels_.back()) {
      summarise(level, sigma, result);
      mapOutliers(level, p);
    }
  }
  return result;
}

void DenseRegistrar::mapOutliers(const SampleLevel& level, const std::vector<cv::Point2f>& p) {
  OutlierMap& m = outliers_;
  m.box = cv::Rect();
  m.mask = cv::Mat1b();
  m.outliers = m.samples = 0;
  const int scale = 1 << level.level, step = std::max(1, level.step);
  m.cell = scale * step;
  const float fit = fitThreshold(level);
  outlierPoints_.clear();
  for (size_t i = 0; i < level.samples.size(); ++i) {
    if (!observed_[i].inside) continue;
    ++m.samples;
    const Residual& r = residuals_[i];
    if (fitsKey(r, fit) || fitsPrev(r, fit)) continue;
    const RegistrationSample& s = level.samples[i];
    const cv::Vec3i& t = triangles_[s.triangle];
    const cv::Point2f x = s.bary[0] * p[t[0]] + s.bary[1] * p[t[1]] + s.bary[2] * p[t[2]];
    outlierPoints_.emplace_back(cvFloor(x.x + 0.5f), cvFloor(x.y + 0.5f));
  }
  m.outliers = static_cast<int>(outlierPoints_.size());
  if (outlierPoints_.empty()) return;
  // Each sample stands for the step x step cell of the sampling grid around it.
  const int before = step / 2;
  cv::Rect box = cv::boundingRect(outlierPoints_);
  box = cv::Rect(box.x - before, box.y - before, box.width + step, box.height + step);
  cv::Mat1b cells = viewOf(levelOutliers_, box.size());
  cells.setTo(0);
  for (const cv::Point& q : outlierPoints_)
    for (int y = q.y - before - box.y, y1 = y + step; y < y1; ++y) {
      uint8_t* row = cells[y] + (q.x - before - box.x);
      for (int x = 0; x < step; ++x) row[x] = 255;
    }
  // Level px x is frame px x * scale: its frame cell starts half a level px before that.
  m.box = cv::Rect(box.x * scale - scale / 2, box.y * scale - scale / 2, box.width * scale,
                   box.height * scale);
  m.mask = viewOf(frameOutliers_, m.box.size());
  cv::resize(cells, m.mask, m.box.size(), 0, 0, cv::INTER_NEAREST);
}

}  // namespace retexture
