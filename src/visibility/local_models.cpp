// SPDX-License-Identifier: GPL-3.0-or-later
// LocalModels: windows on the key outline, smoothed colour histograms, SnapCut's confidences.
#include "visibility/local_models.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

namespace retexture {
namespace {

constexpr int kShapeSteps = 64;               // shape table entries per unit of d^2 / sigma_s^2
constexpr int kShapeSize = 16 * kShapeSteps;  // f_s = 1 - exp(-16) is 1 beyond
// Densities of a colour neither side showed in the key window: p_c = 1/2 there.
constexpr float kFloor = 0.1f / LocalModels::kBins;

// Adds weight w at colour c to a histogram with a [1 2 1] kernel along every channel (a Parzen
// estimate: a window has a few hundred samples a side, too few for 2^14 bare bins).
void splat(const cv::Vec3b& c, std::vector<float>& h) {
  const int y = c[0] >> 4, r = c[1] >> 3, b = c[2] >> 3;
  constexpr float kKernel[3] = {0.25f, 0.5f, 0.25f};
  for (int dy = -1; dy <= 1; ++dy) {
    if (y + dy < 0 || y + dy > 15) continue;
    for (int dr = -1; dr <= 1; ++dr) {
      if (r + dr < 0 || r + dr > 31) continue;
      const float wyr = kKernel[dy + 1] * kKernel[dr + 1];
      float* row = h.data() + ((y + dy) << 10 | (r + dr) << 5);
      for (int db = -1; db <= 1; ++db)
        if (b + db >= 0 && b + db <= 31) row[b + db] += wyr * kKernel[db + 1];
    }
  }
}

float segmentDistance2(const cv::Vec4f& s, float x, float y) {
  const float ux = s[2] - s[0], uy = s[3] - s[1];
  const float dx = x - s[0], dy = y - s[1];
  const float len2 = ux * ux + uy * uy;
  const float t = len2 > 0.f ? std::clamp((dx * ux + dy * uy) / len2, 0.f, 1.f) : 0.f;
  const float ex = dx - t * ux, ey = dy - t * uy;
  return ex * ex + ey * ey;
}

}  // namespace

Status LocalModelsOptions::check() const {
  if (window < 0 || window > 512)
    return Status::error("local models: the window must be 0 (off) to 512 px");
  if (!(overlap >= 0.0 && overlap < 0.9))
    return Status::error("local models: the overlap must be in [0, 0.9)");
  if (gap < 0 || !(prior >= 0.0) || !(sigmaMin > 0.0) || !(fCutoff >= 0.0 && fCutoff < 1.0))
    return Status::error("local models: bad gap, prior, sigmaMin or fCutoff");
  return Status::success();
}

Status LocalModels::learn(const cv::Mat3b& colour, cv::Point origin, const cv::Mat1b& region,
                          const LocalModelsOptions& options, const ColorModel* global) {
  clear();
  topology_.clear();
  if (Status st = options.check(); !st) return st;
  options_ = options;
  if (options.window == 0) return Status::success();
  if (colour.empty() || colour.size() != region.size())
    return Status::error("local models need a colour crop and a region mask of the same size");
  try {
    const cv::Mat1b inside = region != 0;
    // Distance to the outline: to the nearest pixel of the other side, less half a pixel.
    cv::Mat1f in, out;
    cv::distanceTransform(inside, in, cv::DIST_L2, cv::DIST_MASK_5);
    cv::distanceTransform(~inside, out, cv::DIST_L2, cv::DIST_MASK_5);
    const cv::Mat1f distance = in + out - 0.5f;
    globalPrior(global);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(inside.clone(), contours, cv::RETR_LIST, cv::CHAIN_APPROX_NONE);
    const double step = std::max(1.0, options.window * (1.0 - options.overlap));
    for (const std::vector<cv::Point>& contour : contours) {
      // A window every `step` px of arc length, starting at the contour's first point.
      double along = step;
      for (size_t i = 0; i < contour.size(); ++i) {
        if (i > 0) along += cv::norm(contour[i] - contour[i - 1]);
        if (along < step) continue;
        along -= step;
        LocalWindow w;
        w.key = cv::Point2f(contour[i] + origin);
        w.centre = w.key;
        learnWindow(colour, origin, inside, distance, w);
        windows_.push_back(std::move(w));
      }
    }
    const int side = options.window, half = side / 2;
    offsetWeight_.resize(static_cast<size_t>(side) * side);
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x)
        offsetWeight_[y * side + x] = 1.f / (std::hypot(float(x - half), float(y - half)) + 1.f);
    shape_.resize(kShapeSize);
    for (int k = 0; k < kShapeSize; ++k) shape_[k] = 1.f - std::exp(-float(k) / kShapeSteps);
    return Status::success();
  } catch (const std::exception& e) {  // cv::Exception or bad_alloc
    clear();
    return Status::error(std::string("local models: ") + e.what());
  }
}

