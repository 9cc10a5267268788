// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests of the spring mapping (Fang & Hart sec. III): lattice, network, mapper and options.
#include <gtest/gtest.h>

#include <cstdio>

#include "moving_square.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/frame_hold.hpp"
#include "grid_mesh.hpp"
#include "mapping/spring_frame_solver.hpp"
#include "mapping/spring_lattice.hpp"
#include "mapping/spring_mapper.hpp"
#include "mapping/spring_network.hpp"
#include "retexture/engine.hpp"
#include "retexture/engine_config.hpp"

namespace retexture {
namespace {

// A vertical Lambertian cylinder of radius r centred in the frame, rows [top, bottom), lit from
// the viewer: its region is a rectangle whose left and right sides are occluding contours (and
// with top = 0, bottom = height, the only outline the light fit sees).
struct Cylinder {
  cv::Mat1b luma, mask;
  double cx, r;
};

Cylinder cylinder(cv::Size size, double r, int top, int bottom) {
  Cylinder c{cv::Mat1b(size, uchar(30)), cv::Mat1b(size, uchar(0)), (size.width - 1) / 2.0, r};
  for (int y = top; y < bottom; ++y)
    for (int x = 0; x < size.width; ++x) {
      const double dx = (x - c.cx) / r;
      if (std::abs(dx) >= 1.0) continue;
      c.mask(y, x) = 255;
      c.luma(y, x) = cv::saturate_cast<uchar>(220 * (0.3 + 0.7 * std::sqrt(1.0 - dx * dx)));
    }
  return c;
}

// du/dx of the map at a frame point (central difference over +-2 px).
double dudx(const UvMap& map, int x, int y) {
  const cv::Vec2f a = map.uv(y - map.box.y, x - 2 - map.box.x);
  const cv::Vec2f b = map.uv(y - map.box.y, x + 2 - map.box.x);
  return cv::norm(b - a) / 4.0;
}

double dvdy(const UvMap& map, int x, int y) {
  const cv::Vec2f a = map.uv(y - 2 - map.box.y, x - map.box.x);
  const cv::Vec2f b = map.uv(y + 2 - map.box.y, x - map.box.x);
  return cv::norm(b - a) / 4.0;
}

SpringOptions frontalLight() {
  SpringOptions o;
  o.shape.light = {0, 0, 1};
  return o;
}

TEST(SpringLattice, BilinearFromTheNodesAndExactCoarseBasis) {
  SpringLattice l;
  l.cover(cv::Rect(10, 20, 100, 61), 6.0);
  EXPECT_EQ(l.cols, 18);  // ceil(99 / 6) + 1
  EXPECT_EQ(l.rows, 11);
  EXPECT_GE((l.cols - 1) * 6.0, 99.0);
  for (cv::Vec2d& v : l.u) v = cv::Vec2d(2 * v[0] + 3, v[1] - 0.5 * v[0]);  // affine
  const cv::Vec2d at = l.at(cv::Point2f(47.3f, 51.9f));
  EXPECT_NEAR(at[0], 2 * 37.3 + 3, 1e-4);
  EXPECT_NEAR(at[1], 31.9 - 0.5 * 37.3, 1e-4);
  cv::Mat2f uv;
  l.fill(cv::Rect(40, 50, 5, 5), uv);
  EXPECT_NEAR(uv(1, 2)[0], 2 * 32 + 3, 1e-4);
  // The placement applied to the nodes is the placement of the filled pixels (over the box's
  // edges too, where the lattice is clamped).
  const cv::Matx23d place(0.8, -0.6, 5.0, 0.6, 0.8, -2.0);
  const cv::Rect all(5, 15, 115, 75);
  cv::Mat2f plain, placed, expected;
  l.fill(all, plain);
  l.fill(all, placed, place);
  cv::transform(plain, expected, place);
  EXPECT_LE(cv::norm(placed, expected, cv::NORM_INF), 1e-3);
  EXPECT_NEAR(placed(0, 0)[0], 0.8 * plain(0, 0)[0] - 0.6 * plain(0, 0)[1] + 5.0, 1e-3);
  // The coarse lattice's interpolation reproduces affine fields exactly on the fine nodes.
  SpringLattice coarse;
  coarse.cover(l.box, 32.0);
  for (size_t i = 0; i < coarse.u.size(); ++i) {
    const cv::Point2f p = coarse.node(static_cast<int>(i)) - cv::Point2f(10, 20);
    coarse.u[i] = cv::Vec2d(2 * p.x + 3, p.y - 0.5 * p.x);
  }
  const Eigen::SparseMatrix<double> b = l.basisFrom(coarse);
  Eigen::VectorXd p(2 * coarse.u.size());
  for (size_t i = 0; i < coarse.u.size(); ++i)
    p[2 * i] = coarse.u[i][0], p[2 * i + 1] = coarse.u[i][1];
  const Eigen::VectorXd f = b * p;
  for (size_t i = 0; i < l.u.size(); ++i) {
    ASSERT_NEAR(f[2 * i], l.u[i][0], 1e-6);
    ASSERT_NEAR(f[2 * i + 1], l.u[i][1], 1e-6);
  }
}

// A 6 px lattice over `box` of a surface facing the viewer.
void flatNetwork(cv::Rect box, SpringLattice& l, SpringNetwork& net) {
  l.cover(box, 6.0);
  std::vector<cv::Point2f> screen(l.u.size());
  for (size_t i = 0; i < screen.size(); ++i) screen[i] = l.node(static_cast<int>(i));
  net.setLattice(l.rows, l.cols);
  net.setRestLengths(screen, std::vector<cv::Vec3d>(screen.size(), cv::Vec3d(0, 0, 1)),
                     std::vector<uint8_t>(screen.size(), 1), 0.05);
}

// Frontal normals: every rest length is the screen length, so any start relaxes to a rigid copy
// of the lattice (energy 0, neighbours one spacing apart).
TEST(SpringNetwork, FlatSurfaceRelaxesToTheScreenLattice) {
  SpringLattice l;
  SpringNetwork net;
  flatNetwork(cv::Rect(0, 0, 61, 49), l, net);
  cv::RNG rng(3);
  for (cv::Vec2d& v : l.u) v += cv::Vec2d(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0));
  const double start = net.energy(l.u, {});
  const double end = net.solve(l.u, {}, 10);
  EXPECT_GT(start, 10.0);
  EXPECT_LT(end, 1e-3 * start);
  EXPECT_NEAR(cv::norm(l.u[l.index(3, 4)] - l.u[l.index(3, 5)]), 6.0, 0.02);
  EXPECT_NEAR(cv::norm(l.u[l.index(3, 4)] - l.u[l.index(4, 4)]), 6.0, 0.02);
}

// The feature constraint (alpha = 50) holds a point of the texture where it is told, against the
// springs, and moves the texture rigidly with it rather than pinching it.
TEST(SpringNetwork, FeatureAnchorsHoldTheirPoints) {
  SpringLattice l;
  SpringNetwork net;
  flatNetwork(cv::Rect(0, 0, 61, 61), l, net);
  std::vector<SpringAnchor> anchors;
  for (cv::Point2f f : {cv::Point2f(15.f, 17.f), cv::Point2f(44.f, 40.f)}) {
    SpringAnchor a;
    l.weights(f, a.node, a.w);
    a.target = cv::Vec2d(f.x + 2.5, f.y - 1.5);  // the texture moved by (2.5, -1.5)
    a.weight = 50.0;
    anchors.push_back(a);
  }
  net.solve(l.u, anchors, 8);
  for (const SpringAnchor& a : anchors) {
    cv::Vec2d v(0, 0);
    for (int k = 0; k < 4; ++k) v += a.w[k] * l.u[a.node[k]];
    EXPECT_LT(cv::norm(v - a.target), 0.05);
  }
  // Everywhere else the texture followed rigidly.
  const cv::Vec2d far = l.u[l.index(10, 0)] - cv::Vec2d(0, 60);
  EXPECT_NEAR(far[0], 2.5, 0.1);
  EXPECT_NEAR(far[1], -1.5, 0.1);
}

// The texture foreshortens towards the cylinder's limbs: du/dx = 1 / cos(phi) = r / sqrt(r^2 -
// x^2) (1.155 at 0.5 r, 1.667 at 0.8 r), dv/dy = 1 along the axis; Poisson's map stays near 1.
TEST(SpringMapper, CylinderForeshortensTowardsItsLimbs) {
  const Cylinder c = cylinder({320, 240}, 110, 0, 240);
  Mesh mesh = gridMesh(cv::boundingRect(c.mask), 16);
  UvMap map;
  SpringReport report;
  SpringMapper mapper(frontalLight(), PoissonOptions());
  ASSERT_TRUE(mapper.compute(c.luma, c.mask, mesh, map, &report, 8));
  EXPECT_LT(report.energyEnd, 0.05 * report.energyStart);
  const int y = 120;
  for (double k : {0.0, 0.5, 0.8}) {
    const double want = 1.0 / std::sqrt(1.0 - k * k);
    for (double side : {-1.0, 1.0}) {
      const int x = static_cast<int>(std::lround(c.cx + side * k * c.r));
      EXPECT_NEAR(dudx(map, x, y), want, 0.1 * want) << k << " " << side;
      EXPECT_NEAR(dvdy(map, x, y), 1.0, 0.06) << k << " " << side;
    }
  }
  // Poisson does not see the limbs: its stretch at 0.8 r is far below 1.667.
  UvMap poisson;
  Mesh m2 = gridMesh(cv::boundingRect(c.mask), 16);
  ASSERT_TRUE(PoissonMapper(PoissonOptions()).compute(c.luma, c.mask, m2, poisson, nullptr, 8));
  EXPECT_LT(dudx(poisson, static_cast<int>(c.cx + 0.8 * c.r), y), 1.3);
  // The nodes' uvs are the map's at their positions.
  for (size_t n = 0; n < mesh.positions.size(); n += 7) {
    const cv::Point p(cvRound(mesh.positions[n].x), cvRound(mesh.positions[n].y));
    if (!map.box.contains(p)) continue;
    const cv::Vec2f m = map.uv(p.y - map.box.y, p.x - map.box.x);
    EXPECT_NEAR(mesh.uvs[n].x, m[0], 0.05);
    EXPECT_NEAR(mesh.uvs[n].y, m[1], 0.05);
  }
}

TEST(SpringMapper, PlacementScalesAndKeepsTheOrientation) {
  const Cylinder c = cylinder({320, 240}, 110, 30, 210);
  Mesh mesh = gridMesh(cv::boundingRect(c.mask), 16);
  PoissonOptions placed;
  placed.scale = 2.0;
  UvMap one, two;
  SpringMapper(frontalLight(), PoissonOptions()).compute(c.luma, c.mask, mesh, one, nullptr, 8);
  SpringMapper(frontalLight(), placed).compute(c.luma, c.mask, mesh, two, nullptr, 8);
  const int x = static_cast<int>(c.cx), y = 120;
  EXPECT_NEAR(dudx(two, x, y), 2.0 * dudx(one, x, y), 0.02);
  // Unrotated: u grows along x, v along y.
  const cv::Vec2f a = one.uv(y - one.box.y, x - one.box.x);
  const cv::Vec2f b = one.uv(y - one.box.y, x + 20 - one.box.x);
  const cv::Vec2f d = one.uv(y + 20 - one.box.y, x - one.box.x);
  EXPECT_GT(b[0] - a[0], 19.0);
  EXPECT_NEAR(b[1] - a[1], 0.0, 0.5);
  EXPECT_GT(d[1] - a[1], 19.0);
}

TEST(SpringMapper, EmptyRegionIsAnError) {
  cv::Mat1b luma(50, 50, uchar(100)), mask(50, 50, uchar(0));
  Mesh mesh;
  UvMap map;
  EXPECT_FALSE(SpringMapper(SpringOptions(), PoissonOptions()).compute(luma, mask, mesh, map));
}

TEST(SpringOptions, Check) {
  EXPECT_TRUE(SpringOptions().check());
  SpringOptions o;
  o.fineSpacing = 1;
  EXPECT_FALSE(o.check());
  o = SpringOptions();
  o.coarseSpacing = 4;  // finer than the fine stage
  EXPECT_FALSE(o.check());
  o = SpringOptions();
  o.iterations = -1;
  EXPECT_FALSE(o.check());
  o = SpringOptions();
  o.shape.maxSlantDeg = 90;
  EXPECT_FALSE(o.check());
}

TEST(EngineConfigSpring, CheckExplainsTheSpringFields) {
  EngineConfig c;
  c.texturePath = "t.png";
  c.regionSource = RegionSource::Color;
  EXPECT_TRUE(c.check());
  EXPECT_EQ(c.mapping, MappingKind::Poisson);
  c.mapping = MappingKind::Spring;
  EXPECT_TRUE(c.check());
  EXPECT_STREQ(toString(c.mapping), "spring");
  EngineConfig bad = c;
  bad.springFineSpacing = 1.0;
  EXPECT_NE(bad.check().message().find("spring-fine-spacing"), std::string::npos);
  bad = c;
  bad.springCoarseSpacing = 3.0;
  EXPECT_NE(bad.check().message().find("spring-coarse-spacing"), std::string::npos);
  bad = c;
  bad.maxSlant = 90.0;
  EXPECT_NE(bad.check().message().find("max-slant"), std::string::npos);
  bad = c;
  bad.lightX = 0.5;  // set, but z = 0
  EXPECT_NE(bad.check().message().find("light-z"), std::string::npos);
  bad.lightZ = 0.8;
  EXPECT_TRUE(bad.check());
  bad.springIterations = 101;
  EXPECT_NE(bad.check().message().find("spring-iterations"), std::string::npos);
}

// A sphere-shaded disc (radius 90) centred at c in a 320x240 frame.
void shadedDisc(cv::Point2d c, cv::Mat1b& luma, cv::Mat1b& mask) {
  luma.create(240, 320);
  mask.create(240, 320);
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const double dx = (x - c.x) / 90.0, dy = (y - c.y) / 90.0, q = dx * dx + dy * dy;
      mask(y, x) = q < 1 ? 255 : 0;
      luma(y, x) = q < 1 ? cv::saturate_cast<uchar>(220 * (0.3 + 0.7 * std::sqrt(1 - q))) : 40;
    }
}

