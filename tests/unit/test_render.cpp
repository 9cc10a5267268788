// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests of the render stage: texture, compositor (every format), UV warper, frame luma.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "owned_frame.hpp"
#include "render/compositor.hpp"
#include "render/debug_overlay.hpp"
#include "render/frame_luma.hpp"
#include "render/texture.hpp"
#include "render/uv_warper.hpp"

namespace retexture {
namespace {

const PixelFormat kAllFormats[] = {
    PixelFormat::I420, PixelFormat::NV12, PixelFormat::YUY2, PixelFormat::BGR,  PixelFormat::RGB,
    PixelFormat::BGRx, PixelFormat::RGBx, PixelFormat::BGRA, PixelFormat::RGBA, PixelFormat::GRAY8};

bool isRgb(PixelFormat f) {
  return !isYuv(f) && f != PixelFormat::GRAY8;
}
bool rgbOrder(PixelFormat f) {
  return f == PixelFormat::RGB || f == PixelFormat::RGBx || f == PixelFormat::RGBA;
}
int lumaBt601(int r, int g, int b) {
  return cvRound(0.299 * r + 0.587 * g + 0.114 * b);
}

cv::Mat3b randomTexture(cv::Size size, uint64_t seed, bool lowSaturation) {
  cv::RNG rng(seed);
  cv::Mat3b t(size);
  for (auto& p : t) {
    if (lowSaturation) {  // grey-ish, so that RGB_t + (Yi - Yt) never clamps
      const int g = rng.uniform(70, 186);
      p = cv::Vec3b(cv::saturate_cast<uint8_t>(g + rng.uniform(-20, 21)),
                    cv::saturate_cast<uint8_t>(g + rng.uniform(-20, 21)),
                    cv::saturate_cast<uint8_t>(g + rng.uniform(-20, 21)));
    } else {
      p = cv::Vec3b(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256));
    }
  }
  return t;
}

// A map whose pixel (x, y) looks up texel (x / 2, y / 2): constant on every chroma block, so
// every sample is exact. Coverage 255 inside the given rects, 0 elsewhere.
UvMap blockMap(cv::Rect box, const std::vector<cv::Rect>& regions) {
  UvMap map;
  map.box = box;
  map.uv.create(box.size());
  map.coverage = cv::Mat1b(box.size(), uint8_t{0});
  for (int y = 0; y < box.height; ++y)
    for (int x = 0; x < box.width; ++x) {
      const cv::Point p(box.x + x, box.y + y);
      map.uv(y, x) = cv::Vec2f(static_cast<float>(p.x / 2), static_cast<float>(p.y / 2));
      for (const cv::Rect& r : regions)
        if (r.contains(p)) map.coverage(y, x) = 255;
    }
  return map;
}

uint8_t coverageAt(const UvMap& map, int x, int y) {
  const cv::Point p(x, y);
  return map.box.contains(p) ? map.coverage(y - map.box.y, x - map.box.x) : 0;
}

// The contract for one format at one shading weight. Returns nothing; EXPECTs throughout.
void checkContract(PixelFormat format, double m, YuvMatrix matrix, bool limited) {
  SCOPED_TRACE(std::string(toString(format)) + " m=" + std::to_string(m));
  // Wide enough for the SIMD paths (16 fully covered pixels) as well as the scalar ones.
  const int w = format == PixelFormat::YUY2 ? 70 : 71, h = 29;
  OwnedFrame frame(format, w, h, 7);
  frame.matrix = matrix, frame.limited = limited;
  const OwnedFrame before = frame;
  Texture texture;
  ASSERT_TRUE(texture.fromBgr(randomTexture({24, 20}, 3, isRgb(format))).ok());
  // Odd box origin; one region with odd edges, one on the frame's right and bottom edges.
  const UvMap map = blockMap({3, 5, w - 3, h - 5}, {{5, 6, 50, 15}, {w - 7, 20, 7, 9}});
  FrameView view = frame.view();
  Compositor().composite(map, texture, TextureWrap::Repeat, m, view);

  std::vector<std::vector<uint8_t>> mayChange(3);
  for (int i = 0; i < 3; ++i) mayChange[i].assign(frame.planes[i].size(), 0);
  const cv::Mat3b& yuv = texture.yuv(matrix, limited);
  const cv::Mat4b& bgry = texture.bgry();

  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (!coverageAt(map, x, y)) continue;
      const size_t o = frame.pixel(x, y);
      const int tu = (x / 2) % texture.width(), tv = y / 2;  // repeat wrap
      if (!isRgb(format)) {
        mayChange[0][o] = 1;
        const int yt = format == PixelFormat::GRAY8 ? bgry(tv, tu)[3] : yuv(tv, tu)[0];
        if (m == 1.0) {
          EXPECT_NEAR(frame.planes[0][o], yt, 2) << x << "," << y;
        } else if (m == 0.0) {
          EXPECT_EQ(frame.planes[0][o], before.planes[0][o]) << x << "," << y;
        }
        continue;
      }
      const int ob = rgbOrder(format) ? 2 : 0, orr = rgbOrder(format) ? 0 : 2;
      for (int c = 0; c < 3; ++c) mayChange[0][o + c] = 1;
      const uint8_t* p = &frame.planes[0][o];
      const uint8_t* q = &before.planes[0][o];
      const cv::Vec4b t = bgry(tv, tu);
      if (m == 1.0) {
        EXPECT_NEAR(p[ob], t[0], 2) << x << "," << y;
        EXPECT_NEAR(p[1], t[1], 2) << x << "," << y;
        EXPECT_NEAR(p[orr], t[2], 2) << x << "," << y;
      }
      if (m == 0.0) {
        // Luma kept, chroma from the texture (BT.601).
        EXPECT_NEAR(lumaBt601(p[orr], p[1], p[ob]), lumaBt601(q[orr], q[1], q[ob]), 1);
        const double yr = 0.299 * p[orr] + 0.587 * p[1] + 0.114 * p[ob];
        const double yt = 0.299 * t[2] + 0.587 * t[1] + 0.114 * t[0];
        EXPECT_NEAR((p[ob] - yr) / 1.772, (t[0] - yt) / 1.772, 2.0);
        EXPECT_NEAR((p[orr] - yr) / 1.402, (t[2] - yt) / 1.402, 2.0);
      }
    }

