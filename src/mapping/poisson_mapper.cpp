// SPDX-License-Identifier: GPL-3.0-or-later
// PoissonMapper: solves Guo et al. eq. 8-9 by conjugate gradients, places and extrapolates the map.
#include "mapping/poisson_mapper.hpp"

#include <algorithm>
#include <cmath>
#include <new>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "mapping/poisson_system.hpp"

namespace retexture {

namespace {

// Fills map.uv over map.box: region pixels from their displacement, outside pixels from the
// displacement of the nearest region pixel (so the map is smooth across the outline), then placed:
// (u, v) = t (scale R(angle) ((û, v̂) - c) + c + offset), c = the bbox centre in unplaced
// coordinates, t = the texel scale.
void writeMap(const PoissonSystem& system, const PoissonSystem::Rhs& x, const cv::Mat1b& mask,
              const PoissonOptions& options, int margin, UvMap& map) {
  const cv::Rect bbox = system.bbox();
  margin = std::max(0, margin);
  map.box = cv::Rect(bbox.x - margin, bbox.y - margin, bbox.width + 2 * margin,
                     bbox.height + 2 * margin) &
            cv::Rect(0, 0, mask.cols, mask.rows);
  map.coverage = mask(map.box) != 0;
  map.uv.create(map.box.size());

  // labels: for every box pixel, the label of its nearest region pixel; nearest: label -> that
  // pixel's bbox position (DIST_LABEL_PIXEL numbers the region pixels 1..count).
  cv::Mat1i labels;
  std::vector<cv::Point> nearest;
  const int count = cv::countNonZero(map.coverage);
  if (count < map.box.area()) {
    cv::Mat1f distance;
    cv::distanceTransform(map.coverage == 0, distance, labels, cv::DIST_L2, cv::DIST_MASK_5,
                          cv::DIST_LABEL_PIXEL);
    nearest.assign(static_cast<size_t>(count) + 1, cv::Point(-1, -1));
    for (int bi = 0; bi < bbox.height; ++bi) {  // region pixels all lie in the bbox
      const int i = bbox.y + bi - map.box.y;
      const uchar* in = map.coverage.ptr(i);
      const int* label = labels.ptr<int>(i);
      for (int j = 0; j < map.box.width; ++j)
        if (in[j] && label[j] <= count) nearest[label[j]] = {map.box.x + j - bbox.x, bi};
    }
  }

  const double rad = options.angleDeg * CV_PI / 180.0;
  const double t = options.texelScale;
  const double sc = t * options.scale * std::cos(rad), ss = t * options.scale * std::sin(rad);
  const double cx = (bbox.width - 1) * 0.5, cy = (bbox.height - 1) * 0.5;
  map.placementCentre = cv::Point2d(cx, cy);
  const double tx = t * (cx + options.offsetX), ty = t * (cy + options.offsetY);
  for (int i = 0; i < map.box.height; ++i) {
    const int bi = map.box.y + i - bbox.y;  // row in the bbox; v0 = bi
    const uchar* in = map.coverage.ptr(i);
    const int* label = labels.empty() ? nullptr : labels.ptr<int>(i);
    cv::Vec2f* out = map.uv.ptr<cv::Vec2f>(i);
    for (int j = 0; j < map.box.width; ++j) {
      const int bj = map.box.x + j - bbox.x;  // u0 = bj
      cv::Vec2d d;
      if (in[j]) {
        d = system.displacementAt(x, bi, bj);
      } else {
        const cv::Point q = label[j] <= count ? nearest[label[j]] : cv::Point(-1, -1);
        d = q.x >= 0 ? system.displacementAt(x, q.y, q.x) : cv::Vec2d(0.0, 0.0);
      }
      const double du = bj + d[0] - cx, dv = bi + d[1] - cy;
      out[j] = cv::Vec2f(static_cast<float>(sc * du - ss * dv + tx),
                         static_cast<float>(ss * du + sc * dv + ty));
    }
  }
}

// v clamped to [0, hi]; NaN (a lost node) goes to 0, so the lookup stays in the box.
float clampNan(float v, int hi) {
  return v >= 0.f ? std::min(v, static_cast<float>(hi)) : 0.f;
}

// Bilinear lookup of the map at a frame position, clamped to the box.
cv::Point2f sample(const UvMap& map, cv::Point2f p) {
  const float x = clampNan(p.x - map.box.x, map.box.width - 1);
  const float y = clampNan(p.y - map.box.y, map.box.height - 1);
  const int x0 = std::min(static_cast<int>(x), std::max(0, map.box.width - 2));
  const int y0 = std::min(static_cast<int>(y), std::max(0, map.box.height - 2));
  const int x1 = std::min(x0 + 1, map.box.width - 1), y1 = std::min(y0 + 1, map.box.height - 1);
  const float fx = x - x0, fy = y - y0;
  const cv::Vec2f top = map.uv(y0, x0) * (1.f - fx) + map.uv(y0, x1) * fx;
  const cv::Vec2f bottom = map.uv(y1, x0) * (1.f - fx) + map.uv(y1, x1) * fx;
  const cv::Vec2f v = top * (1.f - fy) + bottom * fy;
  return {v[0], v[1]};
}

// The placement as a 2x3 affine map of unplaced coordinates p: t (s R (p - c) + c + o).
cv::Matx33d placement(const PoissonOptions& o, cv::Point2d c) {
  const double rad = o.angleDeg * CV_PI / 180.0, k = o.texelScale * o.scale;
  const double a = k * std::cos(rad), b = k * std::sin(rad);
  const double t = o.texelScale;
  return cv::Matx33d(a, -b, t * (c.x + o.offsetX) - a * c.x + b * c.y,  //
                     b, a, t * (c.y + o.offsetY) - b * c.x - a * c.y,   //
                     0, 0, 1);
}

}  // namespace

bool PoissonMapper::samePlacement(const PoissonOptions& a, const PoissonOptions& b) {
  return a.scale == b.scale && a.angleDeg == b.angleDeg && a.offsetX == b.offsetX &&
         a.offsetY == b.offsetY && a.texelScale == b.texelScale;
}

cv::Matx23d PoissonMapper::replacement(const PoissonOptions& from, const PoissonOptions& to,
                                       cv::Point2d centre) {
  const cv::Matx33d m = placement(to, centre) * placement(from, centre).inv();
  return {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2)};
}

