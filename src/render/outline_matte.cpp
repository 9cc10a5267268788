// SPDX-License-Identifier: GPL-3.0-or-later
// OutlineMatte: outline edges from the triangles, a two-colour model and an edge offset per edge.
#include "render/outline_matte.hpp"

#include <algorithm>
#include <cmath>

#include "render/parallel_rows.hpp"
#include "render/pixel_row.hpp"

namespace retexture {

namespace {

constexpr int kNodeBits = 20;        // node indices packed three to a 64-bit key
constexpr float kSampleReach = 2.f;  // px beyond an edge's ends that its samples may come from
// levels^2: quantisation, so that flat sides do not divide by 0
constexpr float kVarianceFloor = 2.f;
constexpr float kChromaBlock = 1.f / 8;  // of the step^2: subsampled chroma's error at an edge
constexpr int kMinSamples = 6;           // per side
// Every other row and column of the colour samples and of the first offset estimate: means over
// a hundred pixels or more, which a quarter of them give as well at a quarter of the cost.
constexpr int kSampleStep = 2;
constexpr float kFineHalf = 2.5f;   // px either side of the first estimate, for the second
constexpr int kFineStep = 2;        // its rows and columns: the outline MAE stayed within 0.0003
constexpr float kTransition = 1.f;  // px either side of the located edge drawn from colour
// The pixels' noise about 0 and 1 drawn as 0 and 1, so that whole blocks of 16 take the
// compositor's fast paths; the ramp between is steepened to keep the edge where it is. At 0.05
// the outline MAE fell too (panel key 0.013 -> 0.003, cloth 0.008 -> 0.007); at 0.1 the cloth's
// rose to 0.013.
constexpr float kDeadAlpha = 0.05f;
constexpr float kAlphaGain = 1.f / (1.f - 2.f * kDeadAlpha);
constexpr int kSteps = 8;         // distance steps per px in the nearest-edge stamps (low byte)
constexpr int kBandRows = 16;     // rows drawn together
constexpr int kPixelWeight = 8;   // a matte pixel's cost in ParallelRows' simple pixels
constexpr int kMaxReach = 16;     // OutlineMatteOptions::check()'s bound
constexpr int kPrefetchRows = 4;  // rows ahead whose pixels a walk along an edge asks for

// Prefetches row y's pixels [x0, x1] (both ends: the span is a line or two) if y is in [0, y1].
void prefetchRow(const FrameView& frame, int y, int y1, int x0, int x1) {
  if (y > y1) return;
  const PixelRow row(frame, y);
  row.prefetch(x0), row.prefetch(x1);
}

bool finite(const cv::Point2f& p) {
  return std::isfinite(p.x) && std::isfinite(p.y);
}

// The finite positions' box as (x0, y0, x1, y1); x0 > x1 if there are none.
cv::Vec4f bounds(const std::vector<cv::Point2f>& positions) {
  cv::Vec4f b(1e9f, 1e9f, -1e9f, -1e9f);
  for (const cv::Point2f& p : positions)
    if (finite(p))
      b[0] = std::min(b[0], p.x), b[1] = std::min(b[1], p.y), b[2] = std::max(b[2], p.x),
      b[3] = std::max(b[3], p.y);
  return b;
}

// Running mean and variance of a side's colours.
struct Side {
  cv::Vec3f sum{0, 0, 0}, sq{0, 0, 0};
  int n = 0;
  void add(const cv::Vec3f& c) {
    for (int k = 0; k < 3; ++k) sum[k] += c[k], sq[k] += static_cast<float>(c[k]) * c[k];
    ++n;
  }
  cv::Vec3f mean() const { return sum / static_cast<float>(n); }
  float variance(int k) const {
    const float m = sum[k] / static_cast<float>(n);
    return std::max(sq[k] / static_cast<float>(n) - m * m, 0.f);
  }
};

}  // namespace

Status OutlineMatteOptions::check() const {
  if (reach < 1 || reach > kMaxReach) return Status::error("outline matte: reach must be 1-16 px");
  if (depth < 2 || depth > 16) return Status::error("outline matte: depth must be 2-16 px");
  if (!(minSeparation > 0.0) || !(fullSeparation > minSeparation))
    return Status::error("outline matte: need 0 < min separation < full separation");
  return Status::success();
}

cv::Rect OutlineMatte::box(const std::vector<cv::Point2f>& positions, cv::Size frameSize) const {
  const cv::Vec4f b = bounds(positions);
  if (b[0] > b[2]) return {};
  // Growing by the whole reach on every side cost 0.15-0.3 ms of warp and composite per 720p
  // frame (the margin's pixels are warped and composited like the region's); the last frame's
  // growth is mostly 2-3 px.
  const float reach = static_cast<float>(options_.reach + 2);
  cv::Vec4f g;
  for (int k = 0; k < 4; ++k) g[k] = grown_ ? std::min(growth_[k] + 1.f, reach) : reach;
  const float lo = -1.f, hiX = static_cast<float>(frameSize.width) + 1.f,
              hiY = static_cast<float>(frameSize.height) + 1.f;
  const cv::Point tl(cvFloor(std::max(b[0] - g[0], lo)), cvFloor(std::max(b[1] - g[1], lo)));
  const cv::Point br(cvCeil(std::min(b[2] + g[2], hiX)) + 1,
                     cvCeil(std::min(b[3] + g[3], hiY)) + 1);
  return cv::Rect(tl, br) & cv::Rect(cv::Point(), frameSize);
}

void OutlineMatte::findOutline(const std::vector<cv::Vec3i>& triangles) {
  // A side that one triangle alone has is on the outline; its third node says which side is in.
  // Without visibility edits the triangles stay the same from frame to frame: found once.
  if (triangles == triangles_) return;
  triangles_ = triangles;
  const uint64_t limit = uint64_t{1} << kNodeBits;
  keys_.clear();
  for (const cv::Vec3i& t : triangles)
    for (int s = 0; s < 3; ++s) {
      const int i = t[s], j = t[(s + 1) % 3], k = t[(s + 2) % 3];
      if (i < 0 || j < 0 || k < 0 || static_cast<uint64_t>(std::max({i, j, k})) >= limit) continue;
      const uint64_t lo = static_cast<uint64_t>(std::min(i, j)),
                     hi = static_cast<uint64_t>(std::max(i, j));
      keys_.push_back(lo << (2 * kNodeBits) | hi << kNodeBits | static_cast<uint64_t>(k));
    }
  std::sort(keys_.begin(), keys_.end());
  outline_.clear();
  for (size_t r = 0; r < keys_.size();) {
    size_t e = r + 1;
    while (e < keys_.size() && keys_[e] >> kNodeBits == keys_[r] >> kNodeBits) ++e;
    if (e - r == 1)
      outline_.emplace_back(static_cast<int>(keys_[r] >> (2 * kNodeBits)),
                            static_cast<int>((keys_[r] >> kNodeBits) & (limit - 1)),
                            static_cast<int>(keys_[r] & (limit - 1)));
    r = e;
  }
}

void OutlineMatte::collectEdges(const std::vector<cv::Point2f>& positions,
                                const std::vector<cv::Vec3i>& triangles) {
  findOutline(triangles);
  edges_.clear();
  const int n = static_cast<int>(positions.size());
  for (const cv::Vec3i& o : outline_) {
    const int i = o[0], j = o[1], k = o[2];
    if (i >= n || j >= n || k >= n || !finite(positions[i]) || !finite(positions[j]) ||
        !finite(positions[k]))
      continue;
    Edge edge;
    edge.i = i, edge.j = j;
    edge.a = positions[i];
    const cv::Point2f ab = positions[j] - positions[i];
    edge.length = std::sqrt(ab.dot(ab));
    if (!(edge.length > 0.5f)) continue;
    edge.t = ab / edge.length;
    edge.n = cv::Point2f(edge.t.y, -edge.t.x);
    if ((positions[k] - edge.a).dot(edge.n) > 0.f) edge.n = -edge.n;
    edge.inverseTx = std::abs(edge.t.x) < 1e-6f ? 0.f : 1.f / edge.t.x;
    edge.inverseNx = std::abs(edge.n.x) < 1e-6f ? 0.f : 1.f / edge.n.x;
    edges_.push_back(edge);
  }
}

bool OutlineMatte::span(const Edge& e, int y, const Slab& slab, int xLo, int xHi, int& x0,
                        int& x1) {
  // s and d are linear in x along a row: intersect the two intervals they allow.
  const float dy = static_cast<float>(y) - e.a.y;
  float lo = static_cast<float>(xLo), hi = static_cast<float>(xHi);
  auto clip = [&](float inverse, float at0, float from, float to) {
    if (inverse == 0.f) {  // constant along the row
      if (at0 < from || at0 > to) lo = 1.f, hi = 0.f;
      return;
    }
    float p = (from - at0) * inverse, q = (to - at0) * inverse;
    if (p > q) std::swap(p, q);
    lo = std::max(lo, p), hi = std::min(hi, q);
  };
  clip(e.inverseTx, dy * e.t.y - e.a.x * e.t.x, slab.s0, slab.s1);
  clip(e.inverseNx, dy * e.n.y - e.a.x * e.n.x, slab.d0, slab.d1);
  x0 = static_cast<int>(std::ceil(lo)), x1 = static_cast<int>(std::floor(hi));
  return x0 <= x1;
}

void OutlineMatte::rows(const Edge& e, const Slab& slab, int& y0, int& y1) {
  float lo = 1e9f, hi = -1e9f;
  for (const float s : {slab.s0, slab.s1})
    for (const float d : {slab.d0, slab.d1}) {
      const float y = e.a.y + s * e.t.y + d * e.n.y;
      lo = std::min(lo, y), hi = std::max(hi, y);
    }
  y0 = static_cast<int>(std::floor(lo)), y1 = static_cast<int>(std::ceil(hi));
}

bool OutlineMatte::learnModel(const FrameView& frame, const UvMap& map, Edge& e) const {
  const float near = static_cast<float>(options_.reach) + 1.f;
  const float far = near + static_cast<float>(options_.depth);
  Side in, out;
  for (const bool inside : {true, false}) {
    const Slab slab{-kSampleReach, e.length + kSampleReach, inside ? -far : near,
                    inside ? -near : far};
    int y0, y1;
    rows(e, slab, y0, y1);
    y0 = std::max(y0, 0), y1 = std::min(y1, frame.height - 1);
    for (int y = y0; y <= y1; y += kSampleStep) {
      int x0, x1;
      if (!span(e, y, slab, 0, frame.width - 1, x0, x1)) continue;
      prefetchRow(frame, y + kPrefetchRows * kSampleStep, y1, x0, x1);
      const PixelRow colour(frame, y);
      const int r = y - map.box.y;
      const bool rowInBox = r >= 0 && r < map.box.height;
      for (int x = x0 + (y / kSampleStep) % kSampleStep; x <= x1; x += kSampleStep) {
        // Only pixels the mesh has wholly in (out): a thin part's far side is not this edge's.
        const int c = x - map.box.x;
        const uint8_t cov = rowInBox && c >= 0 && c < map.box.width ? map.coverage(r, c) : 0;
        if (inside ? cov == 255 : cov == 0) (inside ? in : out).add(colour.at(x));
      }
    }
  }
  if (in.n < kMinSamples || out.n < kMinSamples) return false;
  // Fisher's discriminant with the sides' variances per channel: a 4:2:0 frame's blocky chroma or
  // a printed inside weighs its channels down, and separation^2 = delta . w.
  const cv::Vec3f f = in.mean(), b = out.mean();
  cv::Vec3f w;
  float j = 0.f;
  for (int k = 0; k < 3; ++k) {
    // Subsampled chroma is its block's mean at the edge: an error up to half the step, which
    // leaves the edge to the luma where the luma tells it.
    const float block = k > 0 && PixelRow::subsampledChroma(frame.format)
                            ? kChromaBlock * (f[k] - b[k]) * (f[k] - b[k])
                            : 0.f;
    w[k] = (f[k] - b[k]) / (in.variance(k) + out.variance(k) + kVarianceFloor + block);
    j += w[k] * (f[k] - b[k]);
  }
  const float separation = std::sqrt(j);
  if (!(separation >= options_.minSeparation)) return false;
  e.confidence =
      static_cast<float>(std::min(1.0, (separation - options_.minSeparation) /
                                           (options_.fullSeparation - options_.minSeparation)));
  e.background = b;
  e.w = w / j;
  return true;
}

double OutlineMatte::offsetFrom(const FrameView& frame, const Edge& e, float centre, float half,
                                int sampleStep) const {
  // Over a strip [centre - half, centre + half] across the edge, sum(alpha - step) is how far the
  // colour edge lies beyond the line at `centre` times the edge's length (a step moved by delta
  // adds delta per unit of length), whatever the pixels' noise, which averages out: alpha is not
  // clamped to [0, 1] here but kept within [-0.5, 1.5], so that a highlight does not outweigh a
  // row of pixels. step: a straight edge's coverage of a pixel, |n.x| + |n.y| wide along n.
  const Slab slab{0.f, e.length, centre - half, centre + half};
  int y0, y1;
  rows(e, slab, y0, y1);
  // The frame's pixels, not only the warped box's: the box may end short of the colour edge.
  y0 = std::max(y0, 0), y1 = std::min(y1, frame.height - 1);
  const float width = 1.f / (std::abs(e.n.x) + std::abs(e.n.y));
  double sum = 0.0;
  long n = 0;
  for (int y = y0; y <= y1; y += sampleStep) {
    int x0, x1;
    if (!span(e, y, slab, 0, frame.width - 1, x0, x1)) continue;
    prefetchRow(frame, y + kPrefetchRows * sampleStep, y1, x0, x1);
    const PixelRow colour(frame, y);
    const float dy = static_cast<float>(y) - e.a.y;
    // Columns staggered from row to row, so that the samples cover the strip evenly.
    const int first = x0 + (y / sampleStep) % sampleStep;
    for (int x = first; x <= x1; x += sampleStep) {
      const float d = (static_cast<float>(x) - e.a.x) * e.n.x + dy * e.n.y;
      const float step = std::min(std::max((centre - d) * width + 0.5f, 0.f), 1.f);
      const float alpha = std::min(std::max((colour.at(x) - e.background).dot(e.w), -0.5f), 1.5f);
      sum += alpha - step;
    }
    if (first <= x1) n += (x1 - first) / sampleStep + 1;
  }
  return n < kMinSamples ? 0.0 : sum * 2.0 * half / static_cast<double>(n);
}

void OutlineMatte::locate(const FrameView& frame, Edge& e) const {
  // Over the whole band first, then over a narrower strip about that line, which leaves out the
  // noise of the pixels far from the edge.
  const float reach = static_cast<float>(options_.reach), limit = reach - 1.f;
  auto clamp = [&](double o) {
    return static_cast<float>(std::min<double>(std::max<double>(o, -limit), limit));
  };
  const float coarse = clamp(offsetFrom(frame, e, 0.f, reach + 0.5f, kSampleStep));
  const float fine = clamp(coarse + offsetFrom(frame, e, coarse, kFineHalf, kFineStep));
  // Shrunk towards the mesh's outline as the colours separate less (the shape prior).
  e.offset = e.confidence * fine;
}

OutlineMatte::Slab OutlineMatte::drawSlab(const Edge& e) {
  // From the mesh's line to the moved one, and the transition beyond each: further in and out
  // the mesh's coverage is already 1 and 0.
  const float lo = std::min({0.f, e.offset0, e.offset1}),
              hi = std::max({0.f, e.offset0, e.offset1});
  return {-1.f, e.length + 1.f, lo - kTransition - 0.5f, hi + kTransition + 0.5f};
}

void OutlineMatte::drawRow(const FrameView& frame, const Edge& e, int y, UvMap& map,
                           uint16_t* nearest, int stamp) const {
  int x0, x1;
  if (!span(e, y, drawSlab(e), map.box.x, map.box.br().x - 1, x0, x1)) return;
  const int r = y - map.box.y, maxQ = kSteps * options_.reach;
  uint8_t* value = map.coverage[r];
  const int stamped = stamp << 8;
  // The outline moved by the offsets: 0 or 1 beyond kTransition of it, and within, where a pixel
  // is part region and part background, the pixel's own two-colour alpha, which places the edge
  // to a fraction of a pixel (the offset, a mean over the edge, to about a quarter).
  const float dy = static_cast<float>(y) - e.a.y, slope = (e.offset1 - e.offset0) / e.length;
  const PixelRow colour(frame, y);
  for (int x = x0; x <= x1; ++x) {
    const float px = static_cast<float>(x) - e.a.x;
    const float d = px * e.n.x + dy * e.n.y;
    const int q = std::min(static_cast<int>(std::abs(d) * kSteps + 0.5f), maxQ);
    const int bx = x - map.box.x;
    if (nearest[bx] >> 8 == stamp && q >= (nearest[bx] & 0xff)) continue;
    nearest[bx] = static_cast<uint16_t>(stamped | q);
    const float s = std::min(std::max(px * e.t.x + dy * e.t.y, 0.f), e.length);
    const float inside = e.offset0 + slope * s - d;  // px inside the moved outline
    if (std::abs(inside) > kTransition) {
      value[bx] = inside > 0.f ? 255 : 0;
      continue;
    }
    const float alpha = ((colour.at(x) - e.background).dot(e.w) - kDeadAlpha) * kAlphaGain;
    value[bx] = static_cast<uint8_t>(std::min(std::max(alpha, 0.f), 1.f) * 255.f + 0.5f);
  }
}

void OutlineMatte::drawRows(const FrameView& frame, int r0, int r1, UvMap& map,
                            DrawScratch& scratch) const {
  // A new stamp per band marks what the buffer holds from earlier bands as unset, so that it is
  // cleared only when it grows or the stamps wrap around.
  if (scratch.nearest.cols < map.box.width || scratch.nearest.rows < kBandRows)
    scratch.nearest.create(kBandRows, map.box.width), scratch.stamp = 255;
  if (++scratch.stamp > 255) scratch.nearest.setTo(0), scratch.stamp = 1;
  const int y0 = map.box.y + r0, y1 = map.box.y + r1 - 1;
  for (const Edge& e : edges_) {
    if (!e.drawn || e.y1 < y0 || e.y0 > y1) continue;
    for (int y = std::max(y0, e.y0); y <= std::min(y1, e.y1); ++y)
      drawRow(frame, e, y, map, scratch.nearest[y - y0], scratch.stamp);
  }
}

void OutlineMatte::joinOffsets(size_t nodes) {
  // Each node takes the mean of its outline edges' offsets, so that the moved outline stays one
  // line through it.
  nodes_.assign(nodes, OutlineNode());
  for (const Edge& e : edges_)
    for (const int i : {e.i, e.j}) {
      OutlineNode& o = nodes_[i];
      o.offset += e.offset, ++o.edges, o.normal += e.n, o.seen = o.seen || e.confidence > 0.f;
    }
  for (OutlineNode& o : nodes_)
    if (o.edges) o.offset /= static_cast<float>(o.edges);
  for (Edge& e : edges_) {
    e.offset0 = nodes_[e.i].offset, e.offset1 = nodes_[e.j].offset;
    e.drawn = e.confidence > 0.f || e.offset0 != 0.f || e.offset1 != 0.f;
    if (e.drawn) rows(e, drawSlab(e), e.y0, e.y1);
  }
}

void OutlineMatte::measureGrowth(const std::vector<cv::Point2f>& positions) {
  // How far each drawn edge's slab reaches beyond the nodes' box, per side.
  const cv::Vec4f b = bounds(positions);
  growth_ = cv::Vec4f(0.f, 0.f, 0.f, 0.f);
  grown_ = true;
  for (const Edge& e : edges_) {
    if (!e.drawn) continue;
    const Slab slab = drawSlab(e);
    for (const float s : {slab.s0, slab.s1})
      for (const float d : {slab.d0, slab.d1}) {
        const cv::Point2f p = e.a + s * e.t + d * e.n;
        growth_[0] = std::max(growth_[0], b[0] - p.x),
        growth_[1] = std::max(growth_[1], b[1] - p.y);
        growth_[2] = std::max(growth_[2], p.x - b[2]),
        growth_[3] = std::max(growth_[3], p.y - b[3]);
      }
  }
}

void OutlineMatte::pullNodes(std::vector<cv::Point2f>& positions, float rate) const {
  if (positions.size() != nodes_.size()) return;  // another mesh than the last refine()'s
  for (size_t i = 0; i < nodes_.size(); ++i) {
    const OutlineNode& o = nodes_[i];
    const float len = std::sqrt(o.normal.dot(o.normal));
    if (o.seen && len > 1e-3f) positions[i] += o.normal * (rate * o.offset / len);
  }
}

void OutlineMatte::refine(const FrameView& frame, const std::vector<cv::Point2f>& positions,
                          const std::vector<cv::Vec3i>& triangles, UvMap& map) {
  used_ = 0;
  nodes_.clear();
  if (map.empty() || !frame.valid() || map.coverage.size() != map.box.size()) return;
  collectEdges(positions, triangles);
  const int n = static_cast<int>(edges_.size());
  double length = 0.0;
  for (const Edge& e : edges_) length += e.length;
  // Per pixel these loops cost several times what ParallelRows' threshold is set for.
  const long samples =
      static_cast<long>(length * (2 * options_.depth + 2 * options_.reach + 1) * kPixelWeight);
  ParallelRows::forEach(n, ParallelRows::chunks(n, samples), [&](int k, int) {
    Edge& e = edges_[k];
    if (learnModel(frame, map, e)) locate(frame, e);
  });
  for (const Edge& e : edges_) used_ += e.confidence > 0.f;
  if (!used_) {
    growth_ = cv::Vec4f(0.f, 0.f, 0.f, 0.f), grown_ = true;  // nothing drawn beyond the mesh
    return;
  }
  joinOffsets(positions.size());
  measureGrowth(positions);
  // Bands of rows own their pixels, so that they can be drawn at once, the same on any thread.
  const int bands = (map.box.height + kBandRows - 1) / kBandRows;
  const long pixels = static_cast<long>(length * (2 * options_.reach + 1) * kPixelWeight);
  const int chunks = ParallelRows::chunks(bands, pixels);
  if (drawScratch_.size() < static_cast<size_t>(chunks)) drawScratch_.resize(chunks);
  ParallelRows::forEach(bands, chunks, [&](int b, int chunk) {
    drawRows(frame, b * kBandRows, std::min((b + 1) * kBandRows, map.box.height), map,
             drawScratch_[chunk]);
  });
}

}  // namespace retexture