void LocalModels::globalPrior(const ColorModel* global) {
  prior_.assign(kBins, 0.5f);
  if (!global || global->empty()) return;
  uint8_t c[3];
  for (int bin = 0; bin < kBins; ++bin) {
    // The bin's centre colour (Y' 16 levels a bin, Cr and Cb 8).
    c[0] = static_cast<uint8_t>((bin >> 10) * 16 + 8);
    c[1] = static_cast<uint8_t>((bin >> 5 & 31) * 8 + 4);
    c[2] = static_cast<uint8_t>((bin & 31) * 8 + 4);
    const int g = ColorModel::binOf(c);
    const double d =
        std::clamp<double>(global->foregroundCost(g) - global->backgroundCost(g), -30, 30);
    prior_[bin] = static_cast<float>(1.0 / (1.0 + std::exp(d)));
  }
}

void LocalModels::learnWindow(const cv::Mat3b& colour, cv::Point origin, const cv::Mat1b& region,
                              const cv::Mat1f& distance, LocalWindow& w) {
  const int side = options_.window, half = side / 2;
  const cv::Point c = cv::Point(cvRound(w.key.x), cvRound(w.key.y)) - origin;
  const cv::Rect rect =
      cv::Rect(c.x - half, c.y - half, side, side) & cv::Rect(0, 0, colour.cols, colour.rows);
  fg_.assign(kBins, 0.f);
  bg_.assign(kBins, 0.f);
  double fgCount = 0.0, bgCount = 0.0;
  const float gap = static_cast<float>(options_.gap);
  for (int y = rect.y; y < rect.br().y; ++y) {
    for (int x = rect.x; x < rect.br().x; ++x) {
      if (distance(y, x) < gap) continue;  // the outline's blend of both sides
      if (region(y, x)) {
        splat(colour(y, x), fg_);
        ++fgCount;
      } else {
        splat(colour(y, x), bg_);
        ++bgCount;
      }
    }
  }
  w.probability.resize(kBins);
  const float fs = fgCount > 0 ? float(1.0 / fgCount) : 0.f;
  const float bs = bgCount > 0 ? float(1.0 / bgCount) : 0.f;
  const float prior = static_cast<float>(options_.prior);
  for (int bin = 0; bin < kBins; ++bin) {
    // The window's own answer, as sure as the samples it has of that colour.
    const float f = fg_[bin] * fs + kFloor, b = bg_[bin] * bs + kFloor;
    const float seen = fg_[bin] + bg_[bin];
    const float p = (seen * f / (f + b) + prior * prior_[bin]) / (seen + prior);
    w.probability[bin] = static_cast<uint8_t>(std::lround(255.f * p));
  }
  // SnapCut's f_c = 1 - sum |L - p_c| omega / sum omega, omega = exp(-d^2 / sigma_c^2) with
  // sigma_c = half the window: the pixels near the outline count most.
  const double sigmaC2 = double(half) * half;
  double error = 0.0, total = 0.0;
  for (int y = rect.y; y < rect.br().y; ++y) {
    for (int x = rect.x; x < rect.br().x; ++x) {
      const double d = std::max(distance(y, x), 0.f);
      const double omega = std::exp(-d * d / sigmaC2);
      const double p = w.probability[binOf(colour(y, x).val)] / 255.0;
      error += omega * std::abs((region(y, x) ? 1.0 : 0.0) - p);
      total += omega;
    }
  }
  w.separability = total > 0.0 ? static_cast<float>(1.0 - error / total) : 0.f;
  // sigma_s (eq. 3): sigmaMin up to fCutoff, then a (f_c - fCutoff)^2 more, the side at f_c = 1.
  const double over = std::max(0.0, w.separability - options_.fCutoff);
  const double a = (side - options_.sigmaMin) / std::pow(1.0 - options_.fCutoff, 2.0);
  w.sigma = static_cast<float>(options_.sigmaMin + a * over * over);
}

