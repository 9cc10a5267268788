// SPDX-License-Identifier: GPL-3.0-or-later
// OutlineMatte (issue 20): the drawn outline follows the colour edge the mesh's outline missed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "owned_frame.hpp"
#include "polygon_coverage.hpp"
#include "render/outline_matte.hpp"
#include "render/pixel_row.hpp"

using namespace retexture;

namespace {

const cv::Size kSize(200, 160);

// The region: a slanted quadrilateral.
const std::vector<cv::Point2f> kRegion = {
    {40.3f, 30.7f}, {162.6f, 44.2f}, {150.1f, 128.4f}, {48.8f, 117.9f}};

cv::Point2f centroid(const std::vector<cv::Point2f>& poly) {
  cv::Point2f c(0, 0);
  for (const cv::Point2f& p : poly) c += p;
  return c / static_cast<float>(poly.size());
}

cv::Mat1f coverageOf(const std::vector<cv::Point2f>& poly) {
  cv::Mat1f c(kSize);
  for (int y = 0; y < kSize.height; ++y)
    for (int x = 0; x < kSize.width; ++x) c(y, x) = polygonCoverage(poly, x, y, 8);
  return c;
}

// alpha F + (1 - alpha) B with each side's own noise (the inside's stronger, like a weave).
cv::Mat3b sceneImage(const cv::Mat1f& alpha, cv::Vec3f inside, cv::Vec3f outside) {
  cv::RNG rng(7);
  cv::Mat3b img(kSize);
  for (int y = 0; y < kSize.height; ++y)
    for (int x = 0; x < kSize.width; ++x) {
      const float a = alpha(y, x);
      cv::Vec3f c;
      for (int k = 0; k < 3; ++k)
        c[k] = a * (inside[k] + static_cast<float>(rng.gaussian(8.0))) +
               (1.f - a) * (outside[k] + static_cast<float>(rng.gaussian(4.0)));
      img(y, x) = cv::Vec3b(cv::saturate_cast<uint8_t>(c[0]), cv::saturate_cast<uint8_t>(c[1]),
                            cv::saturate_cast<uint8_t>(c[2]));
    }
  return img;
}

// A fan mesh over `outline` (nodes every ~8 px along it, one centre node): every outline side
// is one triangle's.
struct Fan {
  std::vector<cv::Point2f> positions;
  std::vector<cv::Vec3i> triangles;
  std::vector<cv::Point2f> polygon;  // the outline nodes in order
};

Fan fanMesh(const std::vector<cv::Point2f>& outline) {
  Fan f;
  f.positions.push_back(centroid(outline));
  for (size_t i = 0; i < outline.size(); ++i) {
    const cv::Point2f a = outline[i], b = outline[(i + 1) % outline.size()];
    const int steps = std::max(1, static_cast<int>(std::hypot(b.x - a.x, b.y - a.y) / 8.f));
    for (int s = 0; s < steps; ++s)
      f.polygon.push_back(a + (b - a) * (static_cast<float>(s) / steps));
  }
  const int n = static_cast<int>(f.polygon.size());
  f.positions.insert(f.positions.end(), f.polygon.begin(), f.polygon.end());
  for (int i = 0; i < n; ++i) f.triangles.emplace_back(0, 1 + i, 1 + (i + 1) % n);
  return f;
}

// The region grown (d > 0) or shrunk about its centre by about d px.
std::vector<cv::Point2f> offsetRegion(float d) {
  const cv::Point2f c = centroid(kRegion);
  std::vector<cv::Point2f> out;
  for (const cv::Point2f& p : kRegion) {
    const cv::Point2f v = p - c;
    out.push_back(c + v * (1.f + d / std::hypot(v.x, v.y)));
  }
  return out;
}

FrameView bgrView(cv::Mat3b& img) {
  FrameView v;
  v.format = PixelFormat::BGR;
  v.width = img.cols, v.height = img.rows;
  v.data[0] = img.data;
  v.stride[0] = static_cast<int>(img.step[0]);
  return v;
}

FrameView i420View(cv::Mat1b& yuv, cv::Size size) {
  FrameView v;
  v.format = PixelFormat::I420;
  v.width = size.width, v.height = size.height;
  v.data[0] = yuv.data;
  v.data[1] = v.data[0] + size.area();
  v.data[2] = v.data[1] + size.area() / 4;
  v.stride[0] = size.width, v.stride[1] = v.stride[2] = size.width / 2;
  return v;
}

// The map the warp would give: the mesh's own sub-pixel coverage over the matte's box.
UvMap meshMap(const OutlineMatte& matte, const Fan& mesh) {
  UvMap m;
  m.box = matte.box(mesh.positions, kSize);
  m.uv = cv::Mat2f(m.box.size(), cv::Vec2f(0, 0));
  m.coverage.create(m.box.size());
  for (int y = 0; y < m.box.height; ++y)
    for (int x = 0; x < m.box.width; ++x)
      m.coverage(y, x) = cv::saturate_cast<uint8_t>(
          255.f * polygonCoverage(mesh.polygon, x + m.box.x, y + m.box.y, 8));
  return m;
}

// Mean |coverage - truth| over the pixels the true outline crosses.
double outlineError(const UvMap& m, const cv::Mat1f& truth) {
  double sum = 0;
  int n = 0;
  for (int y = 0; y < m.box.height; ++y)
    for (int x = 0; x < m.box.width; ++x) {
      const float t = truth(y + m.box.y, x + m.box.x);
      if (t <= 0.f || t >= 1.f) continue;
      sum += std::abs(m.coverage(y, x) / 255.f - t), ++n;
    }
  return n ? sum / n : 1.0;
}

const cv::Vec3f kSalmon(80, 120, 210), kTeal(150, 140, 40);  // BGR

}  // namespace

