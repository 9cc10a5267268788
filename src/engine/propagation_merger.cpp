// SPDX-License-Identifier: GPL-3.0-or-later
// PropagationMerger: per-pixel shares of the views in order, and the temporal ramps.
#include "engine/propagation_merger.hpp"

#include <algorithm>

namespace retexture {
namespace {

// Coverage of a view at a frame pixel: its cut if it has one, else what its key frame saw.
float shown(const PropagationView& v, int x, int y) {
  const MeshFrame& s = *v.state;
  if (!s.coverage.empty()) {
    if (!s.coverageBox.contains(cv::Point(x, y))) return 0.f;
    return s.coverage(y - s.coverageBox.y, x - s.coverageBox.x);
  }
  if (!v.seen->box.contains(cv::Point(x, y))) return 0.f;
  return v.seen->coverage(y - v.seen->box.y, x - v.seen->box.x);
}

}  // namespace

void PropagationMerger::merge(const std::vector<PropagationView>& views, cv::Size frameSize,
                              UvMap& out) {
  out = UvMap();
  cv::Rect box;
  for (const PropagationView& v : views) box |= v.seen->box;
  box &= cv::Rect(cv::Point(), frameSize);
  if (box.empty()) return;
  out.box = box;
  out.uv.create(box.size());
  out.coverage.create(box.size());
  for (int y = box.y; y < box.br().y; ++y)
    for (int x = box.x; x < box.br().x; ++x) {
      float remaining = 1.f, cover = 0.f;
      cv::Vec2f uv(0.f, 0.f);
      int fallback = -1;
      for (size_t p = 0; p < views.size(); ++p) {
        const UvMap& m = *views[p].seen;
        if (!m.box.contains(cv::Point(x, y))) continue;
        const float c = shown(views[p], x, y);
        cover = std::max(cover, c);
        if (fallback < 0 && c > 0.f) fallback = static_cast<int>(p);
        const float take = remaining * static_cast<float>(views[p].weight) *
                           m.coverage(y - m.box.y, x - m.box.x) / 255.f;
        uv += take * m.uv(y - m.box.y, x - m.box.x);
        remaining -= take;
      }
      if (remaining > 1e-4f) {
        // The union of the boxes holds pixels that no view reaches: nothing to show there.
        for (size_t p = 0; fallback < 0 && p < views.size(); ++p)
          if (views[p].seen->box.contains(cv::Point(x, y))) fallback = static_cast<int>(p);
        if (fallback >= 0) {
          const UvMap& m = *views[fallback].seen;
          uv += remaining * m.uv(y - m.box.y, x - m.box.x);
        }
      }
      out.uv(y - box.y, x - box.x) = uv;
      out.coverage(y - box.y, x - box.x) = static_cast<uint8_t>(cover + 0.5f);
    }
}

std::vector<double> PropagationMerger::temporalWeights(const std::vector<MeshFrame>& states,
                                                       int seamFrames) {
  const size_t n = states.size();
  std::vector<double> w(n, 0.0);
  for (size_t begin = 0; begin < n;) {
    if (!states[begin].tracked) {
      ++begin;
      continue;
    }
    size_t end = begin;
    while (end < n && states[end].tracked) ++end;
    for (size_t t = begin; t < end; ++t) {
      // Frames to the run's ends; a clip boundary is no meeting with another propagation.
      const size_t toStart = begin == 0 ? n : t - begin;
      const size_t toEnd = end == n ? n : end - 1 - t;
      const double d = static_cast<double>(std::min(toStart, toEnd));
      w[t] = seamFrames <= 0 ? 1.0 : std::min(1.0, (d + 1.0) / (seamFrames + 1.0));
    }
    begin = end;
  }
  return w;
}

}  // namespace retexture