void LocalModels::attach(const Mesh& mesh) {
  // Each window follows the three key nodes nearest to its centre (inverse-distance weights):
  // a topology change keeps the key positions, so this finds the same place on the surface.
  topology_ = mesh.triangles;
  const int n = static_cast<int>(mesh.positions.size());
  for (LocalWindow& w : windows_) {
    float best[3] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max(),
                     std::numeric_limits<float>::max()};
    cv::Vec3i nodes(-1, -1, -1);
    for (int i = 0; i < n; ++i) {
      const cv::Point2f d = mesh.positions[i] - w.key;
      float d2 = d.x * d.x + d.y * d.y;
      int node = i;
      for (int k = 0; k < 3; ++k) {
        if (d2 < best[k]) {
          std::swap(d2, best[k]);
          std::swap(node, nodes[k]);
        }
      }
    }
    float sum = 0.f;
    for (int k = 0; k < 3; ++k) {
      w.weights[k] = nodes[k] < 0 ? 0.f : 1.f / (std::sqrt(best[k]) + 1.f);
      sum += w.weights[k];
    }
    for (int k = 0; k < 3; ++k) w.weights[k] = sum > 0.f ? w.weights[k] / sum : 0.f;
    w.nodes = nodes;
  }
}

void LocalModels::place(const Mesh& mesh, const std::vector<cv::Point2f>& positions) {
  if (windows_.empty() || positions.size() != mesh.positions.size()) return;
  if (mesh.triangles != topology_ || windows_.front().nodes[0] >= int(positions.size()))
    attach(mesh);
  for (LocalWindow& w : windows_) {
    cv::Point2f motion(0.f, 0.f);
    for (int k = 0; k < 3; ++k) {
      const int i = w.nodes[k];
      if (i >= 0) motion += w.weights[k] * (positions[i] - mesh.positions[i]);
    }
    w.centre = w.key + motion;
  }
}

void LocalModels::nearestSegments(const Trimap& trimap, const std::vector<cv::Point2f>& positions,
                                  const std::vector<cv::Vec3i>& triangles) {
  // The outline's edges in box pixels, and for every T_U cell the edge nearest its centre: a
  // pixel's distance to the outline is then its distance to its cell's edge (within a cell).
  const cv::Point2f tl(trimap.box.tl());
  segments_.clear();
  for (const cv::Vec2i& e : trimap.boundaryEdges()) {
    const cv::Vec3i& t = triangles[e[0]];
    const cv::Point2f a = positions[t[e[1]]] - tl, b = positions[t[(e[1] + 1) % 3]] - tl;
    segments_.emplace_back(a.x, a.y, b.x, b.y);
  }
  const int s = trimap.scale;
  const cv::Mat1b& labels = trimap.labels;
  cellSegment_.create(labels.size());
  cellSegment_.setTo(-1);
  const float reach = shapeReach(s);
  cellDistance2_.create(labels.size());
  cellDistance2_.setTo(reach * reach);
  const float centre = 0.5f * (s - 1);
  for (size_t i = 0; i < segments_.size(); ++i) {
    const cv::Vec4f& g = segments_[i];
    const int x0 = std::max(0, int(std::floor((std::min(g[0], g[2]) - reach) / s)));
    const int y0 = std::max(0, int(std::floor((std::min(g[1], g[3]) - reach) / s)));
    const int x1 = std::min(labels.cols - 1, int(std::ceil((std::max(g[0], g[2]) + reach) / s)));
    const int y1 = std::min(labels.rows - 1, int(std::ceil((std::max(g[1], g[3]) + reach) / s)));
    for (int cy = y0; cy <= y1; ++cy) {
      const uint8_t* label = labels[cy];
      float* best = cellDistance2_[cy];
      int* index = cellSegment_[cy];
      for (int cx = x0; cx <= x1; ++cx) {
        if (label[cx] != Trimap::kUnknown) continue;
        const float d2 = segmentDistance2(g, s * cx + centre, s * cy + centre);
        if (d2 < best[cx]) best[cx] = d2, index[cx] = static_cast<int>(i);
      }
    }
  }
}