  if (isYuv(format)) {  // chroma: blended by the block's mean coverage over its frame pixels
    const int sx = frame.chromaSx(), sy = frame.chromaSy();
    for (int cy = 0; cy < (h + sy - 1) / sy; ++cy)
      for (int cx = 0; cx < (w + 1) / 2; ++cx) {
        int inFrame = 0, covered = 0;
        for (int y = cy * sy; y < std::min(cy * sy + sy, h); ++y)
          for (int x = cx * sx; x < std::min(cx * sx + sx, w); ++x)
            ++inFrame, covered += coverageAt(map, x, y) ? 1 : 0;
        const int alpha = (255 * covered + inFrame / 2) / inFrame;
        if (!alpha) continue;
        for (int c = 0; c < 2; ++c) {
          const auto [plane, o] = frame.chroma(cx, cy, c);
          mayChange[plane][o] = 1;
          const int orig = before.planes[plane][o];
          const int tex = yuv(cy * sy / 2, cx % texture.width())[1 + c];
          const int expected = cvRound(orig + (tex - orig) * alpha / 255.0);
          EXPECT_NEAR(frame.planes[plane][o], expected, 1)
              << "chroma " << cx << "," << cy << " alpha " << alpha;
          if (alpha == 255) {
            EXPECT_NEAR(frame.planes[plane][o], tex, 2);
          }
        }
      }
  }

  // Everything else, padding and other planes included, is untouched bit for bit.
  for (int i = 0; i < 3; ++i)
    for (size_t o = 0; o < frame.planes[i].size(); ++o)
      if (!mayChange[i][o]) {
        ASSERT_EQ(frame.planes[i][o], before.planes[i][o]) << "plane " << i << " byte " << o;
      }
}

TEST(Texture, MissingFileIsAnErrorNamingIt) {
  Texture t;
  const Status s = t.load("/nonexistent/dir/texture.png");
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("cannot read texture '/nonexistent/dir/texture.png'"),
            std::string::npos);
  EXPECT_TRUE(t.empty());
}

TEST(Texture, RejectsTinyImagesAndLoadsPng) {
  const std::string tiny = testing::TempDir() + "render_tiny.png";
  const std::string good = testing::TempDir() + "render_good.png";
  ASSERT_TRUE(cv::imwrite(tiny, cv::Mat3b(1, 5, cv::Vec3b(1, 2, 3))));
  const cv::Mat3b image = randomTexture({6, 4}, 1, false);
  ASSERT_TRUE(cv::imwrite(good, image));
  Texture t;
  EXPECT_FALSE(t.load(tiny).ok());
  ASSERT_TRUE(t.load(good).ok());
  EXPECT_EQ(t.width(), 6);
  EXPECT_EQ(t.height(), 4);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 6; ++x) {
      const cv::Vec3b p = image(y, x);
      const cv::Vec4b q = t.bgry()(y, x);
      EXPECT_EQ(cv::Vec3b(q[0], q[1], q[2]), p);
      EXPECT_EQ(q[3], lumaBt601(p[2], p[1], p[0]));
    }
  std::remove(tiny.c_str());
  std::remove(good.c_str());
}

