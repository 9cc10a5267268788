// SPDX-License-Identifier: GPL-3.0-or-later
// BandGraph: pixel graph over the band, capacity updates by reparametrisation, canonical labels.
#include "visibility/band_graph.hpp"

#include <cstdlib>

#include <maxflow/graph.h>

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "visibility/color_model.hpp"

namespace retexture {
namespace {

using FlowGraph = maxflow::Graph<int, int, int>;  // instantiated in libmaxflow

// Direction d and d + 4 are opposite; d < 4 (right, down-left, down, down-right) own the edge.
constexpr int kDx[8] = {1, -1, 0, 1, -1, 1, 0, -1};
constexpr int kDy[8] = {0, 1, 1, 1, 0, -1, -1, -1};
constexpr bool kDiagonal[8] = {false, true, false, true, false, true, false, true};

[[noreturn]] void graphError(const char* message) {
  // libmaxflow would call exit(1); turn it into an exception that solve() reports as a Status.
  throw std::runtime_error(std::string("maxflow: ") + message);
}

int sign(int v) {
  return (v > 0) - (v < 0);
}

constexpr int kMaxReuses = 240;
// A band with at most this many cells (+ 2 %) outside the last graph counts as still.
constexpr int kStillCells = 4;

// n-link capacity of two colours from the tabulated contrast term.
struct SmoothTable {
  explicit SmoothTable(const CutCosts& c)
      : orthogonal(c.orthogonal.data()),
        diagonal(c.diagonal.data()),
        last(static_cast<int>(std::min(c.orthogonal.size(), c.diagonal.size())) - 1),
        scale(c.smoothIndexScale) {}
  int operator()(const cv::Vec3b& a, const cv::Vec3b& b, bool diag) const {
    const int d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
    const int k = std::min(static_cast<int>((d0 * d0 + d1 * d1 + d2 * d2) * scale), last);
    return (diag ? diagonal : orthogonal)[k];
  }
  const int* orthogonal;
  const int* diagonal;
  int last;
  float scale;
};

// A fixed cell next to a node that is not a node itself: its n-link folds into the t-link.
struct Fold {
  cv::Point cell;
  bool diagonal;
};

}  // namespace

struct BandGraph::State {
  std::unique_ptr<FlowGraph> graph;
  int nodeRoom = 0, edgeRoom = 0;  // what the graph was allocated for
  int reuses = 0;                  // calls since the last rebuild

  bool built = false;

  cv::Mat1i index;               // label coordinates: node, or -1 (cleared node by node)
  std::vector<cv::Point> pixel;  // per node, label coordinates
  std::vector<int> edgeBegin;    // by node: the edges it owns, edgeBegin[n] .. edgeBegin[n + 1]
  std::vector<Fold> folds;       // by node: foldBegin[n] .. foldBegin[n + 1]
  std::vector<int> foldBegin;
  cv::Size extent;  // of the label cells the nodes and folds use: what a reusing trimap must hold
  std::vector<cv::Vec2i> ends;    // per edge: owner (forward) node, other node
  std::vector<uint8_t> diagonal;  // per edge
  std::vector<int> edgeCap;       // per edge: capacity in the graph, both directions
  std::vector<int> nodeTr;        // per node: source minus sink capacity in the graph
  // Per call.
  const Trimap* trimap = nullptr;
  const cv::Mat3b* image = nullptr;
  const cv::Mat1w* probability = nullptr;  // optional, same geometry as image
  cv::Point imageOffset;                   // image pixel of label cell (0, 0)'s top-left
  bool direct = false;                     // scale 1 and the image covers every cell: no clamping
  std::vector<uint8_t> status, mark, reach, dirty;
  std::vector<uint8_t> foldLabel;  // per fold, as the t-links were last computed
  std::vector<cv::Vec3b> foldColour;
  std::vector<cv::Vec3b> colour;
  std::vector<int> data;  // per node: data capacity before the scale weight
  std::vector<int> flowShift, queue;

