// SPDX-License-Identifier: GPL-3.0-or-later
// OccluderMask: outlier cells -> colour models -> BK cut over the cells near them -> feathered
// mask.
#include "visibility/occluder_mask.hpp"

#include <maxflow/graph.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "mesh/triangle_raster.hpp"
#include "render/frame_buffer.hpp"
#include "visibility/frame_colour.hpp"

namespace retexture {
namespace {

using FlowGraph = maxflow::Graph<int, int, int>;  // instantiated in libmaxflow
constexpr double kUnit = 64.0;                    // capacity units per nat

[[noreturn]] void graphError(const char* message) {
  // libmaxflow would call exit(1); update() reports it as a Status instead.
  throw std::runtime_error(std::string("maxflow: ") + message);
}

// Erosion or dilation by a (2 r + 1)^2 kernel. The images are views into larger buffers: the
// border must not be read from the buffer's stale pixels beyond the view.
void morph(int op, const cv::Mat1b& in, cv::Mat1b& out, int r, int shape = cv::MORPH_RECT) {
  cv::morphologyEx(in, out, op, cv::getStructuringElement(shape, {2 * r + 1, 2 * r + 1}), {-1, -1},
                   1, cv::BORDER_CONSTANT | cv::BORDER_ISOLATED,
                   cv::morphologyDefaultBorderValue());
}

int capacity(double nats) {
  return static_cast<int>(std::lround(std::max(0.0, nats) * kUnit));
}

}  // namespace

struct OccluderMask::Graph {
  std::unique_ptr<FlowGraph> flow;
  int nodeRoom = 0, edgeRoom = 0;
};

Status OccluderOptions::check() const {
  if (cell < 1 || cell > 16) return Status::error("occluder mask: the cell must be 1-16 px");
  if (reachPx < 0 || minOutlierCells < 1) return Status::error("occluder mask: bad reach");
  if (!(outlierShare > 0 && outlierShare <= 1 && confidentShare > 0 && confidentShare < 1 &&
        refresh > 0 && refresh <= 1))
    return Status::error("occluder mask: shares must lie in (0, 1]");
  if (!(outlierEvidence >= 0 && inlierEvidence >= 0 && bias >= 0 && smoothness >= 0 &&
        maxCost > 0 && forgetAfter >= 0 && grow >= 0))
    return Status::error("occluder mask: weights must be >= 0");
  return Status::success();
}

OccluderMask::OccluderMask(const OccluderOptions& options)
    : options_(options), graph_(std::make_unique<Graph>()), feather_(options.feather) {}

OccluderMask::~OccluderMask() = default;
OccluderMask::OccluderMask(OccluderMask&&) noexcept = default;
OccluderMask& OccluderMask::operator=(OccluderMask&&) noexcept = default;

void OccluderMask::tabulate(const Histogram& h, std::vector<float>& costs) const {
  // A [1 2 1] blur along each axis: a colour next to a seen one is nearly as likely.
  static constexpr int kDims[3] = {8, 16, 16}, kStride[3] = {256, 16, 1};
  Histogram a = h, b{};
  for (int axis = 0; axis < 3; ++axis) {
    b.fill(0.f);
    for (int i = 0; i < kBins; ++i) {
      const int k = i / kStride[axis] % kDims[axis];
      float sum = 2.f * a[i], w = 2.f;
      if (k > 0) sum += a[i - kStride[axis]], w += 1.f;
      if (k + 1 < kDims[axis]) sum += a[i + kStride[axis]], w += 1.f;
      b[i] = sum / w;
    }
    a = b;
  }
  double total = 0.0;
  for (float v : a) total += v;
  // A floor for colours never seen: the occluder model is learnt from a few hundred cells.
  constexpr double kFloor = 0.02;
  costs.resize(kBins);
  for (int i = 0; i < kBins; ++i) {
    const double p = (1.0 - kFloor) * a[i] / std::max(total, 1e-9) + kFloor / kBins;
    costs[i] = static_cast<float>(std::min(-std::log(p), options_.maxCost));
  }
}

Status OccluderMask::learn(const FrameView& keyFrame, const cv::Mat1b& region) {
  learnt_ = false;
  clear();
  Status st = options_.check();
  if (!st) return st;
  const cv::Rect box = cv::boundingRect(region) & cv::Rect(0, 0, keyFrame.width, keyFrame.height);
  if (box.empty()) return Status::error("occluder mask: empty key region");
  st = FrameColour::crop(keyFrame, box, colour_);
  if (!st) return st;
  Histogram h{};
  for (int y = 0; y < box.height; ++y) {
    const uint8_t* m = region.ptr<uint8_t>(y + box.y) + box.x;
    for (int x = 0; x < box.width; ++x)
      if (m[x]) h[binOf(colour_(y, x).val)] += 1.f;
  }
  tabulate(h, surfaceCost_);
  // The surface cost that confidentShare of the region's own pixels stay below.
  std::vector<std::pair<float, float>> byCost(kBins);
  double total = 0.0;
  for (int i = 0; i < kBins; ++i) {
    byCost[i] = {surfaceCost_[i], h[i]};
    total += h[i];
  }
  std::sort(byCost.begin(), byCost.end());
  double seen = 0.0;
  confidentCost_ = static_cast<float>(options_.maxCost);
  for (const auto& [cost, count] : byCost) {
    seen += count;
    if (seen >= options_.confidentShare * total) {
      confidentCost_ = cost;
      break;
    }
  }
  learnt_ = true;
  return Status::success();
}

void OccluderMask::clear() {
  hasOccluder_ = false;
  framesWithout_ = 0;
  occluder_.fill(0.f);
  noOccluder();
}

void OccluderMask::noOccluder() {
  box_ = cv::Rect();
  mask_ = cv::Mat1b();
  cellBox_ = cv::Rect();
  labels_ = cv::Mat1b();
  if (hasOccluder_ && ++framesWithout_ > options_.forgetAfter) {
    hasOccluder_ = false;
    occluder_.fill(0.f);
  }
}

bool OccluderMask::buildGrid(const FrameView& frame, const std::vector<cv::Point2f>& positions,
                             const std::vector<cv::Vec3i>& triangles, const cv::Mat1b& outliers,
                             const cv::Rect& outlierBox) {
  const int c = options_.cell;
  const cv::Rect outline = cv::boundingRect(positions) & cv::Rect(0, 0, frame.width, frame.height);
  if (outline.empty()) return false;
  // Cells on a fixed frame grid (the same cell every frame), whole cells inside the frame only.
  const int x0 = outline.x / c * c, y0 = outline.y / c * c;
  const int x1 = std::min((outline.br().x + c - 1) / c, frame.width / c) * c;
  const int y1 = std::min((outline.br().y + c - 1) / c, frame.height / c) * c;
  if (x1 <= x0 || y1 <= y0) return false;
  gridBox_ = cv::Rect(x0, y0, x1 - x0, y1 - y0);
  const cv::Size cells(gridBox_.width / c, gridBox_.height / c);
  share_ = FrameBuffer::viewOf(buffers_[1], cells);
  share_.setTo(0);
  const cv::Rect common = outlierBox & gridBox_;
  if (common.empty() || outliers.size() != outlierBox.size()) return false;
  // A 2x2 sub-grid of each cell samples the outliers (they come in cells of 2^level px).
  const int lo = c / 4, hi = std::min(c - 1, 3 * c / 4);
  int outlierCells = 0;
  const int minShare = static_cast<int>(std::ceil(options_.outlierShare * 4.0));
  for (int cy = (common.y - y0) / c; cy * c + y0 < common.br().y; ++cy) {
    uint8_t* row = share_[cy];
    for (int cx = (common.x - x0) / c; cx * c + x0 < common.br().x; ++cx) {
      int hits = 0;
      for (int sy : {lo, hi})
        for (int sx : {lo, hi}) {
          const cv::Point p(x0 + cx * c + sx, y0 + cy * c + sy);
          if (common.contains(p)) hits += outliers(p - outlierBox.tl()) != 0;
        }
      row[cx] = static_cast<uint8_t>(hits * 255 / 4);
      outlierCells += hits >= minShare;
    }
  }
  if (outlierCells < options_.minOutlierCells) return false;

  // The cut's reach: the outlier cells dilated, within the outline.
  const int reach = (options_.reachPx + c - 1) / c;
  cv::Mat1b seeds = FrameBuffer::viewOf(buffers_[4], cells);
  cv::threshold(share_, seeds, minShare * 255 / 4 - 1, 1, cv::THRESH_BINARY);
  // Isolated outlier cells (noise, a misfit at an edge) do not widen the reach: only those with
  // two more in their 5 x 5 neighbourhood (an occluder's edge is a chain of them).
  cv::Mat1b near = FrameBuffer::viewOf(buffers_[2], cells);
  cv::boxFilter(seeds, near, -1, {5, 5}, {-1, -1}, false,
                cv::BORDER_CONSTANT | cv::BORDER_ISOLATED);
  for (int y = 0; y < near.rows; ++y)
    for (int x = 0; x < near.cols; ++x) near(y, x) = seeds(y, x) && near(y, x) >= 3 ? 255 : 0;
  morph(cv::MORPH_DILATE, near, near, reach);
  const cv::Rect a = cv::boundingRect(near);
  if (a.empty()) return false;
  cellBox_ = cv::Rect(gridBox_.x + a.x * c, gridBox_.y + a.y * c, a.width * c, a.height * c);
  inside_ = FrameBuffer::viewOf(buffers_[0], a.size());
  inside_.setTo(0);
  const float s = 1.0f / static_cast<float>(c);
  const cv::Point2f origin(static_cast<float>(cellBox_.x), static_cast<float>(cellBox_.y));
  const cv::Rect2f reachBox(origin, cv::Size2f(cellBox_.size()));
  for (const cv::Vec3i& t : triangles) {
    const cv::Point2f& p0 = positions[t[0]];
    const cv::Point2f& p1 = positions[t[1]];
    const cv::Point2f& p2 = positions[t[2]];
    const float lx = std::min({p0.x, p1.x, p2.x}), hx = std::max({p0.x, p1.x, p2.x});
    const float ly = std::min({p0.y, p1.y, p2.y}), hy = std::max({p0.y, p1.y, p2.y});
    if (hx < reachBox.x || hy < reachBox.y || lx > reachBox.br().x || ly > reachBox.br().y)
      continue;
    cv::Point2f q[3];
    const cv::Point2f* p[3] = {&p0, &p1, &p2};
    // Cell (i, j)'s centre is the frame's origin + (i + 1/2) c: cell coordinates shift by 1/2.
    for (int k = 0; k < 3; ++k) q[k] = (*p[k] - origin) * s - cv::Point2f(0.5f, 0.5f);
    TriangleRaster::fill(inside_, q, uchar(255));
  }
  active_ = FrameBuffer::viewOf(buffers_[3], a.size());
  cv::bitwise_and(near(a), inside_, active_);
  share_ = share_(a);
  return true;
}

Status OccluderMask::cellColours(const FrameView& frame, OccluderReport& report) {
  colour_ = FrameBuffer::viewOf(colourBuffer_, cellBox_.size());
  const Status st = FrameColour::crop(frame, cellBox_, colour_);
  if (!st) return st;
  cellColour_ = FrameBuffer::viewOf(cellColourBuffer_, active_.size());
  cv::resize(colour_, cellColour_, active_.size(), 0, 0, cv::INTER_AREA);
  const int minShare = static_cast<int>(std::ceil(options_.outlierShare * 255.0 - 1.0));
  for (int y = 0; y < active_.rows; ++y)
    for (int x = 0; x < active_.cols; ++x)
      report.outlierCells += active_(y, x) && share_(y, x) >= minShare;
  return Status::success();
}

void OccluderMask::learnOccluder(OccluderReport& report) {
  // Outlier cells whose colour the surface seldom shows: the occluder's colours, pixel by pixel.
  const int c = options_.cell;
  const int minShare = static_cast<int>(std::ceil(options_.outlierShare * 255.0 - 1.0));
  Histogram h{};
  for (int y = 0; y < active_.rows; ++y)
    for (int x = 0; x < active_.cols; ++x) {
      if (!active_(y, x) || share_(y, x) < minShare) continue;
      if (surfaceCost_[binOf(cellColour_(y, x).val)] < confidentCost_) continue;
      ++report.confidentCells;
      for (int v = y * c; v < (y + 1) * c; ++v)
        for (int u = x * c; u < (x + 1) * c; ++u) h[binOf(colour_(v, u).val)] += 1.f;
    }
  if (report.confidentCells < options_.minOutlierCells ||
      report.confidentCells < options_.minConfident * report.outlierCells)
    return;
  double total = 0.0;
  for (float v : h) total += v;
  double old = 0.0;
  for (float v : occluder_) old += v;
  // Normalised blend: each frame's share is `refresh` whatever its cell count.
  const float keep =
      hasOccluder_ && old > 0 ? static_cast<float>((1.0 - options_.refresh) / old) : 0.f;
  const float add = static_cast<float>((hasOccluder_ ? options_.refresh : 1.0) / total);
  for (int i = 0; i < kBins; ++i) occluder_[i] = keep * occluder_[i] + add * h[i];
  hasOccluder_ = true;
  tabulate(occluder_, occluderCost_);
}

void OccluderMask::cut(OccluderReport& report) {
  const cv::Mat1b& act = active_;
  nodeOf_ = FrameBuffer::viewOf(nodeBuffer_, act.size());
  node_.clear();
  for (int y = 0; y < act.rows; ++y)
    for (int x = 0; x < act.cols; ++x) {
      nodeOf_(y, x) = act(y, x) ? static_cast<int>(node_.size()) : -1;
      if (act(y, x)) node_.push_back(y * act.cols + x);
    }
  const int n = static_cast<int>(node_.size());
  report.nodes = n;
  // Contrast constant 1 / (2 <|c_p - c_q|^2>) over the cut's edges (GrabCut).
  double sum = 0.0;
  int pairs = 0;
  auto diff2 = [&](int y0, int x0, int y1, int x1) {
    const cv::Vec3b& a = cellColour_(y0, x0);
    const cv::Vec3b& b = cellColour_(y1, x1);
    const int d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
    return static_cast<double>(d0 * d0 + d1 * d1 + d2 * d2);
  };
  for (int y = 0; y < act.rows; ++y)
    for (int x = 0; x < act.cols; ++x) {
      if (!act(y, x)) continue;
      if (x + 1 < act.cols && act(y, x + 1)) sum += diff2(y, x, y, x + 1), ++pairs;
      if (y + 1 < act.rows && act(y + 1, x)) sum += diff2(y, x, y + 1, x), ++pairs;
    }
  const double beta = sum > 0.0 ? 0.5 * pairs / sum : 0.0;
  Graph& g = *graph_;
  const int m = 2 * n;
  if (!g.flow || n > g.nodeRoom || m > g.edgeRoom) {
    g.nodeRoom = n + n / 2 + 64;
    g.edgeRoom = m + m / 2 + 128;
    g.flow = std::make_unique<FlowGraph>(g.nodeRoom, g.edgeRoom, graphError);
  } else {
    g.flow->reset();
  }
  FlowGraph& f = *g.flow;
  f.add_node(n);
  const double gamma = options_.smoothness;
  for (int i = 0; i < n; ++i) {
    const int y = node_[i] / act.cols, x = node_[i] % act.cols;
    const int bin = binOf(cellColour_(y, x).val);
    const double s = share_(y, x) / 255.0;
    const double toSurface = surfaceCost_[bin] + options_.outlierEvidence * s;
    double toOccluder = occluderCost_[bin] + options_.bias + options_.inlierEvidence * (1.0 - s);
    const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const int yy = y + dy[k], xx = x + dx[k];
      if (yy < 0 || xx < 0 || yy >= act.rows || xx >= act.cols) continue;
      const double w = gamma * std::exp(-beta * diff2(y, x, yy, xx));
      if (!act(yy, xx) && inside_(yy, xx)) toOccluder += w;  // a surface cell beyond the reach
      if (k == 0 && act(yy, xx)) f.add_edge(i, nodeOf_(yy, xx), capacity(w), capacity(w));
      if (k == 2 && act(yy, xx)) f.add_edge(i, nodeOf_(yy, xx), capacity(w), capacity(w));
    }
    // Source = occluder: a cell labelled surface pays toSurface, one labelled occluder pays
    // toOccluder; only the difference matters.
    const double d = toSurface - toOccluder;
    f.add_tweights(i, capacity(d), capacity(-d));
  }
  f.maxflow();
  labels_ = FrameBuffer::viewOf(buffers_[5], act.size());
  labels_.setTo(0);
  for (int i = 0; i < n; ++i)
    if (f.what_segment(i) == FlowGraph::SOURCE) {
      labels_(node_[i] / act.cols, node_[i] % act.cols) = 255;
      ++report.occluderCells;
    }
}