TEST(Texture, YuvFollowsMatrixAndRange) {
  Texture t;
  ASSERT_TRUE(t.fromBgr(cv::Mat3b(2, 2, cv::Vec3b(40, 200, 90))).ok());  // B, G, R
  const double b = 40, g = 200, r = 90;
  for (const YuvMatrix matrix : {YuvMatrix::Bt601, YuvMatrix::Bt709})
    for (const bool limited : {false, true}) {
      const double kr = matrix == YuvMatrix::Bt601 ? 0.299 : 0.2126;
      const double kb = matrix == YuvMatrix::Bt601 ? 0.114 : 0.0722;
      const double y = kr * r + (1 - kr - kb) * g + kb * b;
      const double cb = (b - y) / (2 * (1 - kb)), cr = (r - y) / (2 * (1 - kr));
      const cv::Vec3b expected =
          limited ? cv::Vec3b(cvRound(16 + 219 * y / 255), cvRound(128 + 224 * cb / 255),
                              cvRound(128 + 224 * cr / 255))
                  : cv::Vec3b(cvRound(y), cvRound(128 + cb), cvRound(128 + cr));
      EXPECT_EQ(t.yuv(matrix, limited)(1, 1), expected) << int(matrix) << limited;
    }
}

TEST(Compositor, ContractAtFullShadingWeightForEveryFormat) {
  for (const PixelFormat f : kAllFormats) checkContract(f, 1.0, YuvMatrix::Bt601, true);
}

TEST(Compositor, ContractAtZeroShadingWeightForEveryFormat) {
  for (const PixelFormat f : kAllFormats) checkContract(f, 0.0, YuvMatrix::Bt601, true);
}

TEST(Compositor, YuvFormatsUseTheFrameColorimetry) {
  for (const PixelFormat f : {PixelFormat::I420, PixelFormat::NV12, PixelFormat::YUY2}) {
    checkContract(f, 1.0, YuvMatrix::Bt709, false);
    checkContract(f, 0.0, YuvMatrix::Bt709, false);
  }
}

TEST(Compositor, PartialCoverageFollowsEquation12) {
  const double m = 0.6;
  for (const PixelFormat f : {PixelFormat::I420, PixelFormat::NV12, PixelFormat::YUY2}) {
    SCOPED_TRACE(toString(f));
    OwnedFrame frame(f, 40, 30, 11);
    const OwnedFrame before = frame;
    Texture texture;
    ASSERT_TRUE(texture.fromBgr(randomTexture({24, 20}, 5, false)).ok());
    UvMap map = blockMap({0, 0, 40, 30}, {{0, 0, 40, 30}});
    const uint8_t levels[] = {255, 128, 37, 200};
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 40; ++x) map.coverage(y, x) = levels[(x / 3 + y) % 4];
    FrameView view = frame.view();
    Compositor().composite(map, texture, TextureWrap::Repeat, m, view);
    const cv::Mat3b& yuv = texture.yuv(YuvMatrix::Bt601, true);
    for (const cv::Point p : {cv::Point(1, 1), cv::Point(7, 3), cv::Point(22, 17),
                              cv::Point(39, 29), cv::Point(13, 8), cv::Point(30, 2)}) {
      const size_t o = frame.pixel(p.x, p.y);
      const double yi = before.planes[0][o], yt = yuv(p.y / 2, p.x / 2)[0];
      const double alpha = map.coverage(p.y, p.x) / 255.0;
      const double expected = yi + alpha * (m * yt + (1 - m) * yi - yi);  // eq. 12, blended
      EXPECT_NEAR(frame.planes[0][o], expected, 1.0) << p;
    }
    // Chroma: eq. 10-11 blended by the block's mean coverage.
    const int sy = frame.chromaSy();
    for (const cv::Point c :
         {cv::Point(0, 0), cv::Point(5, 3), cv::Point(11, 9), cv::Point(19, 7)}) {
      int sum = 0;
      for (int y = c.y * sy; y < c.y * sy + sy; ++y)
        for (int x = 2 * c.x; x < 2 * c.x + 2; ++x) sum += map.coverage(y, x);
      const double alpha = ((sum + sy) / (2 * sy)) / 255.0;
      for (int k = 0; k < 2; ++k) {
        const auto [plane, o] = frame.chroma(c.x, c.y, k);
        const double ci = before.planes[plane][o], ct = yuv(c.y * sy / 2, c.x)[1 + k];
        EXPECT_NEAR(frame.planes[plane][o], ci + alpha * (ct - ci), 1.0) << c << " " << k;
      }
    }
  }
}

