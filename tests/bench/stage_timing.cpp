// SPDX-License-Identifier: GPL-3.0-or-later
// StageTiming: one sample per tracked frame and stage.
#include "stage_timing.hpp"

#include <algorithm>
#include <numeric>

#include "table_number.hpp"

namespace retexture::bench {

const std::vector<std::string>& StageTiming::stages() {
  static const std::vector<std::string> names = {"pyramid",   "track",      "stabilize", "anchor",
                                                 "tracking",  "visibility", "warp",      "matte",
                                                 "composite", "total"};
  return names;
}

void StageTiming::add(const FrameStats& s) {
  if (s.state != EngineState::Tracking || s.event != FrameEvent::None) return;
  const StageTimes& u = s.us;
  const int64_t values[] = {
      u.pyramid,    u.track, u.stabilize, u.anchor,    u.pyramid + u.track + u.stabilize + u.anchor,
      u.visibility, u.warp,  u.matte,     u.composite, u.total};
  samples_.resize(stages().size());
  for (size_t i = 0; i < samples_.size(); ++i) samples_[i].push_back(values[i] / 1000.0);
}

StageTiming::Summary StageTiming::summary(const std::string& stage) const {
  Summary r;
  const auto it = std::find(stages().begin(), stages().end(), stage);
  if (it == stages().end() || samples_.empty()) return r;
  std::vector<double> v = samples_[it - stages().begin()];
  if (v.empty()) return r;
  std::sort(v.begin(), v.end());
  r.mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  r.p99 = v[static_cast<size_t>(0.99 * (v.size() - 1) + 0.5)];
  r.max = v.back();
  return r;
}

std::string StageTiming::cell(const std::string& stage) const {
  if (!frames()) return "-";
  const Summary s = summary(stage);
  return tableNumber(s.mean) + " / " + tableNumber(s.p99) + " / " + tableNumber(s.max, "%.1f");
}

}  // namespace retexture::bench