// The disc's key frame: its luma and mask, a 16 px grid mesh and the spring mapping.
struct DiscKey {
  cv::Mat1b luma, mask;
  Mesh mesh;
  UvMap map;
  SpringMapper mapper{SpringOptions(), PoissonOptions()};
  DiscKey() {
    shadedDisc({160, 120}, luma, mask);
    mesh = gridMesh(cv::boundingRect(mask), 16);
  }
  bool map16() { return static_cast<bool>(mapper.compute(luma, mask, mesh, map, nullptr, 16)); }
};

// Per frame, the tracked nodes are the feature points: when the surface moves (here by (6, 4)
// px, the mesh with it), the texture coordinate at each feature stays the key frame's; on the
// key frame itself the solution does not move.
TEST(SpringFrameSolver, FeaturesKeepTheirTextureCoordinates) {
  DiscKey d;
  ASSERT_TRUE(d.map16());
  SpringFrameSolver solver;
  FrameSpringOptions o;
  o.featureSpacing = 48;
  o.iterations = 2;
  ASSERT_TRUE(
      solver.setKey(d.mapper.lattice(), d.mapper.normals().light(), d.luma, d.mask, d.mesh, o));
  const std::vector<cv::Vec2d> key = solver.v();
  const std::vector<uint8_t> stable(d.mesh.positions.size(), 1);
  ASSERT_TRUE(solver.solve(d.luma, d.mask(d.map.box), d.map.box, d.mesh.positions, stable));
  double moved = 0;
  for (size_t i = 0; i < key.size(); ++i) moved = std::max(moved, cv::norm(solver.v()[i] - key[i]));
  EXPECT_LT(moved, 0.5);

  cv::Mat1b luma2, mask2;
  shadedDisc({166, 124}, luma2, mask2);
  std::vector<cv::Point2f> shifted = d.mesh.positions;
  for (cv::Point2f& p : shifted) p += cv::Point2f(6.f, 4.f);
  const cv::Rect box2 = d.map.box + cv::Point(6, 4);
  for (int k = 0; k < 3; ++k)
    ASSERT_TRUE(solver.solve(luma2, mask2(box2 & cv::Rect(0, 0, 320, 240)),
                             box2 & cv::Rect(0, 0, 320, 240), shifted, stable));
  SpringLattice now;
  solver.fineFor(solver.v(), now);
  double worst = 0;
  int inside = 0;
  for (const cv::Point2f& p : d.mesh.positions) {
    if (!d.mask(cvRound(p.y), cvRound(p.x))) continue;
    worst = std::max(worst, cv::norm(now.at(p) - d.mapper.lattice().at(p)));
    ++inside;
  }
  EXPECT_GT(inside, 50);
  EXPECT_LT(worst, 1.0);  // a rigid move changes no normal: nothing should swim
}