TEST(Compositor, BoxReachingOutsideTheFrameIsClipped) {
  for (const PixelFormat f : {PixelFormat::BGRA, PixelFormat::I420}) {
    SCOPED_TRACE(toString(f));
    OwnedFrame frame(f, 21, 11, 4);
    const OwnedFrame before = frame;
    Texture texture;
    ASSERT_TRUE(texture.fromBgr(cv::Mat3b(4, 4, cv::Vec3b(30, 160, 90))).ok());
    const UvMap map = blockMap({-5, -3, 40, 20}, {{-5, -3, 40, 20}});
    FrameView view = frame.view();
    Compositor().composite(map, texture, TextureWrap::Repeat, 1.0, view);
    const cv::Vec3b& yuv = texture.yuv(YuvMatrix::Bt601, true)(0, 0);
    for (int y = 0; y < 11; ++y)
      for (int x = 0; x < 21; ++x) {
        const uint8_t* p = &frame.planes[0][frame.pixel(x, y)];
        if (f == PixelFormat::BGRA) {
          ASSERT_EQ(cv::Vec3b(p[0], p[1], p[2]), cv::Vec3b(30, 160, 90)) << x << "," << y;
          ASSERT_EQ(p[3], before.planes[0][frame.pixel(x, y) + 3]);
        } else {
          ASSERT_EQ(p[0], yuv[0]) << x << "," << y;
        }
      }
    if (f == PixelFormat::I420)
      for (int c = 0; c < 2; ++c)
        for (int cy = 0; cy < 6; ++cy)
          for (int cx = 0; cx < 11; ++cx) {
            const auto [plane, o] = frame.chroma(cx, cy, c);
            ASSERT_EQ(frame.planes[plane][o], yuv[1 + c]) << cx << "," << cy;
          }
    // Row padding stays as it was.
    for (int y = 0; y < 11; ++y)
      for (int o = 21 * bytesPerPixel(f); o < frame.strides[0]; ++o)
        ASSERT_EQ(frame.planes[0][y * frame.strides[0] + o],
                  before.planes[0][y * frame.strides[0] + o]);
  }
}

// One row of pixels with given u (v = 1.0) on a 4 x 3 texture of distinct colours.
std::vector<cv::Vec3b> sampleRow(const std::vector<float>& us, TextureWrap wrap,
                                 const cv::Mat3b& tex) {
  Texture texture;
  EXPECT_TRUE(texture.fromBgr(tex).ok());
  const int n = static_cast<int>(us.size());
  cv::Mat3b image(1, n, cv::Vec3b(0, 0, 0));
  UvMap map;
  map.box = {0, 0, n, 1};
  map.uv.create(1, n);
  map.coverage = cv::Mat1b(1, n, uint8_t{255});
  for (int i = 0; i < n; ++i) map.uv(0, i) = cv::Vec2f(us[i], 1.f);
  FrameView view;
  view.format = PixelFormat::BGR, view.width = n, view.height = 1;
  view.data[0] = image.data, view.stride[0] = static_cast<int>(image.step[0]);
  Compositor().composite(map, texture, wrap, 1.0, view);
  return std::vector<cv::Vec3b>(image.begin(), image.end());
}

TEST(Compositor, WrapModesFarOutside) {
  cv::Mat3b tex(3, 4);
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 3; ++y) tex(y, x) = cv::Vec3b(40 * x + 20, 60 * y + 10, 200 - 30 * x);
  const float W = 4.f;
  const std::vector<float> us = {-3.25f * W, 7.5f * W, 40000.f * W + 1.f, -40001.f * W + 2.f};
  const auto repeat = sampleRow(us, TextureWrap::Repeat, tex);
  EXPECT_EQ(repeat[0], tex(1, 3));  // -13 = 3 mod 4
  EXPECT_EQ(repeat[1], tex(1, 2));  // 30 = 2 mod 4
  EXPECT_EQ(repeat[2], tex(1, 1));
  EXPECT_EQ(repeat[3], tex(1, 2));
  const auto mirror = sampleRow(us, TextureWrap::Mirror, tex);
  EXPECT_EQ(mirror[0], tex(1, 3));  // -13 = 3 mod 8
  EXPECT_EQ(mirror[1], tex(1, 1));  // 30 = 6 mod 8 -> reflected 1
  EXPECT_EQ(mirror[2], tex(1, 1));
  EXPECT_EQ(mirror[3], tex(1, 1));  // -160002 = 6 mod 8 -> reflected 1
  const auto clamp = sampleRow(us, TextureWrap::Clamp, tex);
  EXPECT_EQ(clamp[0], tex(1, 0));
  EXPECT_EQ(clamp[1], tex(1, 3));
  EXPECT_EQ(clamp[2], tex(1, 3));
  EXPECT_EQ(clamp[3], tex(1, 0));
}