void OccluderMask::dropUnsupported() {
  // A piece of occluder colour without outliers in it (a patch of skin-coloured print) is not
  // in front of anything.
  components_ = FrameBuffer::viewOf(componentBuffer_, labels_.size());
  const int count = cv::connectedComponents(labels_, components_, 4, CV_32S);
  if (count <= 1) return;
  std::vector<int>& support = support_;
  support.assign(count, 0);
  const int minShare = static_cast<int>(std::ceil(options_.outlierShare * 255.0 - 1.0));
  for (int y = 0; y < labels_.rows; ++y)
    for (int x = 0; x < labels_.cols; ++x)
      if (labels_(y, x) && share_(y, x) >= minShare) ++support[components_(y, x)];
  for (int y = 0; y < labels_.rows; ++y)
    for (int x = 0; x < labels_.cols; ++x)
      if (labels_(y, x) && support[components_(y, x)] < 2) labels_(y, x) = 0;
}

Status OccluderMask::render(const FrameView& frame, OccluderReport& report) {
  const cv::Rect occupied = cv::boundingRect(labels_);
  if (occupied.empty()) {
    noOccluder();
    return Status::success();
  }
  framesWithout_ = 0;
  const int c = options_.cell;
  // One cell of margin, so that the bilinear up-sampling ramps down to the empty cells around.
  const cv::Rect around =
      cv::Rect(occupied.x - 1, occupied.y - 1, occupied.width + 2, occupied.height + 2) &
      cv::Rect(cv::Point(), labels_.size());
  const cv::Rect cellsPx(cellBox_.x + around.x * c, cellBox_.y + around.y * c, around.width * c,
                         around.height * c);
  // Room for the growth and the feather's ramp, sizes rounded up so that the feather's own
  // buffers rarely change size. cellsPx lies in the frame (whole cells only), so in box_.
  const int pad = options_.grow + 4;
  const cv::Rect box(cellsPx.x - pad, cellsPx.y - pad, (cellsPx.width + 2 * pad + 15) / 16 * 16,
                     (cellsPx.height + 2 * pad + 15) / 16 * 16);
  box_ = box & cv::Rect(0, 0, frame.width, frame.height);
  hard_ = FrameBuffer::viewOf(buffers_[6], box_.size());
  hard_.setTo(0);
  // Bilinear up-sampling cut at 1/2: a smooth outline instead of cell steps.
  cv::Mat1b up = hard_(cellsPx - box_.tl());
  cv::resize(labels_(around), up, cellsPx.size(), 0, 0, cv::INTER_LINEAR);
  cv::threshold(hard_, hard_, 127, 255, cv::THRESH_BINARY);
  if (options_.grow > 0) {
    morph(cv::MORPH_DILATE, hard_, hard_, options_.grow, cv::MORPH_ELLIPSE);
  }
  mask_ = FrameBuffer::viewOf(buffers_[4], box_.size());
  const Status st = feather_.apply(hard_, mask_);
  if (!st) return st;
  cv::threshold(mask_, hard_, 127, 255, cv::THRESH_BINARY);
  report.pixels = cv::countNonZero(hard_);
  return Status::success();
}