TEST(OutlineMatte, FindsTheEdgeTheMeshMissed) {
  // The mesh's outline 2.5 px inside the region, then 2.5 px outside it: the refined coverage
  // follows the true fractional coverage; the mesh's own is a band of 0s or 1s there.
  const cv::Mat1f truth = coverageOf(kRegion);
  cv::Mat3b img = sceneImage(truth, kSalmon, kTeal);
  for (const float offset : {-2.5f, 2.5f}) {
    const Fan mesh = fanMesh(offsetRegion(offset));
    OutlineMatte matte;
    UvMap map = meshMap(matte, mesh);
    const double before = outlineError(map, truth);
    matte.refine(bgrView(img), mesh.positions, mesh.triangles, map);
    const double after = outlineError(map, truth);
    EXPECT_GT(matte.edgesUsed(), 30) << offset;
    EXPECT_GT(before, 0.4) << offset;
    EXPECT_LT(after, 0.1) << offset;
  }
}

TEST(OutlineMatte, TheWarpBoxGrowsAsFarAsTheMatteDrew) {
  // Before any refine() the box takes the whole reach beyond the nodes; after one it grows by
  // what the matte drew beyond them: a few px where the mesh is on the edge, more where the edge
  // lies 3 px outside it; forgetNodes() (a new mesh) takes it back to the whole reach.
  const cv::Mat1f truth = coverageOf(kRegion);
  cv::Mat3b img = sceneImage(truth, kSalmon, kTeal);
  const OutlineMatteOptions options;
  const int reach = options.reach + 2;
  for (const float offset : {0.f, -3.f}) {
    const Fan mesh = fanMesh(offsetRegion(offset));
    const cv::Rect nodes = cv::boundingRect(mesh.positions);
    OutlineMatte matte(options);
    const cv::Rect first = matte.box(mesh.positions, kSize);
    EXPECT_LE(first.x, nodes.x - reach + 1) << offset;
    EXPECT_GE(first.br().x, nodes.br().x + reach - 1) << offset;
    UvMap map = meshMap(matte, mesh);
    matte.refine(bgrView(img), mesh.positions, mesh.triangles, map);
    const cv::Rect grown = matte.box(mesh.positions, kSize);
    const int left = nodes.x - grown.x, right = grown.br().x - nodes.br().x;
    std::printf("edge %.0f px out: grown %d px left, %d px right (reach %d)\n", std::abs(offset),
                left, right, reach);
    if (offset == 0.f) {  // on the edge: the transition and a pixel
      EXPECT_LE(left, 4);
      EXPECT_LE(right, 5);
    } else {  // the colour edge 3 px out: drawn to it and a transition beyond
      EXPECT_GE(left, 4);
      EXPECT_GE(right, 4);
    }
    EXPECT_TRUE(grown.contains(nodes.tl()) && grown.contains(nodes.br() - cv::Point(1, 1)));
    matte.forgetNodes();
    EXPECT_EQ(matte.box(mesh.positions, kSize), first) << offset;
  }
}

