// SPDX-License-Identifier: GPL-3.0-or-later
// OccluderShapes: the tessellations (occluders carry no surface coordinates).
#include "generator/occluder_shapes.hpp"

#include <algorithm>
#include <cmath>

#include "generator/pose_math.hpp"

namespace retexture::synth {

void OccluderShapes::sphere(const cv::Vec3d& centre, double radius, double scale, int material,
                            SurfaceGrid& g) {
  const int cols = static_cast<int>(std::ceil(2 * kPi * radius * scale)) + 1;
  const int rows = static_cast<int>(std::ceil(kPi * radius * scale)) + 1;
  g.resize(rows, cols);
  g.material = material;
  for (int i = 0; i < rows; ++i) {
    const double lat = kPi * i / (rows - 1);
    for (int j = 0; j < cols; ++j) {
      const double lon = 2 * kPi * j / (cols - 1);
      const cv::Vec3d d(std::sin(lat) * std::cos(lon), std::cos(lat),
                        std::sin(lat) * std::sin(lon));
      g.pos[g.at(i, j)] = cv::Vec3f(centre + radius * d);
    }
  }
}

void OccluderShapes::tube(const cv::Vec3d& a, const cv::Vec3d& b, double ra, double rb,
                          double scale, int material, SurfaceGrid& g) {
  const cv::Vec3d axis = b - a;
  const double length = cv::norm(axis);
  const cv::Vec3d d = axis / std::max(length, 1e-9);
  // Any two unit vectors perpendicular to the axis.
  const cv::Vec3d helper = std::fabs(d[2]) < 0.9 ? cv::Vec3d(0, 0, 1) : cv::Vec3d(1, 0, 0);
  const cv::Vec3d e1 = cv::normalize(helper - helper.dot(d) * d);
  const cv::Vec3d e2 = d.cross(e1);
  const int cols = static_cast<int>(std::ceil(2 * kPi * std::max(ra, rb) * scale)) + 1;
  const int rows = static_cast<int>(std::ceil(length * scale)) + 1;
  g.resize(rows, cols);
  g.material = material;
  for (int i = 0; i < rows; ++i) {
    const double f = double(i) / std::max(1, rows - 1);
    const double r = ra + (rb - ra) * f;
    for (int j = 0; j < cols; ++j) {
      const double phi = 2 * kPi * j / (cols - 1);
      const cv::Vec3d p = a + f * axis + r * (std::cos(phi) * e1 + std::sin(phi) * e2);
      g.pos[g.at(i, j)] = cv::Vec3f(p);
    }
  }
}

void OccluderShapes::plane(const cv::Vec3d& origin, const cv::Vec3d& u, const cv::Vec3d& v,
                           double step, int material, SurfaceGrid& g) {
  const int rows = static_cast<int>(std::ceil(cv::norm(u) / step)) + 1;
  const int cols = static_cast<int>(std::ceil(cv::norm(v) / step)) + 1;
  g.resize(rows, cols);
  g.material = material;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
      g.pos[g.at(i, j)] =
          cv::Vec3f(origin + (double(i) / (rows - 1)) * u + (double(j) / (cols - 1)) * v);
}

}  // namespace retexture::synth
