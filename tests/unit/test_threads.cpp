// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests: the per-pixel stages (warp, composite) give the same bits on one and two threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "mesh/mesh.hpp"
#include "owned_frame.hpp"
#include "render/compositor.hpp"
#include "render/parallel_rows.hpp"
#include "render/texture.hpp"
#include "render/uv_warper.hpp"
#include "visibility/triangle_visibility.hpp"

namespace retexture {
namespace {

// Runs f under cv::setNumThreads(threads), then gives OpenCV its default back.
template <typename F>
void withThreads(int threads, F&& f) {
  cv::setNumThreads(threads);
  f();
  cv::setNumThreads(-1);
}

// An odd-sized key map at an odd offset: uv a smooth minifying field (so that trilinear sampling
// reads several pyramid levels), coverage a feathered ellipse.
UvMap keyMap(cv::Rect box) {
  UvMap map;
  map.box = box;
  map.uv.create(box.size());
  map.coverage.create(box.size());
  const cv::Point2f c(box.width / 2.f, box.height / 2.f);
  for (int y = 0; y < box.height; ++y)
    for (int x = 0; x < box.width; ++x) {
      const float fx = static_cast<float>(x), fy = static_cast<float>(y);
      map.uv(y, x) = cv::Vec2f(3.1f * fx + 0.004f * fy * fy, 0.003f * fx * fy + 2.3f * fy);
      const float d = std::hypot((fx - c.x) / c.x, (fy - c.y) / c.y);
      map.coverage(y, x) = cv::saturate_cast<uint8_t>((0.95f - d) * 900.f);
    }
  return map;
}

// Grid nodes over box, every `spacing` px, jittered in the current frame.
void jitteredGrid(cv::Rect box, float spacing, std::vector<cv::Point2f>& key,
                  std::vector<cv::Point2f>& current, std::vector<cv::Vec3i>& triangles) {
  cv::RNG rng(7);
  const int nx = static_cast<int>(box.width / spacing) + 1;
  const int ny = static_cast<int>(box.height / spacing) + 1;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const cv::Point2f p(box.x + i * spacing, box.y + j * spacing);
      key.push_back(p);
      current.push_back(p + cv::Point2f(rng.uniform(-3.f, 3.f) + 5.f, rng.uniform(-3.f, 3.f)));
    }
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i;
      triangles.emplace_back(a, a + 1, a + nx + 1);
      triangles.emplace_back(a, a + nx + 1, a + nx);
    }
}

bool sameBits(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  const size_t row = a.cols * a.elemSize();
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), row) != 0) return false;
  return true;
}

const cv::Size kFrame(853, 481);           // odd sides
const cv::Rect kKeyBox(41, 23, 611, 401);  // odd size, odd offset: 245k px, several chunks

struct Warped {
  UvMap map;
  std::vector<cv::Point2f> key, current;
  std::vector<cv::Vec3i> triangles;
};

Warped warpOn(int threads) {
  Warped w;
  jitteredGrid({kKeyBox.x + 2, kKeyBox.y + 2, kKeyBox.width - 4, kKeyBox.height - 4}, 17.f, w.key,
               w.current, w.triangles);
  UvWarper warper;
  const UvMap key = keyMap(kKeyBox);
  withThreads(threads, [&] {
    warper.warp(key, w.key, w.current, w.triangles, kFrame, w.map, cv::Rect(30, 20, 700, 430));
  });
  return w;
}

TEST(Threads, TwoThreadsSplitTheKeyBox) {
  // Otherwise the comparisons below would compare one thread with itself.
  int chunks = 0;
  withThreads(2, [&] { chunks = ParallelRows::chunks(kKeyBox.height / 8, kKeyBox.area()); });
  EXPECT_GE(chunks, 4);
  withThreads(2, [&] { chunks = ParallelRows::chunks(50, 120 * 200); });
  EXPECT_EQ(chunks, 1);  // a small region stays on one thread
}

TEST(Threads, ForEachVisitsEveryItemOnceInItsChunk) {
  std::vector<int> seen(37, 0), chunkOf(37, -1);
  withThreads(2, [&] {
    ParallelRows::forEach(37, 5, [&](int item, int chunk) {
      ++seen[item];
      chunkOf[item] = chunk;
    });
  });
  for (int i = 0; i < 37; ++i) {
    EXPECT_EQ(seen[i], 1) << i;
    EXPECT_EQ(chunkOf[i], i % 5) << i;
  }
}