void PoissonMapper::replace(const PoissonOptions& from, const PoissonOptions& to, UvMap& map,
                            std::vector<cv::Point2f>& uvs) {
  const cv::Matx23d affine = replacement(from, to, map.placementCentre);
  if (!map.uv.empty()) cv::transform(map.uv, map.uv, affine);
  if (!uvs.empty()) {
    cv::Mat2f nodes(static_cast<int>(uvs.size()), 1, reinterpret_cast<cv::Vec2f*>(uvs.data()));
    cv::transform(nodes, nodes, affine);
  }
}

Status PoissonMapper::compute(const cv::Mat1b& luma, const cv::Mat1b& mask, Mesh& mesh, UvMap& map,
                              SolveReport* report, int margin) const {
  try {
    PoissonSystem system;
    Status s = system.build(luma, mask, mesh, options_);
    if (!s) return s;
    SolveReport local;
    local.unknowns = system.unknowns();
    PoissonSystem::Rhs x;
    if (local.unknowns > 0) {
      s = system.solve(options_, x, local);
      if (report) *report = local;
      if (!s) return s;
      system.centreAnchoredParts(x);
    }
    if (report) *report = local;
    writeMap(system, x, mask, options_, margin, map);
    mesh.uvs.resize(mesh.positions.size());
    for (size_t n = 0; n < mesh.positions.size(); ++n) mesh.uvs[n] = sample(map, mesh.positions[n]);
    return Status::success();
  } catch (const cv::Exception& e) {
    return Status::error(std::string("Poisson mapping: ") + e.what());
  } catch (const std::bad_alloc&) {
    return Status::error("Poisson mapping: out of memory");
  }
}

}  // namespace retexture
