// SPDX-License-Identifier: GPL-3.0-or-later
// SpringMapper: normals, lattice, coarse then fine Gauss-Newton, rigid alignment and the map.
#include "mapping/spring_mapper.hpp"

#include <chrono>
#include <new>
#include <opencv2/imgproc.hpp>

namespace retexture {

namespace {
using Clock = std::chrono::steady_clock;
int64_t since(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - t).count();
}

std::vector<uint8_t> insideOf(const SpringLattice& l, const cv::Mat1b& mask) {
  std::vector<uint8_t> inside(l.u.size(), 0);
  for (size_t i = 0; i < inside.size(); ++i) {
    const cv::Point2f p = l.node(static_cast<int>(i));
    const int x = static_cast<int>(p.x), y = static_cast<int>(p.y);
    inside[i] = x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask(y, x) != 0;
  }
  return inside;
}
}  // namespace

Status SpringOptions::check() const {
  if (!(fineSpacing >= 2.0 && fineSpacing <= 64.0))
    return Status::error("spring fine spacing 2-64");
  if (!(coarseSpacing >= fineSpacing && coarseSpacing <= 256.0))
    return Status::error("spring coarse spacing must be between the fine spacing and 256");
  if (iterations < 0 || iterations > 100) return Status::error("spring iterations 0-100");
  if (!(outsideWeight >= 0.0 && outsideWeight <= 1.0))
    return Status::error("spring outside weight 0-1");
  return shape.check();
}

void SpringMapper::alignRigidly(std::vector<cv::Vec2d>& u, const std::vector<cv::Vec2d>& reference,
                                const std::vector<uint8_t>& select) {
  cv::Vec2d mu(0, 0), mr(0, 0);
  int n = 0;
  for (size_t i = 0; i < u.size(); ++i)
    if (select[i]) mu += u[i], mr += reference[i], ++n;
  if (n < 2) return;
  mu /= n, mr /= n;
  double sxx = 0, sxy = 0;  // 2-D Procrustes: the angle maximising sum r . R(a) p
  for (size_t i = 0; i < u.size(); ++i)
    if (select[i]) {
      const cv::Vec2d p = u[i] - mu, q = reference[i] - mr;
      sxx += p[0] * q[0] + p[1] * q[1];
      sxy += p[0] * q[1] - p[1] * q[0];
    }
  const double a = std::atan2(sxy, sxx), c = std::cos(a), s = std::sin(a);
  for (cv::Vec2d& v : u) {
    const cv::Vec2d p = v - mu;
    v = cv::Vec2d(c * p[0] - s * p[1], s * p[0] + c * p[1]) + mr;
  }
}

void SpringMapper::writeMap(const SpringLattice& lattice, cv::Point2d centre,
                            const PoissonOptions& placement, UvMap& map) {
  // The placement is affine: applied to the lattice's nodes as fill() interpolates them.
  lattice.fill(map.box, map.uv, PoissonMapper::replacement(PoissonOptions(), placement, centre));
  map.placementCentre = centre;
}

Status SpringMapper::compute(const cv::Mat1b& luma, const cv::Mat1b& mask, Mesh& mesh, UvMap& map,
                             SpringReport* report, int margin) {
  try {
    const cv::Rect bbox = cv::boundingRect(mask);
    if (bbox.empty()) return Status::error("spring mapping: the region is empty");
    margin = std::max(0, margin);
    const cv::Rect box = cv::Rect(bbox.x - margin, bbox.y - margin, bbox.width + 2 * margin,
                                  bbox.height + 2 * margin) &
                         cv::Rect(0, 0, mask.cols, mask.rows);
    SpringReport local;
    Clock::time_point t = Clock::now();
    normals_ = NormalField(options_.shape);
    if (Status st = normals_.compute(luma, mask, box); !st) return st;
    local.normalsUs = since(t);

    // Unplaced coordinates start as the pixel's offset from the region's box (as Poisson's).
    // The lattice covers the whole box: a region in several parts (a shirt split by its tie) is
    // one network, the gaps held by flat springs at the outside weight, so the parts continue
    // each other's coordinates and need no gauge of their own.
    const cv::Vec2d origin(box.x - bbox.x, box.y - bbox.y);
    lattice_.cover(box, options_.fineSpacing);
    for (cv::Vec2d& v : lattice_.u) v += origin;
    const std::vector<cv::Vec2d> start = lattice_.u;
    const std::vector<uint8_t> inside = insideOf(lattice_, mask);
    std::vector<cv::Point2f> screen(lattice_.u.size());
    std::vector<cv::Vec3d> n(screen.size());
    for (size_t i = 0; i < screen.size(); ++i) {
      screen[i] = lattice_.node(static_cast<int>(i));
      n[i] = cv::Vec3d(normals_.at(screen[i]));
    }
    network_.setLattice(lattice_.rows, lattice_.cols);
    network_.setRestLengths(screen, n, inside, options_.outsideWeight);
    local.nodes = network_.nodes();
    local.energyStart = network_.energy(lattice_.u, {});

    t = Clock::now();
    SpringLattice coarse;
    coarse.cover(box, options_.coarseSpacing);
    const Eigen::SparseMatrix<double> basis = lattice_.basisFrom(coarse);
    network_.solve(lattice_.u, {}, options_.iterations, &basis);
    local.coarseUs = since(t);
    t = Clock::now();
    local.energyEnd = network_.solve(lattice_.u, {}, options_.iterations);
    local.fineUs = since(t);
    alignRigidly(lattice_.u, start, inside);

    map.box = box;
    map.coverage = mask(box) != 0;
    const cv::Point2d centre((bbox.width - 1) * 0.5, (bbox.height - 1) * 0.5);
    writeMap(lattice_, centre, placement_, map);
    mesh.uvs.resize(mesh.positions.size());
    for (size_t n = 0; n < mesh.positions.size(); ++n) {
      const cv::Vec2d v = lattice_.at(mesh.positions[n]);
      mesh.uvs[n] = cv::Point2f(static_cast<float>(v[0]), static_cast<float>(v[1]));
    }
    UvMap none;
    none.placementCentre = centre;
    PoissonMapper::replace(PoissonOptions(), placement_, none, mesh.uvs);
    if (report) *report = local;
    return Status::success();
  } catch (const cv::Exception& e) {
    return Status::error(std::string("spring mapping: ") + e.what());
  } catch (const std::bad_alloc&) {
    return Status::error("spring mapping: out of memory");
  }
}

}  // namespace retexture