TEST(Threads, WarpIsBitIdenticalOnOneAndTwoThreads) {
  const Warped one = warpOn(1), two = warpOn(2);
  ASSERT_FALSE(one.map.empty());
  EXPECT_EQ(one.map.box, two.map.box);
  EXPECT_GT(cv::countNonZero(one.map.coverage), one.map.box.area() / 2);
  EXPECT_TRUE(sameBits(one.map.uv, two.map.uv));
  EXPECT_TRUE(sameBits(one.map.coverage, two.map.coverage));
}

// YUY2 needs an even width (two pixels share a chroma pair); the others take the odd one.
int frameWidth(PixelFormat format) {
  return format == PixelFormat::YUY2 ? kFrame.width - 1 : kFrame.width;
}

// Bytes that differ between a and b (all of them if the sizes differ).
long differing(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  if (a.size() != b.size()) return static_cast<long>(std::max(a.size(), b.size()));
  long n = 0;
  for (size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}

// The composite of the warped map onto a random frame of `format` under `threads` threads.
OwnedFrame compositeOn(PixelFormat format, const CompositeOptions& options, int threads) {
  const Warped w = warpOn(1);
  cv::Mat3b texBgr(256, 256);
  cv::RNG(11).fill(texBgr, cv::RNG::UNIFORM, 0, 256);
  Texture texture;
  EXPECT_TRUE(texture.fromBgr(texBgr));
  OwnedFrame frame(format, frameWidth(format), kFrame.height, 3);
  FrameView v = frame.view();
  Compositor compositor;
  withThreads(threads, [&] {
    // Twice: the second call runs on the first one's kept scratch buffers.
    compositor.composite(w.map, texture, options, v);
    compositor.composite(w.map, texture, options, v);
  });
  return frame;
}

void expectSameComposite(PixelFormat format, const CompositeOptions& options) {
  const OwnedFrame before(format, frameWidth(format), kFrame.height, 3);
  const OwnedFrame one = compositeOn(format, options, 1), two = compositeOn(format, options, 2);
  EXPECT_GT(differing(one.planes[0], before.planes[0]), 50000) << toString(format);  // it drew
  for (int p = 0; p < 3; ++p)
    EXPECT_EQ(differing(one.planes[p], two.planes[p]), 0) << toString(format) << " plane " << p;
}

TEST(Threads, CompositeIsBitIdenticalOnOneAndTwoThreads) {
  CompositeOptions ratio;  // the defaults: ratio shading, trilinear
  CompositeOptions guo;
  guo.shading = ShadingModel::Guo;
  guo.filter = TextureFilter::Bilinear;
  guo.wrap = TextureWrap::Mirror;
  for (PixelFormat f : {PixelFormat::I420, PixelFormat::NV12, PixelFormat::YUY2, PixelFormat::BGR,
                        PixelFormat::RGBA, PixelFormat::GRAY8}) {
    expectSameComposite(f, ratio);
    expectSameComposite(f, guo);
  }
}

// The triangles a cut shows: a disc region over a mesh that reaches beyond it, judged twice (the
// second update applies the hysteresis to the first one's states).
TriangleVisibility visibilityOn(int threads) {
  std::vector<cv::Point2f> key, current;
  std::vector<cv::Vec3i> triangles;
  jitteredGrid(kKeyBox, 9.f, key, current, triangles);
  std::vector<double> keyAreas;
  for (const cv::Vec3i& t : triangles) keyAreas.push_back(Mesh::signedArea(key, t));
  cv::Mat1b region(kKeyBox.size() + cv::Size(20, 20), uint8_t{0});
  cv::ellipse(region, {region.cols / 2, region.rows / 2}, {region.cols / 3, region.rows / 2 - 5},
              20.0, 0.0, 360.0, 255, cv::FILLED);
  TriangleVisibility visibility;
  visibility.reset(triangles);
  withThreads(threads, [&] {
    for (int pass = 0; pass < 2; ++pass)
      visibility.update(region, kKeyBox.tl() - cv::Point(10, 10), current, triangles, keyAreas);
  });
  return visibility;
}

TEST(Threads, TriangleVisibilityIsTheSameOnOneAndTwoThreads) {
  const TriangleVisibility one = visibilityOn(1), two = visibilityOn(2);
  ASSERT_GT(one.drawn().size(), 1000u);
  EXPECT_GT(one.hiddenNodeCount(), 100);
  EXPECT_EQ(one.drawn(), two.drawn());
  EXPECT_EQ(one.hiddenNodes(), two.hiddenNodes());
}

}  // namespace
}  // namespace retexture