// The temporal prior: on a still disc whose shading is re-noised every frame, the per-frame
// solution moves less from frame to frame with each node drawn to its last solution (weight
// 100, what temporal-smoothing 0.1 sets).
TEST(SpringFrameSolver, TemporalWeightDampsNoisyShading) {
  DiscKey d;
  ASSERT_TRUE(d.map16());
  const std::vector<uint8_t> stable(d.mesh.positions.size(), 1);
  auto frameToFrame = [&](double weight) {
    SpringFrameSolver solver;
    FrameSpringOptions o;
    o.featureSpacing = 48;
    o.temporalWeight = weight;
    EXPECT_TRUE(
        solver.setKey(d.mapper.lattice(), d.mapper.normals().light(), d.luma, d.mask, d.mesh, o));
    cv::RNG rng(7);
    std::vector<cv::Vec2d> last = solver.v();
    double change = 0;
    for (int f = 0; f < 8; ++f) {
      cv::Mat1b noisy = d.luma.clone(), noise(d.luma.size());
      rng.fill(noise, cv::RNG::UNIFORM, 0, 24);
      cv::add(noisy, noise, noisy, d.mask);
      EXPECT_TRUE(solver.solve(noisy, d.mask(d.map.box), d.map.box, d.mesh.positions, stable));
      for (size_t i = 0; i < last.size(); ++i) change += cv::norm(solver.v()[i] - last[i]);
      last = solver.v();
    }
    return change / (8.0 * static_cast<double>(last.size()));
  };
  const double free = frameToFrame(0.0), damped = frameToFrame(100.0);
  std::printf("per-frame spring, noisy shading: mean node change %.4f free, %.4f damped\n", free,
              damped);
  EXPECT_GT(free, 0.0);
  EXPECT_LT(damped, 0.6 * free);  // measured 0.0168 against 0.0325
}

