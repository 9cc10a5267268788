// SPDX-License-Identifier: GPL-3.0-or-later
// SeamCut: overlap cells as graph nodes, the steps a seam would leave as their links.
#include "render/seam_cut.hpp"

#include <maxflow/graph.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace retexture {
namespace {

using FlowGraph = maxflow::Graph<int, int, int>;  // instantiated in libmaxflow

[[noreturn]] void graphError(const char* message) {
  // libmaxflow would call exit(1); cut() turns this into a Status.
  throw std::runtime_error(std::string("maxflow: ") + message);
}

// Capacities are squared RGB steps / 4 (at most 48769): a 64 x 64 patch's n-links sum to less
// than 2^31, so the flow cannot overflow.
constexpr int kCostShift = 2;
// Every n-link costs at least this: of two seams as good, the shorter one.
constexpr int kSeamLength = 1;

constexpr int kDx[4] = {1, -1, 0, 0};
constexpr int kDy[4] = {0, 0, 1, -1};

// The step a seam between a and b leaves in the texture, as an n-link capacity.
int stepCost(const cv::Vec3b& a, const cv::Vec3b& b) {
  const int d0 = a[0] - b[0], d1 = a[1] - b[1], d2 = a[2] - b[2];
  return ((d0 * d0 + d1 * d1 + d2 * d2) >> kCostShift) + kSeamLength;
}

}  // namespace

struct SeamCut::State {
  std::unique_ptr<FlowGraph> graph;
  int nodeRoom = 0, edgeRoom = 0;
  cv::Mat1i node;  // patch-sized: node index, or -1 for an empty cell
  std::vector<cv::Point> cell;

  void prepare(int nodes, int edges) {
    if (!graph || nodes > nodeRoom || edges > edgeRoom) {
      nodeRoom = nodes;
      edgeRoom = edges;
      graph = std::make_unique<FlowGraph>(nodeRoom, edgeRoom, graphError);
    } else {
      graph->reset();
    }
    graph->add_node(nodes);
  }
  // n-links of node i and t-links for its neighbours that are not nodes.
  void link(int i, const cv::Mat3b& old, const cv::Mat1b& state, const cv::Mat3b& patch);
};

void SeamCut::State::link(int i, const cv::Mat3b& old, const cv::Mat1b& state,
                          const cv::Mat3b& patch) {
  FlowGraph& g = *graph;
  const cv::Point p = cell[i];
  const cv::Vec3b oldP = old(p.y + 1, p.x + 1), newP = patch(p);
  int toNew = 0, toOld = 0;  // paid if i stays old / takes the patch
  for (int d = 0; d < 4; ++d) {
    const cv::Point q(p.x + kDx[d], p.y + kDy[d]);
    const uint8_t at = state(q.y + 1, q.x + 1);
    const bool inPatch = q.x >= 0 && q.y >= 0 && q.x < patch.cols && q.y < patch.rows;
    if (inPatch && at == kFilled) {
      if (d != 0 && d != 2) continue;  // each edge once
      // Source = patch: cutting i -> j means i new, j old.
      const cv::Vec3b oldQ = old(q.y + 1, q.x + 1), newQ = patch(q);
      g.add_edge(i, node(q), stepCost(newP, oldQ), stepCost(oldP, newQ));
    } else if (inPatch) {
      toNew += stepCost(oldP, patch(q));  // an empty cell takes the patch
    } else if (at == kFilled) {
      toOld += stepCost(newP, old(q.y + 1, q.x + 1));  // texture beyond the patch stays
    }
  }
  if (toNew || toOld) g.add_tweights(i, toNew, toOld);
}

SeamCut::SeamCut() : state_(std::make_unique<State>()) {}
SeamCut::~SeamCut() = default;

Status SeamCut::cut(const cv::Mat3b& old, const cv::Mat1b& state, const cv::Mat3b& patch,
                    cv::Mat1b& take) {
  const cv::Size ring(patch.cols + 2, patch.rows + 2);
  if (patch.empty() || old.size() != ring || state.size() != ring)
    return Status::error("seam cut: the canvas window must be the patch plus a 1 px ring",
                         StatusCode::Internal);
  State& s = *state_;
  s.node.create(patch.size());
  s.cell.clear();
  for (int y = 0; y < patch.rows; ++y) {
    for (int x = 0; x < patch.cols; ++x) {
      const bool filled = state(y + 1, x + 1) == kFilled;
      s.node(y, x) = filled ? static_cast<int>(s.cell.size()) : -1;
      if (filled) s.cell.emplace_back(x, y);
    }
  }
  take.create(patch.size());
  take.setTo(255);
  const int n = static_cast<int>(s.cell.size());
  if (n == 0) return Status::success();
  try {
    s.prepare(n, 2 * n);
    for (int i = 0; i < n; ++i) s.link(i, old, state, patch);
    FlowGraph& g = *s.graph;
    g.maxflow();
    for (int i = 0; i < n; ++i)
      if (g.what_segment(i) != FlowGraph::SOURCE) take(s.cell[i]) = 0;
  } catch (const std::exception& e) {
    s.graph.reset();
    return Status::error(std::string("seam cut failed: ") + e.what(), StatusCode::Internal);
  }
  return Status::success();
}

}  // namespace retexture