TEST(OutlineMatte, ReadsI420AsItReadsBgr) {
  const cv::Mat1f truth = coverageOf(kRegion);
  cv::Mat3b img = sceneImage(truth, kSalmon, kTeal);
  cv::Mat1b yuv;
  cv::cvtColor(img, yuv, cv::COLOR_BGR2YUV_I420);
  const Fan mesh = fanMesh(offsetRegion(-2.f));
  OutlineMatte matte;
  UvMap map = meshMap(matte, mesh);
  matte.refine(i420View(yuv, kSize), mesh.positions, mesh.triangles, map);
  // The chroma is 2x2 blocks, so the luma carries the edge, with its own noise (BGR: 0.08).
  EXPECT_LT(outlineError(map, truth), 0.15);
}

TEST(OutlineMatte, PullsTheOutlineNodesToTheEdge) {
  // The mesh's outline 2.5 px inside the region: pulled all the way, its nodes land on the true
  // outline (0.25 px on average; the corners' normals are their two edges' mean); the inner node
  // stays; another mesh's positions are left alone.
  const cv::Mat1f truth = coverageOf(kRegion);
  cv::Mat3b img = sceneImage(truth, kSalmon, kTeal);
  const Fan mesh = fanMesh(offsetRegion(-2.5f));
  OutlineMatte matte;
  UvMap map = meshMap(matte, mesh);
  matte.refine(bgrView(img), mesh.positions, mesh.triangles, map);
  std::vector<cv::Point2f> pulled = mesh.positions;
  matte.pullNodes(pulled, 1.f);
  EXPECT_EQ(pulled[0], mesh.positions[0]);
  double before = 0, after = 0, worst = 0;
  for (size_t i = 1; i < pulled.size(); ++i) {
    before += std::abs(cv::pointPolygonTest(kRegion, mesh.positions[i], true));
    const double d = std::abs(cv::pointPolygonTest(kRegion, pulled[i], true));
    after += d, worst = std::max(worst, d);
  }
  const double n = static_cast<double>(pulled.size() - 1);
  EXPECT_GT(before / n, 1.5);
  EXPECT_LT(after / n, 0.25);
  EXPECT_LT(worst, 0.6);
  std::vector<cv::Point2f> other(mesh.positions.begin(), mesh.positions.end() - 1);
  const std::vector<cv::Point2f> kept = other;
  matte.pullNodes(other, 1.f);
  EXPECT_EQ(other, kept);
}

TEST(OutlineMatte, KeepsTheMeshWhereTheSidesLookAlike) {
  // Inside and outside the same colour (only the noise differs): nothing tells the edge, so the
  // mesh's outline stays as it is.
  const cv::Mat1f truth = coverageOf(kRegion);
  cv::Mat3b img = sceneImage(truth, kTeal, kTeal + cv::Vec3f(3, 3, 3));
  const Fan mesh = fanMesh(offsetRegion(-2.5f));
  OutlineMatte matte;
  UvMap map = meshMap(matte, mesh);
  const cv::Mat1b before = map.coverage.clone();
  matte.refine(bgrView(img), mesh.positions, mesh.triangles, map);
  EXPECT_EQ(matte.edgesUsed(), 0);
  EXPECT_EQ(cv::norm(map.coverage, before, cv::NORM_INF), 0.0);
}

