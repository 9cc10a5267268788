// SPDX-License-Identifier: GPL-3.0-or-later
// RealResult: summaries over the reference frames.
#include "real_result.hpp"

#include <algorithm>

namespace retexture::bench {

double RealResult::iouMin() const {
  double m = -1;
  for (const Ref& r : refs) m = m < 0 ? r.score.iou : std::min(m, r.score.iou);
  return m;
}

double RealResult::iouMean() const {
  if (refs.empty()) return -1;
  double s = 0;
  for (const Ref& r : refs) s += r.score.iou;
  return s / refs.size();
}

double RealResult::iouAt(int frame) const {
  for (const Ref& r : refs)
    if (r.frame == frame) return r.score.iou;
  return -1;
}

double RealResult::coverageMax() const {
  double m = -1;
  for (const Ref& r : refs) m = std::max(m, r.score.coverageRatio);
  return m;
}

double RealResult::occluderMax() const {
  double m = -1;
  for (const Ref& r : refs) m = std::max(m, r.score.occluderTextured);
  return m;
}

}  // namespace retexture::bench