TEST(Compositor, SeamsInterpolateAcrossTheWrap) {
  cv::Mat3b tex(3, 4);
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 3; ++y) tex(y, x) = cv::Vec3b(40 * x + 20, 60 * y + 10, 200 - 30 * x);
  auto mean = [&](int a, int b) {
    cv::Vec3b r;
    for (int c = 0; c < 3; ++c) r[c] = static_cast<uint8_t>((tex(1, a)[c] + tex(1, b)[c] + 1) / 2);
    return r;
  };
  auto near = [](cv::Vec3b a, cv::Vec3b b) {
    return std::abs(a[0] - b[0]) <= 1 && std::abs(a[1] - b[1]) <= 1 && std::abs(a[2] - b[2]) <= 1;
  };
  const auto repeat = sampleRow({3.5f, -0.5f, 7.5f}, TextureWrap::Repeat, tex);
  for (const cv::Vec3b& p : repeat) EXPECT_TRUE(near(p, mean(3, 0))) << p << " vs " << mean(3, 0);
  const auto mirror = sampleRow({3.5f, -0.5f, 7.5f}, TextureWrap::Mirror, tex);
  EXPECT_EQ(mirror[0], tex(1, 3));
  EXPECT_EQ(mirror[1], tex(1, 0));
  EXPECT_EQ(mirror[2], tex(1, 0));
  const auto clamp = sampleRow({3.5f, -0.5f, 1.5f}, TextureWrap::Clamp, tex);
  EXPECT_EQ(clamp[0], tex(1, 3));
  EXPECT_EQ(clamp[1], tex(1, 0));
  EXPECT_TRUE(near(clamp[2], mean(1, 2)));
}

// ---- UvWarper ----

// A key map over `box` with a smooth non-linear uv and a feathered disc of coverage.
UvMap smoothKeyMap(cv::Rect box) {
  UvMap map;
  map.box = box;
  map.uv.create(box.size());
  map.coverage.create(box.size());
  const cv::Point2f c(box.x + box.width / 2.f, box.y + box.height / 2.f);
  for (int y = 0; y < box.height; ++y)
    for (int x = 0; x < box.width; ++x) {
      const float fx = static_cast<float>(box.x + x), fy = static_cast<float>(box.y + y);
      map.uv(y, x) = cv::Vec2f(1.3f * fx + 0.01f * fy * fy, 0.02f * fx * fy - 0.7f * fy + 5.f);
      const float d = std::hypot(fx - c.x, fy - c.y);
      map.coverage(y, x) = cv::saturate_cast<uint8_t>((box.height * 0.45f - d) * 40.f);
    }
  return map;
}

struct GridMesh {
  std::vector<cv::Point2f> nodes;
  std::vector<cv::Vec3i> triangles;
};

GridMesh gridMesh(cv::Point2f origin, int nx, int ny, float spacing) {
  GridMesh m;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      m.nodes.emplace_back(origin.x + i * spacing, origin.y + j * spacing);
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const int a = j * nx + i, b = a + 1, c = a + nx, d = c + 1;
      m.triangles.push_back({a, b, c});
      m.triangles.push_back({b, d, c});
    }
  return m;
}

TEST(UvWarper, IdentityReproducesTheKeyMap) {
  const UvMap key = smoothKeyMap({10, 8, 70, 60});
  const GridMesh mesh = gridMesh({12.f, 10.f}, 6, 5, 13.f);  // spans 12..77 x 10..62
  UvWarper warper;
  UvMap out;
  warper.warp(key, mesh.nodes, mesh.nodes, mesh.triangles, {100, 80}, out);
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.box, cv::Rect(11, 9, 68, 55));
  int compared = 0;
  for (int y = 10; y <= 62; ++y)
    for (int x = 12; x <= 77; ++x) {
      const cv::Vec2f a = out.uv(y - out.box.y, x - out.box.x), b = key.uv(y - 8, x - 10);
      ASSERT_NEAR(a[0], b[0], 1e-3f * (1 + std::abs(b[0]))) << x << "," << y;
      ASSERT_NEAR(a[1], b[1], 1e-3f * (1 + std::abs(b[1]))) << x << "," << y;
      ASSERT_EQ(out.coverage(y - out.box.y, x - out.box.x), key.coverage(y - 8, x - 10));
      ++compared;
    }
  EXPECT_EQ(compared, 53 * 66);

  // The key map may also be the output.
  UvMap same;
  same.box = key.box, same.uv = key.uv.clone(), same.coverage = key.coverage.clone();
  warper.warp(same, mesh.nodes, mesh.nodes, mesh.triangles, {100, 80}, same);
  ASSERT_EQ(same.box, out.box);
  EXPECT_EQ(cv::norm(same.uv, out.uv, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(same.coverage, out.coverage, cv::NORM_INF), 0.0);
}