  size_t nodes() const { return pixel.size(); }
  FlowGraph::arc_id arc(int e, int from) const {
    return graph->get_first_arc() + 2 * e + (ends[e][0] == from ? 0 : 1);
  }
  bool inside(cv::Point p) const {
    return p.x >= 0 && p.y >= 0 && p.x < trimap->labels.cols && p.y < trimap->labels.rows;
  }
  // Whether this trimap's labels hold every cell of the graph: a smaller band box (the region
  // shrank) would leave slack nodes outside, read past the end of the labels.
  bool fits() const {
    return extent.width <= trimap->labels.cols && extent.height <= trimap->labels.rows;
  }

  void rebuildDomain(int margin);
  int outside() const;  // T_U cells that are not nodes of the last rebuild
  cv::Vec3b cellColour(cv::Point cell) const {
    if (direct) return image->ptr<cv::Vec3b>(imageOffset.y + cell.y)[imageOffset.x + cell.x];
    return clampedColour(cell);
  }
  cv::Vec3b clampedColour(cv::Point cell) const;
  int cellProbability(cv::Point cell) const;  // mean, in kProbabilitySteps; -1: none
  int cellData(int node, const CutCosts& costs) const {
    const int p = probability ? cellProbability(pixel[node]) : -1;
    return p >= 0 ? costs.probability[p] : costs.data[ColorModel::binOf(colour[node].val)];
  }
  // Status, colour and data of every node and fold.
  void classify(int hysteresis, bool reuse, const CutCosts& costs);
  int edgeCapacity(int e, const SmoothTable& smooth) const {
    const int i = ends[e][0], j = ends[e][1];
    // Between two fixed cells the edge cannot change the cut: leave it empty.
    if (status[i] != Trimap::kUnknown && status[j] != Trimap::kUnknown) return 0;
    return smooth(colour[i], colour[j], diagonal[e]);
  }
  int tlink(int node, const SmoothTable& smooth, const CutCosts& costs) const;
  void build(const CutCosts& costs);
  int update(const CutCosts& costs);  // returns the marked node count
  void label();
  // Calls f(e, m) for every edge e of node i, m its other end: i's own edges, then those of the
  // nodes before it (found through the index, which holds until the next rebuild).
  template <class F>
  void forEachEdge(int i, F&& f) const {
    for (int e = edgeBegin[i]; e < edgeBegin[i + 1]; ++e) f(e, ends[e][1]);
    const cv::Point p = pixel[i];
    for (int d = 4; d < 8; ++d) {
      const cv::Point q(p.x + kDx[d], p.y + kDy[d]);
      if (!inside(q) || index(q) < 0) continue;
      const int m = index(q);
      for (int e = edgeBegin[m]; e < edgeBegin[m + 1]; ++e) {
        if (ends[e][1] == i) {
          f(e, m);
          break;
        }
      }
    }
  }
};

void BandGraph::State::rebuildDomain(int margin) {
  built = false;
  const int cols = trimap->labels.cols, rows = trimap->labels.rows;
  if (index.rows < rows || index.cols < cols) {
    index.create(std::max(index.rows, rows), std::max(index.cols, cols));
    index.setTo(-1);
  } else {
    for (const cv::Point& p : pixel) index(p) = -1;
  }
  int* const idx = index.ptr<int>(0);
  const ptrdiff_t stride = static_cast<ptrdiff_t>(index.step1());
  const ptrdiff_t offset[8] = {1,  stride - 1, stride,  stride + 1,
                               -1, 1 - stride, -stride, -stride - 1};
  // Which of the 8 neighbours of cell p lie inside the labels.
  auto within = [&](cv::Point p, bool(&ok)[8]) {
    const bool l = p.x > 0, r = p.x + 1 < cols, u = p.y > 0, b = p.y + 1 < rows;
    ok[0] = r, ok[1] = b && l, ok[2] = b, ok[3] = b && r;
    ok[4] = l, ok[5] = u && r, ok[6] = u, ok[7] = u && l;
  };
  pixel.clear();
  for (const cv::Point& p : trimap->unknown) {  // T_U cells are inside and distinct
    idx[p.y * stride + p.x] = static_cast<int>(pixel.size());
    pixel.push_back(p);
  }
  // `margin` rings of slack: ring k is the node range added by pass k.
  for (size_t ring = 0, begin = 0; ring < static_cast<size_t>(margin); ++ring) {
    const size_t end = pixel.size();
    for (size_t n = begin; n < end; ++n) {
      const cv::Point p = pixel[n];  // a copy: push_back may reallocate
      int* const c = idx + p.y * stride + p.x;
      bool ok[8];
      within(p, ok);
      for (int d = 0; d < 8; ++d) {
        if (!ok[d] || c[offset[d]] >= 0) continue;
        c[offset[d]] = static_cast<int>(pixel.size());
        pixel.emplace_back(p.x + kDx[d], p.y + kDy[d]);
      }
    }
    begin = end;
  }
  const int n = static_cast<int>(pixel.size());
  ends.clear();
  diagonal.clear();
  folds.clear();
  foldBegin.resize(n + 1);
  edgeBegin.resize(n + 1);
  ends.reserve(4 * static_cast<size_t>(n));
  diagonal.reserve(4 * static_cast<size_t>(n));
  folds.reserve(2 * static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const cv::Point p = pixel[i];
    const int* const c = idx + p.y * stride + p.x;
    foldBegin[i] = static_cast<int>(folds.size());
    edgeBegin[i] = static_cast<int>(ends.size());
    auto visit = [&](int d) {
      const int m = c[offset[d]];
      if (m < 0) {
        folds.push_back({cv::Point(p.x + kDx[d], p.y + kDy[d]), kDiagonal[d]});
      } else if (d < 4) {
        ends.emplace_back(i, m);
        diagonal.push_back(kDiagonal[d]);
      }
    };
    if (p.x > 0 && p.y > 0 && p.x + 1 < cols && p.y + 1 < rows) {
#pragma GCC unroll 8
      for (int d = 0; d < 8; ++d) visit(d);  // most cells: no bounds to check
    } else {
      bool ok[8];
      within(p, ok);
      for (int d = 0; d < 8; ++d)
        if (ok[d]) visit(d);
    }
  }
  foldBegin[n] = static_cast<int>(folds.size());
  edgeBegin[n] = static_cast<int>(ends.size());
  extent = cv::Size();
  auto grow = [this](cv::Point p) {
    extent.width = std::max(extent.width, p.x + 1);
    extent.height = std::max(extent.height, p.y + 1);
  };
  for (const cv::Point& p : pixel) grow(p);
  for (const Fold& f : folds) grow(f.cell);
}

int BandGraph::State::outside() const {
  int count = 0;
  for (const cv::Point& p : trimap->unknown)
    count += p.x >= index.cols || p.y >= index.rows || index(p) < 0;
  return count;
}

namespace {

// Mean of an S x S block of a BGR image, all inside it.
template <int S>
cv::Vec3b blockMean(const cv::Mat3b& image, int x0, int y0) {
  int sum[3] = {0, 0, 0};
  for (int y = 0; y < S; ++y) {
    const uint8_t* row = image.ptr<uint8_t>(y0 + y) + 3 * x0;
    for (int k = 0; k < 3 * S; ++k) sum[k % 3] += row[k];
  }
  constexpr int kHalf = S * S / 2;
  return cv::Vec3b(static_cast<uint8_t>((sum[0] + kHalf) / (S * S)),
                   static_cast<uint8_t>((sum[1] + kHalf) / (S * S)),
                   static_cast<uint8_t>((sum[2] + kHalf) / (S * S)));
}

}  // namespace

cv::Vec3b BandGraph::State::clampedColour(cv::Point cell) const {
  const int s = trimap->scale;
  // Clamped: a cell outside the colour image is a fixed one and only its position matters.
  const int x0 = std::clamp(imageOffset.x + s * cell.x, 0, image->cols - 1);
  const int y0 = std::clamp(imageOffset.y + s * cell.y, 0, image->rows - 1);
  if (s == 1) return (*image)(y0, x0);
  const int x1 = std::min(x0 + s, image->cols), y1 = std::min(y0 + s, image->rows);
  if (x1 - x0 == s && y1 - y0 == s) {
    if (s == 4) return blockMean<4>(*image, x0, y0);
    if (s == 2) return blockMean<2>(*image, x0, y0);
  }
  int b = 0, g = 0, r = 0;

  for (int y = y0; y < y1; ++y) {
    const uint8_t* row = image->ptr<uint8_t>(y) + 3 * x0;
    for (int k = 0; k < 3 * (x1 - x0); k += 3) {
      b += row[k];
      g += row[k + 1];
      r += row[k + 2];
    }
  }
  const int count = (x1 - x0) * (y1 - y0), half = count / 2;
  return cv::Vec3b(static_cast<uint8_t>((b + half) / count),
                   static_cast<uint8_t>((g + half) / count),
                   static_cast<uint8_t>((r + half) / count));
}

int BandGraph::State::cellProbability(cv::Point cell) const {
  const cv::Mat1w& map = *probability;
  const int s = trimap->scale;
  const int x0 = std::clamp(imageOffset.x + s * cell.x, 0, map.cols - 1);
  const int y0 = std::clamp(imageOffset.y + s * cell.y, 0, map.rows - 1);
  const int x1 = std::min(x0 + s, map.cols), y1 = std::min(y0 + s, map.rows);
  int64_t sum = 0;
  for (int y = y0; y < y1; ++y) {
    const uint16_t* row = map[y];
    for (int x = x0; x < x1; ++x) {
      if (row[x] == CutCosts::kNoProbability) return -1;
      sum += row[x];
    }
  }
  const int64_t count = int64_t(x1 - x0) * (y1 - y0) * CutCosts::kProbabilityOne;
  return static_cast<int>((sum * CutCosts::kProbabilitySteps + count / 2) / count);
}

void BandGraph::State::classify(int hysteresis, bool reuse, const CutCosts& costs) {
  const size_t n = nodes();
  const cv::Mat1b& labels = trimap->labels;
  const int h = reuse ? hysteresis : 0;
  auto differs = [h](const cv::Vec3b& a, const cv::Vec3b& b) {
    return std::abs(a[0] - b[0]) > h || std::abs(a[1] - b[1]) > h || std::abs(a[2] - b[2]) > h;
  };
  status.resize(n);
  colour.resize(n);
  foldLabel.resize(folds.size());
  foldColour.resize(folds.size());
  data.resize(n);
  dirty.assign(n, reuse ? 0 : 1);
  // On reuse, remember which nodes changed: only their edges and t-links need new capacities.
  for (size_t i = 0; i < n; ++i) {
    const uint8_t l = labels(pixel[i]);
    const cv::Vec3b c = cellColour(pixel[i]);
    const bool relabelled = !reuse || l != status[i];
    if (relabelled) status[i] = l, dirty[i] = 1;
    if (!reuse || differs(c, colour[i])) colour[i] = c, dirty[i] = 1;
    if (l == Trimap::kUnknown) {  // only T_U nodes have a data term
      const int d = cellData(static_cast<int>(i), costs);
      if (relabelled || std::abs(d - data[i]) > h) data[i] = d, dirty[i] = 1;
    }
    for (int f = foldBegin[i]; f < foldBegin[i + 1]; ++f) {
      const uint8_t fl = labels(folds[f].cell);
      const cv::Vec3b fc = cellColour(folds[f].cell);
      if (!reuse || fl != foldLabel[f]) foldLabel[f] = fl, dirty[i] = 1;
      if (!reuse || differs(fc, foldColour[f])) foldColour[f] = fc, dirty[i] = 1;
    }
  }
}

int BandGraph::State::tlink(int node, const SmoothTable& smooth, const CutCosts& costs) const {
  switch (status[node]) {
    case Trimap::kUnknown: {
      int tr = trimap->scale * data[node];
      // n-links to fixed cells that are not nodes: to the source (T_F) or the sink (T_B).
      for (int f = foldBegin[node]; f < foldBegin[node + 1]; ++f) {
        const uint8_t l = foldLabel[f];
        if (l == Trimap::kUnknown) continue;  // cannot happen: T_U cells are nodes
        const int w = smooth(colour[node], foldColour[f], folds[f].diagonal);
        tr += l == Trimap::kForeground ? w : -w;
      }
      return tr;
    }
    case Trimap::kForeground:
      return costs.hard;
    default:
      return -costs.hard;
  }
}

void BandGraph::State::build(const CutCosts& costs) {
  const int n = static_cast<int>(nodes()), m = static_cast<int>(ends.size());
  // Room for a larger band: growing the graph in place reallocates and touches fresh pages,
  // which costs more than the cut itself.
  if (!graph || n > nodeRoom || m > edgeRoom) {
    nodeRoom = n + n / 2 + 64;
    edgeRoom = m + m / 2 + 256;
    graph.reset();
    graph = std::make_unique<FlowGraph>(nodeRoom, edgeRoom, graphError);
  } else {
    graph->reset();
  }

  graph->add_node(n);
  const SmoothTable smooth(costs);
  edgeCap.resize(m);
  for (int e = 0; e < m; ++e) {
    edgeCap[e] = edgeCapacity(e, smooth);
    graph->add_edge(ends[e][0], ends[e][1], edgeCap[e], edgeCap[e]);
  }
  nodeTr.resize(n);
  for (int i = 0; i < n; ++i) {
    nodeTr[i] = tlink(i, smooth, costs);
    graph->add_tweights(i, std::max(nodeTr[i], 0), std::max(-nodeTr[i], 0));
  }
  graph->maxflow(false);
  built = true;
}

int BandGraph::State::update(const CutCosts& costs) {
  FlowGraph& g = *graph;
  const int n = static_cast<int>(nodes()), m = static_cast<int>(ends.size());
  flowShift.assign(n, 0);
  mark.assign(n, 0);
  const SmoothTable smooth(costs);
  const FlowGraph::arc_id base = g.get_first_arc();
  for (int e = 0; e < m; ++e) {
    if (!dirty[ends[e][0]] && !dirty[ends[e][1]]) continue;
    const int cap = edgeCapacity(e, smooth);
    if (cap == edgeCap[e]) continue;
    const FlowGraph::arc_id forward = base + 2 * e, backward = forward + 1;
    const int rf = g.get_rcap(forward), rb = g.get_rcap(backward);
    const int flow = edgeCap[e] - rf;  // net flow owner -> other
    // Keep as much of the flow as the new capacity allows; the rest becomes excess at the owner
    // and deficit at the other end, which their t-links absorb (an energy constant).
    const int kept = std::clamp(flow, -cap, cap);
    const int nf = cap - kept, nb = cap + kept;
    g.set_rcap(forward, nf);
    g.set_rcap(backward, nb);
    const int i = ends[e][0], j = ends[e][1];
    flowShift[i] += flow - kept;
    flowShift[j] -= flow - kept;
    if ((rf == 0) != (nf == 0) || (rb == 0) != (nb == 0)) mark[i] = mark[j] = 1;
    edgeCap[e] = cap;
  }
  int marked = 0;
  for (int i = 0; i < n; ++i) {
    if (!dirty[i] && !mark[i] && flowShift[i] == 0) continue;
    const int tr = dirty[i] ? tlink(i, smooth, costs) : nodeTr[i];
    const int delta = tr - nodeTr[i] + flowShift[i];
    const int residual = g.get_trcap(i);
    nodeTr[i] = tr;
    if (delta != 0) g.set_trcap(i, residual + delta);
    // Only a change of sign (or of zero-ness) can invalidate the search trees (graph.h).
    if (mark[i] || sign(g.get_trcap(i)) != sign(residual)) {
      g.mark_node(i);
      ++marked;
    }
  }
  g.maxflow(true);
  return marked;
}

void BandGraph::State::label() {
  FlowGraph& g = *graph;
  const int n = static_cast<int>(nodes());
  reach.assign(n, 0);
  queue.clear();
  // The source tree is reachable; nodes in neither tree may be too, through residual arcs.
  for (int i = 0; i < n; ++i) {
    if (g.what_segment(i, FlowGraph::SINK) == FlowGraph::SOURCE) reach[i] = 1;
  }
  auto free = [&](int i) {
    return !reach[i] && g.what_segment(i, FlowGraph::SOURCE) == FlowGraph::SOURCE;
  };
  for (int i = 0; i < n; ++i) {
    if (!free(i)) continue;
    bool seeded = g.get_trcap(i) > 0;
    if (!seeded) {
      forEachEdge(
          i, [&](int e, int w) { seeded = seeded || (reach[w] && g.get_rcap(arc(e, w)) > 0); });
    }
    if (seeded) {
      reach[i] = 2;
      queue.push_back(i);
    }
  }
  for (size_t head = 0; head < queue.size(); ++head) {
    const int x = queue[head];
    forEachEdge(x, [&](int e, int y) {
      if (free(y) && g.get_rcap(arc(e, x)) > 0) {
        reach[y] = 2;
        queue.push_back(y);
      }
    });
  }
}

BandGraph::BandGraph() : state_(std::make_unique<State>()) {}
BandGraph::~BandGraph() = default;
BandGraph::BandGraph(BandGraph&&) noexcept = default;
BandGraph& BandGraph::operator=(BandGraph&&) noexcept = default;

void BandGraph::clear() {
  state_ = std::make_unique<State>();
}

Status BandGraph::solve(const Trimap& trimap, const cv::Mat3b& colour, cv::Point colourOrigin,
                        const CutCosts& costs, int margin, bool forceRebuild, cv::Mat1b& foreground,
                        BandSolveReport& report, const cv::Mat1w* probability) {
  const auto start = std::chrono::steady_clock::now();
  report = BandSolveReport();
  if (trimap.labels.empty() || trimap.unknownPixels != static_cast<int>(trimap.unknown.size()))
    return Status::error("graph cut: the trimap is empty or its cell list does not match");
  if (costs.empty()) return Status::error("graph cut: no costs (learn the colour model first)");
  if (colour.empty()) return Status::error("graph cut: no colour image");
  if (probability && (probability->size() != colour.size() ||
                      costs.probability.size() != size_t(CutCosts::kProbabilitySteps) + 1))
    return Status::error("graph cut: the probability map does not match the colour image");
  try {
    State& s = *state_;
    s.trimap = &trimap;
    s.image = &colour;
    s.probability = probability;
    s.imageOffset = trimap.box.tl() - colourOrigin;
    s.direct = trimap.scale == 1 && s.imageOffset.x >= 0 && s.imageOffset.y >= 0 &&
               s.imageOffset.x + trimap.labels.cols <= colour.cols &&
               s.imageOffset.y + trimap.labels.rows <= colour.rows;
    report.bandPixels = trimap.unknownPixels;
    cv::compare(trimap.labels, Trimap::kForeground, foreground, cv::CMP_EQ);
    if (trimap.unknownPixels > 0) {
      // libmaxflow's flow total only grows while the graph is reused; a periodic rebuild keeps it
      // (an int) far from overflow.
      const int moved = s.built ? s.outside() : 0;
      const bool reuse =
          s.built && !forceRebuild && s.reuses < kMaxReuses && moved == 0 && s.fits();
      s.reuses = reuse ? s.reuses + 1 : 0;
      if (!reuse) {
        // Slack only pays while the band holds (nearly) still; for a moving band, or a graph
        // rebuilt every call anyway, it would only add nodes.
        const bool still =
            !forceRebuild && (!s.built || moved <= kStillCells + trimap.unknownPixels / 50);
        s.rebuildDomain(still ? std::max(margin, 0) : 0);
      }
      s.classify(hysteresis_, reuse, costs);
      if (reuse) {
        report.marked = s.update(costs);
      } else {
        s.build(costs);
      }
      s.label();
      for (size_t i = 0; i < s.nodes(); ++i) {
        if (s.status[i] == Trimap::kUnknown && s.reach[i]) foreground(s.pixel[i]) = 255;
      }
      report.reused = reuse;
      report.nodes = static_cast<int>(s.nodes());
    }
    s.trimap = nullptr;
    s.image = nullptr;
    s.probability = nullptr;
    report.us = std::chrono::duration_cast<std::chrono::microseconds>(
                    std::chrono::steady_clock::now() - start)
                    .count();
    return Status::success();
  } catch (const std::exception& e) {  // cv::Exception, bad_alloc, libmaxflow's errors

    clear();
    return Status::error(std::string("graph cut: ") + e.what());
  }
}

}  // namespace retexture
