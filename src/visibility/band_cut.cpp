// SPDX-License-Identifier: GPL-3.0-or-later
// BandCut: capacity tables from the colour model, and the optional coarse-to-fine cut.
#include "visibility/band_cut.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>

namespace retexture {
namespace {

constexpr double kUnitsPerNat = 16.0;  // integer capacity resolution
constexpr int kSmoothTable = 4096;

}  // namespace

Status BandCut::setModel(const ColorModel& model) {
  if (model.empty()) return Status::error("graph cut: the colour model is empty");
  model_ = model;
  tabulate();
  coarse_.clear();
  mid_.clear();
  fine_.clear();
  return Status::success();
}

void BandCut::setOptions(const BandCutOptions& options) {
  options_ = options;
  coarse_.setColourHysteresis(options.colourHysteresis);
  mid_.setColourHysteresis(options.colourHysteresis);
  fine_.setColourHysteresis(options.colourHysteresis);
  if (!model_.empty()) tabulate();
}

void BandCut::tabulate() {
  const double dataScale = kUnitsPerNat * options_.lambda;
  costs_.data.resize(ColorModel::kBins);
  for (int bin = 0; bin < ColorModel::kBins; ++bin) {
    const double d = std::clamp<double>(model_.backgroundCost(bin) - model_.foregroundCost(bin),
                                        -options_.maxDataCost, options_.maxDataCost);
    costs_.data[bin] = static_cast<int>(std::lround(dataScale * d));
  }
  // log(p / (1 - p)) of a probability map, as clamped as the colour table's.
  constexpr int kSteps = CutCosts::kProbabilitySteps;
  costs_.probability.resize(kSteps + 1);
  for (int k = 0; k <= kSteps; ++k) {
    const double p = std::clamp((k + 0.0) / kSteps, 0.25 / kSteps, 1.0 - 0.25 / kSteps);
    const double d =
        std::clamp(std::log(p / (1.0 - p)), -options_.maxDataCost, options_.maxDataCost);
    costs_.probability[k] = static_cast<int>(std::lround(dataScale * d));
  }
  // gamma * exp(-beta d^2) / dist, tabulated over d^2 up to where it rounds to zero.
  const double top = kUnitsPerNat * options_.gamma;
  const double beta = model_.beta();
  const double reach = beta > 0.0 && top > 0.5 ? std::log(2.0 * top) / beta : 0.0;
  const int size = reach > 0.0 ? kSmoothTable : 1;
  costs_.smoothIndexScale = reach > 0.0 ? static_cast<float>((size - 1) / reach) : 0.f;
  costs_.orthogonal.resize(size);
  costs_.diagonal.resize(size);
  for (int k = 0; k < size; ++k) {
    const double w = top * std::exp(-beta * (size > 1 ? k / costs_.smoothIndexScale : 0.0));
    costs_.orthogonal[k] = static_cast<int>(std::lround(w));
    costs_.diagonal[k] = static_cast<int>(std::lround(w / std::sqrt(2.0)));
  }
  // A fixed pixel must never be cut from its terminal: more than all eight n-links.
  costs_.hard = 8 * std::max(costs_.orthogonal[0], 1) + 1;
}

// The next level's T_U: its cells (scale `scale`) within `radius` cells of a boundary between two
// coarse cells of different labels, where the coarse trimap was unknown; elsewhere the coarse
// labels.
void BandCut::refineProblem(const Trimap& coarse, const cv::Mat1b& coarseForeground, int scale,
                            int radius, Trimap& out) {
  const int s = coarse.scale / scale, r = std::max(radius, 1);  // s: cells per coarse cell, 2 or 4
  const cv::Size size((coarse.box.width + scale - 1) / scale,
                      (coarse.box.height + scale - 1) / scale);
  out.box = coarse.box;
  out.scale = scale;
  out.unknown.clear();
  cv::Mat1b& labels = out.labels;
  // Nearest-neighbour upsampling, a row of cells at a time (cv::resize is slower for this).
  labels.create(size);
  const int shift = s == 4 ? 2 : 1;
  for (int y = 0; y < size.height; y += s) {
    const uint8_t* cell = coarseForeground[y >> shift];
    uint8_t* row = labels[y];
    for (int x = 0; x < size.width; ++x) row[x] = cell[x >> shift];

    for (int k = 1; k < s && y + k < size.height; ++k) std::memcpy(labels[y + k], row, size.width);
  }

  // Marks the pixels of rectangle [x0, x1) x [y0, y1) whose coarse cell was unknown.
  auto mark = [&](int x0, int y0, int x1, int y1) {
    x0 = std::max(x0, 0), y0 = std::max(y0, 0);
    x1 = std::min(x1, size.width), y1 = std::min(y1, size.height);
    for (int y = y0; y < y1; ++y) {
      uint8_t* row = labels[y];
      const uint8_t* cell = coarse.labels[y / s];
      for (int x = x0; x < x1; ++x) {
        if (row[x] == Trimap::kUnknown || cell[x / s] != Trimap::kUnknown) continue;
        row[x] = Trimap::kUnknown;
        out.unknown.emplace_back(x, y);
      }
    }
  };
  // Walk the coarse T_U cells: a label change to the right or below is an outline segment.
  for (const cv::Point& c : coarse.unknown) {
    const uint8_t here = coarseForeground(c);
    if (c.x + 1 < coarseForeground.cols && coarseForeground(c.y, c.x + 1) != here) {
      const int x = s * (c.x + 1);
      mark(x - r, s * c.y - r, x + r, s * (c.y + 1) + r);
    }
    if (c.y + 1 < coarseForeground.rows && coarseForeground(c.y + 1, c.x) != here) {
      const int y = s * (c.y + 1);
      mark(s * c.x - r, y - r, s * (c.x + 1) + r, y + r);
    }
    // Left / above neighbours that are not unknown themselves would be missed by the walk.
    if (c.x > 0 && coarse.labels(c.y, c.x - 1) != Trimap::kUnknown &&
        coarseForeground(c.y, c.x - 1) != here) {
      const int x = s * c.x;
      mark(x - r, s * c.y - r, x + r, s * (c.y + 1) + r);
    }
    if (c.y > 0 && coarse.labels(c.y - 1, c.x) != Trimap::kUnknown &&
        coarseForeground(c.y - 1, c.x) != here) {
      const int y = s * c.y;
      mark(s * c.x - r, y - r, s * (c.x + 1) + r, y + r);
    }
  }
  // Row order (a counting sort) keeps the fine graph's node numbering local.
  std::vector<cv::Point>& cells = out.unknown;
  rowStart_.assign(size.height + 1, 0);
  for (const cv::Point& p : cells) ++rowStart_[p.y + 1];
  for (int y = 0; y < size.height; ++y) rowStart_[y + 1] += rowStart_[y];
  sorted_.resize(cells.size());
  for (const cv::Point& p : cells) sorted_[rowStart_[p.y]++] = p;
  cells.swap(sorted_);
  out.unknownPixels = static_cast<int>(cells.size());
}

Status BandCut::solve(const Trimap& trimap, const cv::Mat3b& colour, cv::Point colourOrigin,
                      cv::Mat1b& region, BandCutReport& report, const cv::Mat1w* probability) {
  const auto start = std::chrono::steady_clock::now();
  report = BandCutReport();
  if (costs_.empty()) return Status::error("graph cut: no colour model");
  if (trimap.labels.empty()) return Status::error("graph cut: empty trimap");
  const cv::Rect covered(colourOrigin, colour.size());
  if ((trimap.box & covered) != trimap.box)
    return Status::error("graph cut: the colour image does not cover the trimap's box");
  report.bandPixels = trimap.unknownPixels * trimap.scale * trimap.scale;
  Status st;
  try {
    if (trimap.scale == 1) {
      st = fine_.solve(trimap, colour, colourOrigin, costs_, options_.margin, options_.forceRebuild,
                       region, report.fine, probability);
      report.reused = report.fine.reused;
    } else {
      st = coarse_.solve(trimap, colour, colourOrigin, costs_, options_.margin,
                         options_.forceRebuild, coarseForeground_, report.coarse, probability);
      const Trimap* last = &trimap;
      const cv::Mat1b* lastForeground = &coarseForeground_;
      int radius = options_.refineRadius;
      if (st && trimap.scale == 4 && options_.midRadius > 0) {
        // 4 -> 2 -> 1: each band is narrower, and a narrow band is what keeps the max flow cheap.
        refineProblem(trimap, coarseForeground_, 2, options_.midRadius, midTrimap_);
        st = mid_.solve(midTrimap_, colour, colourOrigin, costs_, options_.fineMargin,
                        options_.forceRebuild, midForeground_, report.mid, probability);
        last = &midTrimap_;
        lastForeground = &midForeground_;
        radius = options_.midRadius;
      }
      if (st) {
        refineProblem(*last, *lastForeground, 1, radius, fineTrimap_);
        st = fine_.solve(fineTrimap_, colour, colourOrigin, costs_, options_.fineMargin,
                         options_.forceRebuild, region, report.fine, probability);
      }
      report.reused = report.coarse.reused && report.fine.reused &&
                      (report.mid.nodes == 0 || report.mid.reused);
    }
  } catch (const std::exception& e) {  // cv::Exception or bad_alloc
    st = Status::error(std::string("graph cut: ") + e.what());
  }
  report.nodes = report.coarse.nodes + report.mid.nodes + report.fine.nodes;
  report.us = std::chrono::duration_cast<std::chrono::microseconds>(
                  std::chrono::steady_clock::now() - start)
                  .count();
  return st;
}

}  // namespace retexture