TEST(UvWarper, TranslationShiftsTheMap) {
  const UvMap key = smoothKeyMap({10, 8, 70, 60});
  const GridMesh mesh = gridMesh({12.f, 10.f}, 6, 5, 13.f);
  const cv::Point shift(7, -4);
  std::vector<cv::Point2f> moved = mesh.nodes;
  for (auto& p : moved) p += cv::Point2f(shift);
  UvWarper warper;
  UvMap out;
  warper.warp(key, mesh.nodes, moved, mesh.triangles, {100, 80}, out);
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.box, cv::Rect(11 + shift.x, 9 + shift.y, 68, 55));
  for (int y = 10; y <= 62; ++y)
    for (int x = 12; x <= 77; ++x) {
      const cv::Point p(x + shift.x, y + shift.y);
      const cv::Vec2f a = out.uv(p.y - out.box.y, p.x - out.box.x), b = key.uv(y - 8, x - 10);
      ASSERT_NEAR(a[0], b[0], 1e-3f * (1 + std::abs(b[0]))) << p;
      ASSERT_NEAR(a[1], b[1], 1e-3f * (1 + std::abs(b[1]))) << p;
      ASSERT_EQ(out.coverage(p.y - out.box.y, p.x - out.box.x), key.coverage(y - 8, x - 10));
    }
}

// Key uv affine in the key position: bilinear lookups reproduce it exactly.
cv::Vec2f linearUv(cv::Point2f q) {
  return {0.5f * q.x + 0.2f * q.y + 3.f, -0.1f * q.x + 0.8f * q.y - 5.f};
}

UvMap linearKeyMap(cv::Rect box) {
  UvMap map;
  map.box = box;
  map.uv.create(box.size());
  map.coverage = cv::Mat1b(box.size(), uint8_t{255});
  for (int y = 0; y < box.height; ++y)
    for (int x = 0; x < box.width; ++x)
      map.uv(y, x) =
          linearUv(cv::Point2f(static_cast<float>(box.x + x), static_cast<float>(box.y + y)));
  return map;
}

TEST(UvWarper, AffineMotionMapsUvAnalytically) {
  const UvMap key = linearKeyMap({0, 0, 64, 64});
  const std::vector<cv::Point2f> keyNodes = {{10, 10}, {50, 10}, {50, 40}, {10, 40}};
  const std::vector<cv::Vec3i> tris = {{0, 1, 2}, {0, 2, 3}};
  // Current = M * key + t: rotation by 20 degrees, scale 1.1, shift (30, 12).
  const double a = 20.0 * CV_PI / 180.0, s = 1.1;
  const cv::Matx22d M(s * std::cos(a), -s * std::sin(a), s * std::sin(a), s * std::cos(a));
  const cv::Vec2d t(30, 12);
  std::vector<cv::Point2f> cur;
  for (const auto& q : keyNodes) {
    const cv::Vec2d p = M * cv::Vec2d(q.x, q.y) + t;
    cur.emplace_back(static_cast<float>(p[0]), static_cast<float>(p[1]));
  }
  UvWarper warper;
  UvMap out;
  // A larger box first, so that this frame's output reuses that allocation as a smaller view.
  std::vector<cv::Point2f> larger = cur;
  for (auto& p : larger) p = (p - cur[0]) * 1.4f + cur[0];
  warper.warp(key, keyNodes, larger, tris, {120, 100}, out);
  const cv::Size firstBox = out.box.size();
  warper.warp(key, keyNodes, cur, tris, {120, 100}, out);
  ASSERT_FALSE(out.empty());
  EXPECT_LT(out.box.area(), firstBox.area());
  const cv::Matx22d Minv = M.inv();
  int inside = 0, outside = 0;
  for (int y = 0; y < out.box.height; ++y)
    for (int x = 0; x < out.box.width; ++x) {
      const cv::Point2f p(static_cast<float>(out.box.x + x), static_cast<float>(out.box.y + y));
      const double inset = cv::pointPolygonTest(cur, p, true);
      // The edge band, covered either way: within 2 px of a triangle along a row the key's
      // coverage (full everywhere here) is kept, for the outline's sliver beyond the mesh.
      if (inset > -3.5 && inset < 1.0) continue;
      const cv::Vec2d q = Minv * (cv::Vec2d(p.x, p.y) - t);
      if (q[0] < 0 || q[1] < 0 || q[0] > 63 || q[1] > 63) continue;  // beyond the key map
      const cv::Vec2f expected =
          linearUv(cv::Point2f(static_cast<float>(q[0]), static_cast<float>(q[1])));
      // Inside: the key uv at A p. Outside: extrapolated by a neighbouring triangle (here every
      // triangle has the same affine map), with coverage 0.
      ASSERT_NEAR(out.uv(y, x)[0], expected[0], 2e-3) << p;
      ASSERT_NEAR(out.uv(y, x)[1], expected[1], 2e-3) << p;
      ASSERT_EQ(out.coverage(y, x), inset > 0 ? 255 : 0) << p;
      inside += inset > 0;
      outside += inset < 0;
    }
  EXPECT_GT(outside, 500);
  EXPECT_GT(inside, 1000);
}