Status OccluderMask::update(const FrameView& frame, const std::vector<cv::Point2f>& positions,
                            const std::vector<cv::Vec3i>& triangles, const cv::Mat1b& outliers,
                            const cv::Rect& outlierBox, OccluderReport& report) {
  const auto start = std::chrono::steady_clock::now();
  report = OccluderReport();
  Status st = Status::success();
  try {
    if (!learnt_ || outlierBox.empty() || positions.empty() ||
        !buildGrid(frame, positions, triangles, outliers, outlierBox)) {
      noOccluder();
    } else if (!(st = cellColours(frame, report))) {
      noOccluder();
    } else {
      learnOccluder(report);
      if (!hasOccluder_) {
        noOccluder();
      } else {
        report.ran = true;
        cut(report);
        dropUnsupported();
        st = render(frame, report);
      }
    }
  } catch (const std::exception& e) {  // cv::Exception, bad_alloc, libmaxflow's errors
    noOccluder();
    st = Status::error(std::string("occluder mask: ") + e.what());
  }
  report.us = std::chrono::duration_cast<std::chrono::microseconds>(
                  std::chrono::steady_clock::now() - start)
                  .count();
  return st;
}

void OccluderMask::leaveUntouched(cv::Mat1b& coverage, const cv::Rect& coverageBox,
                                  const cv::Mat1b& mask, const cv::Rect& maskBox) {
  const cv::Rect common = coverageBox & maskBox;
  if (common.empty() || coverage.size() != coverageBox.size() || mask.size() != maskBox.size())
    return;
  for (int y = common.y; y < common.br().y; ++y) {
    uint8_t* cov = coverage.ptr<uint8_t>(y - coverageBox.y) + (common.x - coverageBox.x);
    const uint8_t* occ = mask.ptr<uint8_t>(y - maskBox.y) + (common.x - maskBox.x);
    for (int x = 0; x < common.width; ++x)
      cov[x] = static_cast<uint8_t>((cov[x] * (255 - occ[x]) + 127) / 255);
  }
}

void OccluderMask::apply(UvMap& map) const {
  leaveUntouched(map.coverage, map.box, mask_, box_);
}

}  // namespace retexture
