// SPDX-License-Identifier: GPL-3.0-or-later
// UvAligner: sample pairs on the shared pixels, least squares twice (with outliers dropped).
#include "engine/uv_aligner.hpp"

#include <opencv2/core.hpp>
#include <vector>

namespace retexture {
namespace {

constexpr int kStep = 2;            // px between samples
constexpr double kOutlierPx = 3.0;  // texture px from the first fit
constexpr uint8_t kOpaque = 250;    // coverage that counts as seen

struct Pair {
  cv::Point2f own, earlier;
};

// Pixels of `own` (opaque) where `gate` is opaque, with `earlier`'s uv there.
void collect(const UvMap& earlier, const UvMap& gate, const UvMap& own, std::vector<Pair>& out) {
  out.clear();
  const cv::Rect common = earlier.box & gate.box & own.box;
  for (int y = common.y; y < common.br().y; y += kStep)
    for (int x = common.x; x < common.br().x; x += kStep) {
      if (own.coverage(y - own.box.y, x - own.box.x) < kOpaque ||
          gate.coverage(y - gate.box.y, x - gate.box.x) < kOpaque)
        continue;
      const cv::Vec2f o = own.uv(y - own.box.y, x - own.box.x);
      const cv::Vec2f e = earlier.uv(y - earlier.box.y, x - earlier.box.x);
      if (cv::Point2f(o) == cv::Point2f(o) && cv::Point2f(e) == cv::Point2f(e))  // not NaN
        out.push_back({cv::Point2f(o), cv::Point2f(e)});
    }
}

bool solve(const std::vector<Pair>& pairs, const cv::Matx23d* previous, cv::Matx23d& a) {
  cv::Mat1d lhs(0, 3), rhs(0, 2);
  for (const Pair& p : pairs) {
    if (previous) {
      const cv::Vec3d h(p.own.x, p.own.y, 1.0);
      const cv::Vec2d predicted = (*previous) * h;
      if (cv::norm(predicted - cv::Vec2d(p.earlier.x, p.earlier.y)) > kOutlierPx) continue;
    }
    lhs.push_back(cv::Mat1d(cv::Matx13d(p.own.x, p.own.y, 1.0)));
    rhs.push_back(cv::Mat1d(cv::Matx12d(p.earlier.x, p.earlier.y)));
  }
  if (lhs.rows < UvAligner::kMinSamples) return false;
  cv::Mat1d x;
  if (!cv::solve(lhs, rhs, x, cv::DECOMP_SVD)) return false;
  a = cv::Matx23d(x(0, 0), x(1, 0), x(2, 0), x(0, 1), x(1, 1), x(2, 1));
  return true;
}

}  // namespace

bool UvAligner::fit(const UvMap& earlier, const UvMap& earlierCut, const UvMap& own,
                    cv::Matx23d& transform) {
  transform = cv::Matx23d(1, 0, 0, 0, 1, 0);
  if (earlier.empty() || own.empty()) return false;
  std::vector<Pair> pairs;
  collect(earlier, earlier, own, pairs);
  if (static_cast<int>(pairs.size()) < kMinSamples && !earlierCut.empty())
    collect(earlier, earlierCut, own, pairs);
  cv::Matx23d first;
  if (!solve(pairs, nullptr, first)) return false;
  if (!solve(pairs, &first, transform)) transform = first;
  return true;
}

}  // namespace retexture