TEST(UvWarper, FlippedTriangleIsSkipped) {
  const UvMap key = linearKeyMap({0, 0, 64, 64});
  const std::vector<cv::Point2f> keyNodes = {{10, 10}, {50, 10}, {50, 40}, {10, 40}};
  const std::vector<cv::Vec3i> tris = {{0, 1, 2}, {0, 2, 3}};
  std::vector<cv::Point2f> cur = keyNodes;
  cur[3] = {60, 5};  // triangle (0, 2, 3) turns clockwise
  UvWarper warper;
  UvMap out;
  warper.warp(key, keyNodes, cur, tris, {100, 100}, out);
  ASSERT_FALSE(out.empty());
  auto covAt = [&](int x, int y) { return out.coverage(y - out.box.y, x - out.box.x); };
  EXPECT_EQ(covAt(40, 18), 255);  // inside the valid triangle
  EXPECT_EQ(covAt(55, 10), 0);    // inside the flipped one only
  EXPECT_EQ(covAt(57, 8), 0);
  // Uv there is still extrapolated from a valid triangle, never garbage.
  EXPECT_TRUE(std::isfinite(out.uv(10 - out.box.y, 55 - out.box.x)[0]));

  // A mesh of only flipped triangles draws nothing.
  std::vector<cv::Point2f> mirrored = keyNodes;
  for (auto& p : mirrored) p.x = 100.f - p.x;
  warper.warp(key, keyNodes, mirrored, tris, {100, 100}, out);
  EXPECT_TRUE(out.empty() || cv::countNonZero(out.coverage) == 0);
}

// ---- FrameLuma ----

TEST(FrameLuma, LumaOfEveryFormat) {
  for (const PixelFormat f : kAllFormats) {
    SCOPED_TRACE(toString(f));
    OwnedFrame frame(f, 38, 21, 5);
    const FrameView view = frame.view();
    cv::Mat1b scratch;
    const cv::Mat1b luma = FrameLuma::luma(view, scratch);
    ASSERT_EQ(luma.size(), cv::Size(38, 21));
    if (f == PixelFormat::I420 || f == PixelFormat::NV12 || f == PixelFormat::GRAY8) {
      EXPECT_EQ(luma.data, view.data[0]);  // a view, not a copy
      EXPECT_EQ(luma.step[0], static_cast<size_t>(view.stride[0]));
    }
    for (int y = 0; y < 21; ++y)
      for (int x = 0; x < 38; ++x) {
        const uint8_t* p = &frame.planes[0][frame.pixel(x, y)];
        int expected = p[0];
        if (isRgb(f)) {
          const int ob = rgbOrder(f) ? 2 : 0, orr = rgbOrder(f) ? 0 : 2;
          expected = lumaBt601(p[orr], p[1], p[ob]);
        }
        ASSERT_NEAR(luma(y, x), expected, isRgb(f) ? 1 : 0) << x << "," << y;
      }
  }
}