void LocalModels::probability(const Trimap& trimap, const std::vector<cv::Point2f>& positions,
                              const std::vector<cv::Vec3i>& triangles, const cv::Mat3b& colour,
                              const cv::Mat1b& meshMask, cv::Mat1w& out) {
  const cv::Size size = trimap.box.size();
  out.create(size);
  out.setTo(kNone);
  if (windows_.empty()) return;
  nearestSegments(trimap, positions, triangles);
  const size_t area = static_cast<size_t>(size.area());
  distance2_.resize(area);
  sum_.resize(area);
  weight_.resize(area);
  const int s = trimap.scale;
  const float reach = shapeReach(s), cap = reach * reach;  // as nearestSegments()
  // Pixels of T_U only: their distance to the outline, and empty sums.
  for (const cv::Point& cell : trimap.unknown) {
    const int segment = cellSegment_(cell);
    const int y1 = std::min(s * (cell.y + 1), size.height),
              x1 = std::min(s * (cell.x + 1), size.width);
    for (int y = s * cell.y; y < y1; ++y) {
      for (int x = s * cell.x; x < x1; ++x) {
        const size_t i = static_cast<size_t>(y) * size.width + x;
        distance2_[i] =
            segment < 0 ? cap : segmentDistance2(segments_[segment], float(x), float(y));
        sum_[i] = weight_[i] = 0.f;
      }
    }
  }
  for (const LocalWindow& w : windows_) blendWindow(w, trimap, colour, meshMask);
  for (const cv::Point& cell : trimap.unknown) {
    const int y1 = std::min(s * (cell.y + 1), size.height),
              x1 = std::min(s * (cell.x + 1), size.width);
    for (int y = s * cell.y; y < y1; ++y) {
      uint16_t* row = out[y];
      for (int x = s * cell.x; x < x1; ++x) {
        const size_t i = static_cast<size_t>(y) * size.width + x;
        if (weight_[i] > 0.f) row[x] = static_cast<uint16_t>(sum_[i] / weight_[i] * kOne + 0.5f);
      }
    }
  }
}

void LocalModels::blendWindow(const LocalWindow& w, const Trimap& trimap, const cv::Mat3b& colour,
                              const cv::Mat1b& meshMask) {
  const cv::Size size = trimap.box.size();
  const int side = options_.window, half = side / 2, s = trimap.scale;
  const cv::Point2f c = w.centre - cv::Point2f(trimap.box.tl());
  const cv::Point corner(cvRound(c.x) - half, cvRound(c.y) - half);
  const cv::Rect rect = cv::Rect(corner, cv::Size(side, side)) & cv::Rect(cv::Point(), size);
  if (rect.empty()) return;
  const float toIndex = kShapeSteps / (w.sigma * w.sigma);
  const uint8_t* table = w.probability.data();
  constexpr float kByte = 1.f / 255.f;
  // Cell by cell: only T_U cells have pixels to blend.
  const int cx0 = rect.x / s, cx1 = (rect.br().x - 1) / s;
  for (int cy = rect.y / s; cy <= (rect.br().y - 1) / s; ++cy) {
    const uint8_t* label = trimap.labels[cy];
    const int y0 = std::max(cy * s, rect.y), y1 = std::min(cy * s + s, rect.br().y);
    for (int cx = cx0; cx <= cx1; ++cx) {
      if (label[cx] != Trimap::kUnknown) continue;
      const int x0 = std::max(cx * s, rect.x), x1 = std::min(cx * s + s, rect.br().x);
      for (int y = y0; y < y1; ++y) {
        const cv::Vec3b* pixel = colour[y];
        const uint8_t* inside = meshMask[y];
        const float* offset = offsetWeight_.data() + (y - corner.y) * side - corner.x;
        const size_t row = static_cast<size_t>(y) * size.width;
        for (int x = x0; x < x1; ++x) {
          const size_t i = row + x;
          const float pc = table[binOf(pixel[x].val)] * kByte;
          const int k = std::min(static_cast<int>(distance2_[i] * toIndex), kShapeSize - 1);
          const float fs = shape_[k];
          // p = f_s M + (1 - f_s) p_c
          const float p = inside[x] ? fs + (1.f - fs) * pc : (1.f - fs) * pc;
          sum_[i] += offset[x] * p;
          weight_[i] += offset[x];
        }
      }
    }
  }
}

float LocalModels::separabilityMin() const {
  float m = windows_.empty() ? 0.f : 1.f;
  for (const LocalWindow& w : windows_) m = std::min(m, w.separability);
  return m;
}

float LocalModels::separabilityMean() const {
  double sum = 0.0;
  for (const LocalWindow& w : windows_) sum += w.separability;
  return windows_.empty() ? 0.f : static_cast<float>(sum / windows_.size());
}

}  // namespace retexture