TEST(FrameHold, CopiesEveryPlane) {
  cv::Mat1b y(6, 8), u(3, 4), v(3, 4);
  cv::randu(y, 0, 255), cv::randu(u, 0, 255), cv::randu(v, 0, 255);
  FrameView f;
  f.format = PixelFormat::I420, f.width = 8, f.height = 6;
  f.data[0] = y.data, f.data[1] = u.data, f.data[2] = v.data;
  f.stride[0] = 8, f.stride[1] = 4, f.stride[2] = 4;
  FrameHold hold;
  EXPECT_TRUE(hold.empty());
  hold.store(f);
  EXPECT_TRUE(hold.matches(f));
  const cv::Mat1b y0 = y.clone(), u0 = u.clone(), v0 = v.clone();
  y.setTo(0), u.setTo(0), v.setTo(0);
  hold.copyTo(f);
  EXPECT_EQ(cv::norm(y, y0, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(u, u0, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(v, v0, cv::NORM_INF), 0.0);
  f.width = 10;
  EXPECT_FALSE(hold.matches(f));
}

// Through the engine: mapping=spring retextures a shaded sphere and the overlay shows its normals.
TEST(EngineSpring, RetexturesAndDrawsTheNormalField) {
  const std::string dir = ::testing::TempDir() + "retexture_spring_";
  cv::Mat3b tex(64, 64, cv::Vec3b(40, 200, 90));
  ASSERT_TRUE(cv::imwrite(dir + "tex.png", tex));
  cv::Mat1b mask(240, 320, uchar(0));
  cv::Mat3b image(240, 320, cv::Vec3b(90, 60, 30));
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const double dx = (x - 160) / 90.0, dy = (y - 120) / 90.0, q = dx * dx + dy * dy;
      if (q >= 1) continue;
      mask(y, x) = 255;
      image(y, x) = cv::Vec3b::all(cv::saturate_cast<uchar>(220 * (0.3 + 0.7 * std::sqrt(1 - q))));
    }
  ASSERT_TRUE(cv::imwrite(dir + "mask.png", mask));
  EngineConfig c;
  c.texturePath = dir + "tex.png";
  c.regionSource = RegionSource::Mask;
  c.regionMaskPath = dir + "mask.png";
  c.mapping = MappingKind::Spring;
  c.shadingWeight = 1.0;
  c.debugOverlay = true;
  cv::Mat3b out = image.clone();
  FrameView v;
  v.format = PixelFormat::BGR, v.width = out.cols, v.height = out.rows;
  v.data[0] = out.data, v.stride[0] = static_cast<int>(out.step[0]);
  FrameStats stats;
  ASSERT_TRUE(retextureImage(c, v, &stats));
  EXPECT_GT(stats.us.mapping, 0);
  cv::Mat1b textured, cyan;
  cv::inRange(out, cv::Scalar(38, 198, 88), cv::Scalar(42, 202, 92), textured);
  cv::inRange(out, cv::Scalar(250, 250, 0), cv::Scalar(255, 255, 5), cyan);
  EXPECT_GT(cv::countNonZero(textured & mask), 15000);
  EXPECT_GT(cv::countNonZero(cyan), 100);  // needles where the sphere slants
  c.debugOverlay = false;
  cv::Mat3b plain = image.clone();
  v.data[0] = plain.data;
  ASSERT_TRUE(retextureImage(c, v, nullptr));
  cv::inRange(plain, cv::Scalar(250, 250, 0), cv::Scalar(255, 255, 5), cyan);
  EXPECT_EQ(cv::countNonZero(cyan), 0);
}

// Temporal smoothing holds one frame: the first call gives nothing, each later one the frame
// before (retextured), flush() the last; the output is the non-delayed engine's within the
// smoothing's small change.
TEST(EngineSpring, TemporalSmoothingHoldsOneFrame) {
  const std::string dir = ::testing::TempDir() + "retexture_spring_delay_";
  cv::Mat3b tex(64, 64);
  cv::randu(tex, 0, 255);
  cv::GaussianBlur(tex, tex, cv::Size(0, 0), 2.0);
  ASSERT_TRUE(cv::imwrite(dir + "tex.png", tex));
  cv::Mat1b luma, mask;
  shadedDisc({160, 120}, luma, mask);
  ASSERT_TRUE(cv::imwrite(dir + "mask.png", mask));
  std::vector<cv::Mat3b> frames;
  for (int i = 0; i < 4; ++i) {
    cv::Mat1b l, m;
    shadedDisc({160.0 + i, 120.0}, l, m);
    cv::Mat1b noise(l.size());
    cv::randu(noise, 0, 12);  // something for the tracker
    cv::Mat3b f;
    cv::cvtColor(l + noise, f, cv::COLOR_GRAY2BGR);
    frames.push_back(f);
  }
  EngineConfig c;
  c.texturePath = dir + "tex.png";
  c.regionSource = RegionSource::Mask;
  c.regionMaskPath = dir + "mask.png";
  c.mapping = MappingKind::Spring;
  c.springPerFrame = true;
  c.shadingWeight = 1.0;
  c.visibility = false;
  EngineConfig plainConfig = c;
  plainConfig.temporalSmoothing = 0.0;
  Engine delayed(c), plain(plainConfig);
  ASSERT_TRUE(delayed.valid());
  EXPECT_EQ(delayed.latencyFrames(), 1);
  EXPECT_EQ(plain.latencyFrames(), 0);
  std::vector<cv::Mat3b> direct;
  for (size_t i = 0; i < frames.size(); ++i) {
    cv::Mat3b a = frames[i].clone(), b = frames[i].clone();
    FrameView va = bgrView(a), vb = bgrView(b);
    const FrameStats sa = delayed.process(va);
    const FrameStats sb = plain.process(vb);
    EXPECT_EQ(sb.outputFrame, static_cast<int64_t>(i));
    direct.push_back(b);
    if (i == 0) {
      EXPECT_EQ(sa.outputFrame, -1);
      EXPECT_EQ(cv::norm(a, frames[0], cv::NORM_INF), 0.0);
      continue;
    }
    EXPECT_EQ(sa.outputFrame, static_cast<int64_t>(i - 1));
    EXPECT_TRUE(sa.modified);
    // Close to the plain engine's frame i - 1: they differ by the look-ahead and by the temporal
    // prior that temporal-smoothing also sets, which holds the solution near the key frame's
    // where the plain engine moves to each frame's quarter-resolution one (flushed frame: 3.16,
    // 0.26 without the prior).
    EXPECT_LT(cv::norm(a, direct[i - 1], cv::NORM_L1) / a.total(), 4.0) << i;
    EXPECT_GT(cv::norm(a, frames[i - 1], cv::NORM_L1) / a.total(), 10.0) << i;  // retextured
  }
  cv::Mat3b last = frames.back().clone();
  FrameView vl = bgrView(last);
  EXPECT_EQ(delayed.flush(vl).outputFrame, 3);
  const double flushed = cv::norm(last, direct[3], cv::NORM_L1) / last.total();
  std::printf("flushed frame against the plain engine's: %.2f\n", flushed);
  EXPECT_LT(flushed, 4.0);
  EXPECT_EQ(delayed.flush(vl).outputFrame, -1);  // nothing held any more
}

}  // namespace
}  // namespace retexture