TEST(FrameLuma, ToBgrOfEveryFormat) {
  const cv::Mat3b source = randomTexture({38, 22}, 9, false);
  for (const PixelFormat f : kAllFormats) {
    SCOPED_TRACE(toString(f));
    OwnedFrame frame(f, 38, 22, 5);
    cv::Mat3b expected;
    if (isYuv(f)) {
      // Fill the padded planes from OpenCV's own I420 conversion of `source`.
      cv::Mat i420;
      cv::cvtColor(source, i420, cv::COLOR_BGR2YUV_I420);
      const uint8_t* u = i420.ptr(22);
      const uint8_t* v = u + 19 * 11;
      for (int y = 0; y < 22; ++y)
        for (int x = 0; x < 38; ++x) frame.planes[0][frame.pixel(x, y)] = i420.at<uint8_t>(y, x);
      for (int cy = 0; cy < (f == PixelFormat::YUY2 ? 22 : 11); ++cy)
        for (int cx = 0; cx < 19; ++cx) {
          const int sy = f == PixelFormat::YUY2 ? cy / 2 : cy;
          const auto cb = frame.chroma(cx, cy, 0), cr = frame.chroma(cx, cy, 1);
          frame.planes[cb.first][cb.second] = u[sy * 19 + cx];
          frame.planes[cr.first][cr.second] = v[sy * 19 + cx];
        }
      cv::cvtColor(i420, expected, cv::COLOR_YUV2BGR_I420);
    } else if (f == PixelFormat::GRAY8) {
      expected.create(22, 38);
      for (int y = 0; y < 22; ++y)
        for (int x = 0; x < 38; ++x) {
          const uint8_t g = frame.planes[0][frame.pixel(x, y)];
          expected(y, x) = cv::Vec3b(g, g, g);
        }
    } else {
      expected.create(22, 38);
      for (int y = 0; y < 22; ++y)
        for (int x = 0; x < 38; ++x) {
          const uint8_t* p = &frame.planes[0][frame.pixel(x, y)];
          expected(y, x) = rgbOrder(f) ? cv::Vec3b(p[2], p[1], p[0]) : cv::Vec3b(p[0], p[1], p[2]);
        }
    }
    const cv::Mat3b bgr = FrameLuma::toBgr(frame.view());
    ASSERT_EQ(bgr.size(), cv::Size(38, 22));
    cv::Mat diff;
    cv::absdiff(bgr, expected, diff);
    double worst = 0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
    // YUY2 carries chroma on every row (here duplicated), so it matches I420 up to rounding.
    EXPECT_LE(worst, f == PixelFormat::YUY2 ? 2 : 0);
  }
}

TEST(FrameLuma, ToBgrHandlesOddSizes) {
  OwnedFrame frame(PixelFormat::I420, 37, 29, 2);
  const cv::Mat3b bgr = FrameLuma::toBgr(frame.view());
  EXPECT_EQ(bgr.size(), cv::Size(37, 29));
  OwnedFrame nv12(PixelFormat::NV12, 37, 29, 2);
  EXPECT_EQ(FrameLuma::toBgr(nv12.view()).size(), cv::Size(37, 29));
}

TEST(FrameLuma, PlaneHeaders) {
  OwnedFrame frame(PixelFormat::I420, 37, 29, 1);
  const FrameView view = frame.view();
  const cv::Mat u = FrameLuma::plane(view, 1);
  EXPECT_EQ(u.size(), cv::Size(19, 15));
  EXPECT_EQ(u.step[0], static_cast<size_t>(frame.strides[1]));
  EXPECT_EQ(u.data, view.data[1]);
  OwnedFrame nv12(PixelFormat::NV12, 37, 29, 1);
  const cv::Mat uv = FrameLuma::plane(nv12.view(), 1);
  EXPECT_EQ(uv.type(), CV_8UC2);
  EXPECT_EQ(uv.size(), cv::Size(19, 15));
  OwnedFrame bgrx(PixelFormat::BGRx, 37, 29, 1);
  EXPECT_EQ(FrameLuma::plane(bgrx.view(), 0).type(), CV_8UC4);
  EXPECT_TRUE(FrameLuma::plane(bgrx.view(), 1).empty());
}

// The overlay draws the visibility band's outline in yellow, only along the band, in frame
// coordinates (box offset and cell scale applied).
TEST(DebugOverlay, DrawsTheBandOutline) {
  cv::Mat3b image(120, 160, cv::Vec3b(40, 40, 40));
  FrameView frame;
  frame.format = PixelFormat::BGR;
  frame.width = image.cols;
  frame.height = image.rows;
  frame.data[0] = image.data;
  frame.stride[0] = static_cast<int>(image.step[0]);
  // 4 px cells from frame pixel (20, 10): a band of cells 3..12 x 3..12 with a T_F hole 5..10.
  cv::Mat1b labels(20, 25, uint8_t{0});
  labels(cv::Rect(3, 3, 10, 10)).setTo(128);
  labels(cv::Rect(5, 5, 6, 6)).setTo(255);
  DebugOverlay::drawBand(frame, labels, cv::Rect(20, 10, 100, 80), 4);
  const cv::Vec3b yellow(0, 255, 255);
  int drawn = 0, stray = 0;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      if (image(y, x) != yellow) continue;
      ++drawn;
      // The band spans frame pixels 32..83 x 22..73 (cells 3..12 at 4 px from (20, 10)).
      stray += x < 31 || x > 84 || y < 21 || y > 74;
    }
  EXPECT_GT(drawn, 4 * 40);  // the outer and the inner outline, ~40 px per side
  EXPECT_EQ(stray, 0);
  // Nothing is drawn in the middle of the T_F hole or far outside.
  EXPECT_NE(image(48, 58), yellow);
  EXPECT_NE(image(5, 5), yellow);
}

}  // namespace
}  // namespace retexture