TEST(OutlineMatte, LeavesPixelsBeyondItsReach) {
  // Only pixels within `reach` of the mesh's outline may change, however far off it is.
  const cv::Mat1f truth = coverageOf(kRegion);
  cv::Mat3b img = sceneImage(truth, kSalmon, kTeal);
  const Fan mesh = fanMesh(offsetRegion(-3.f));
  OutlineMatteOptions o;
  o.reach = 2;
  OutlineMatte matte(o);
  UvMap map = meshMap(matte, mesh);
  const cv::Mat1b before = map.coverage.clone();
  matte.refine(bgrView(img), mesh.positions, mesh.triangles, map);
  const cv::Mat1b changed = map.coverage != before;
  int far = 0;
  for (int y = 0; y < map.box.height; ++y)
    for (int x = 0; x < map.box.width; ++x)
      if (changed(y, x)) {
        const double d = std::abs(
            cv::pointPolygonTest(mesh.polygon, cv::Point2f(x + map.box.x, y + map.box.y), true));
        far += d > o.reach + 1.0;
      }
  EXPECT_GT(cv::countNonZero(changed), 100);
  EXPECT_EQ(far, 0);
}

TEST(OutlineMatte, IsTheSameOnAnyThreadCount) {
  const cv::Mat1f truth = coverageOf(kRegion);
  cv::Mat3b img = sceneImage(truth, kSalmon, kTeal);
  const Fan mesh = fanMesh(offsetRegion(-2.f));
  const int threads = cv::getNumThreads();
  cv::Mat1b results[2];
  for (int t = 0; t < 2; ++t) {
    cv::setNumThreads(t == 0 ? 1 : 2);
    OutlineMatte matte;
    UvMap map = meshMap(matte, mesh);
    matte.refine(bgrView(img), mesh.positions, mesh.triangles, map);
    results[t] = map.coverage;
  }
  cv::setNumThreads(threads);
  EXPECT_EQ(cv::norm(results[0], results[1], cv::NORM_INF), 0.0);
}

TEST(OutlineMatte, OptionsCheckExplainsWhatIsWrong) {
  EXPECT_TRUE(OutlineMatteOptions().check());
  OutlineMatteOptions o;
  o.reach = 0;
  EXPECT_FALSE(o.check());
  o = OutlineMatteOptions();
  o.fullSeparation = o.minSeparation;
  EXPECT_FALSE(o.check());
}

TEST(PixelRow, ReadsEveryLayoutAsStored) {
  // (Y, U, V) with chroma repeated over its block for YUV layouts, the first three bytes of a
  // pixel for RGB ones, (Y, 128, 128) for GRAY8; padded strides and odd sizes.
  for (const PixelFormat f :
       {PixelFormat::I420, PixelFormat::NV12, PixelFormat::YUY2, PixelFormat::BGR, PixelFormat::RGB,
        PixelFormat::BGRx, PixelFormat::RGBA, PixelFormat::GRAY8}) {
    OwnedFrame frame(f, 38, 27, 3);
    const FrameView v = frame.view();
    for (int y = 0; y < frame.height; ++y) {
      const PixelRow row(v, y);
      for (int x = 0; x < frame.width; ++x) {
        const cv::Vec3f got = row.at(x);
        cv::Vec3f want;
        const uint8_t* p0 = frame.planes[0].data() + frame.pixel(x, y);
        if (isYuv(f)) {
          want[0] = p0[0];
          for (int k = 0; k < 2; ++k) {
            const auto [plane, at] = frame.chroma(x / frame.chromaSx(), y / frame.chromaSy(), k);
            want[1 + k] = frame.planes[plane][at];
          }
        } else if (f == PixelFormat::GRAY8) {
          want = cv::Vec3f(p0[0], 128, 128);
        } else {
          want = cv::Vec3f(p0[0], p0[1], p0[2]);
        }
        ASSERT_EQ(got, want) << toString(f) << " at " << x << ", " << y;
      }
    }
  }
}
