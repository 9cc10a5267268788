// SPDX-License-Identifier: GPL-3.0-or-later
// OccluderMask and the engine's occluder handling: a blob crossing a textured surface stays
// untouched, the surface around it textured, the mesh under it kept.
#include <gtest/gtest.h>

#include "moving_square.hpp"

#include <cstdio>
#include <ctime>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "grid_mesh.hpp"
#include "retexture/engine.hpp"
#include "tracking/box_pyramid.hpp"
#include "tracking/dense_registrar.hpp"
#include "visibility/occluder_mask.hpp"

namespace retexture {
namespace {

constexpr int kWidth = 320, kHeight = 240;
const cv::Rect kSurface(60, 50, 200, 140);
constexpr int kRadius = 26;

// A blue-green print on a dark background, and a skin-coloured disc with a little grain.
struct BlobScene {
  cv::Mat3b background, surface, skin;

  BlobScene() {
    cv::RNG rng(11);
    background.create(kHeight, kWidth);
    rng.fill(background, cv::RNG::UNIFORM, 0, 255);
    cv::GaussianBlur(background, background, cv::Size(0, 0), 2.0);
    background = background * 0.3 + cv::Scalar(30, 30, 30);
    surface.create(kSurface.size());
    rng.fill(surface, cv::RNG::UNIFORM, 0, 255);
    cv::GaussianBlur(surface, surface, cv::Size(0, 0), 1.5);
    surface = surface * 0.6 + cv::Scalar(110, 90, 10);  // B, G, R: blue-green
    skin.create(kHeight, kWidth);
    rng.fill(skin, cv::RNG::NORMAL, 0, 6);
    skin += cv::Scalar(110, 150, 215);
  }

  cv::Mat1b blobAt(cv::Point centre) const {
    cv::Mat1b m(kHeight, kWidth, uchar(0));
    cv::circle(m, centre, kRadius, 255, cv::FILLED, cv::LINE_8);
    return m;
  }

  cv::Mat3b frame(const cv::Mat1b* blob) const {
    cv::Mat3b f = background.clone();
    surface.copyTo(f(kSurface));
    if (blob) skin.copyTo(f, *blob);
    return f;
  }

  static cv::Mat1b region() {
    cv::Mat1b m(kHeight, kWidth, uchar(0));
    m(kSurface).setTo(255);
    return m;
  }
};

// This thread's CPU time: the machine is shared, wall time measures the neighbours too.
double threadCpuUs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e6 + t.tv_nsec * 1e-3;
}

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

int count(const cv::Mat1b& m) {
  return cv::countNonZero(m);
}

// The tracker's outliers as they come: on 4 px cells, most but not all of the blob's cells, a
// few of the surface's (noise, a fold) too.
cv::Mat1b fakeOutliers(const cv::Mat1b& blob, cv::RNG& rng) {
  cv::Mat1b out(kHeight, kWidth, uchar(0));
  for (int y = 0; y < kHeight; y += 4)
    for (int x = 0; x < kWidth; x += 4) {
      const cv::Rect cell(x, y, 4, 4);
      if (!kSurface.contains(cell.tl())) continue;
      const bool onBlob = blob(y + 2, x + 2) != 0;
      if (rng.uniform(0.0, 1.0) < (onBlob ? 0.55 : 0.04)) out(cell).setTo(255);
    }
  return out;
}

TEST(OccluderMask, CleansTheTrackersOutliersIntoTheOccluder) {
  const BlobScene scene;
  cv::Mat3b key = scene.frame(nullptr);
  OccluderOptions options;
  options.cell = 2;
  OccluderMask occluder(options);
  ASSERT_TRUE(occluder.learn(bgrView(key), BlobScene::region()));
  const Mesh mesh = gridMesh(kSurface, 20);
  const cv::Mat1b region = BlobScene::region();
  cv::RNG rng(3);
  double rawIou = 0, cleanIou = 0;
  int64_t blobPx = 0, blobMissed = 0, surfacePx = 0, surfaceTaken = 0;
  int frames = 0;
  for (int x = 40; x <= 280; x += 12) {
    const cv::Mat1b blob = scene.blobAt({x, 110});
    cv::Mat3b f = scene.frame(&blob);
    const cv::Mat1b outliers = fakeOutliers(blob, rng);
    OccluderReport report;
    ASSERT_TRUE(occluder.update(bgrView(f), mesh.positions, mesh.triangles, outliers,
                                cv::Rect(0, 0, kWidth, kHeight), report));
    cv::Mat1b mask(kHeight, kWidth, uchar(0));
    if (!occluder.empty()) cv::Mat1b(occluder.mask() >= 128).copyTo(mask(occluder.box()));
    mask &= region;  // outside the outline nothing is textured either way
    const cv::Mat1b truth = blob & region;
    if (count(truth) < 200) continue;  // the blob is (nearly) beside the surface
    ++frames;
    EXPECT_TRUE(report.ran) << "x " << x;
    const cv::Mat1b raw = outliers & region;
    rawIou += double(count(raw & truth)) / count(raw | truth);
    cleanIou += double(count(mask & truth)) / count(mask | truth);
    // Textured = coverage * (1 - mask) >= 1/2; a feather width (2 px) around the blob is free.
    cv::Mat1b inner, outer;
    cv::erode(truth, inner, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
    cv::dilate(blob, outer, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
    blobPx += count(truth);
    blobMissed += count(truth & ~mask);
    const cv::Mat1b surface = region & ~outer;
    surfacePx += count(surface);
    surfaceTaken += count(surface & mask);
  }
  ASSERT_GT(frames, 10);
  rawIou /= frames;
  cleanIou /= frames;
  std::printf(
      "IoU with the occluder: raw outliers %.3f, cleaned mask %.3f; occluder textured "
      "%.2f %%, surface untextured %.2f %%\n",
      rawIou, cleanIou, 100.0 * blobMissed / blobPx, 100.0 * surfaceTaken / surfacePx);
  EXPECT_GT(cleanIou, 0.75);  // grown by a px and feathered: the blob's edge is conservative
  EXPECT_GT(cleanIou, rawIou + 0.3);
  EXPECT_LT(double(blobMissed) / blobPx, 0.01);
  EXPECT_LT(double(surfaceTaken) / surfacePx, 0.02);
}

TEST(OccluderMask, CleansTheDenseRegistrarsOutliers) {
  const BlobScene scene;
  const cv::Mat3b key = scene.frame(nullptr);
  cv::Mat1b keyLuma;
  cv::cvtColor(key, keyLuma, cv::COLOR_BGR2GRAY);
  const cv::Mat1b region = BlobScene::region();
  const Mesh mesh = gridMesh(kSurface, 16);
  DenseRegistrar registrar;
  registrar.setKey(keyLuma, region, mesh.positions, mesh.triangles);
  OccluderOptions options;
  options.cell = 2;
  OccluderMask occluder(options);
  ASSERT_TRUE(occluder.learn(bgrView(key), region));
  BoxPyramid pyramid;
  double rawIou = 0, cleanIou = 0;
  int frames = 0;
  const uint8_t* buffer = nullptr;
  for (int i = 0; i < 24; ++i) {
    const bool present = i >= 2;
    const cv::Mat1b blob = scene.blobAt({present ? 50 + 9 * (i - 2) : -100, 115});
    const cv::Mat3b f = scene.frame(&blob);
    cv::Mat1b luma;
    cv::cvtColor(f, luma, cv::COLOR_BGR2GRAY);
    std::vector<cv::Point2f> positions = mesh.positions;
    registrar.buildPyramid(luma, cv::Rect(0, 0, kWidth, kHeight), pyramid);
    ASSERT_TRUE(registrar.run(pyramid, positions).solved);
    const OutlierMap& o = registrar.outliers();
    OccluderReport report;
    ASSERT_TRUE(occluder.update(bgrView(f), positions, mesh.triangles, o.mask, o.box, report));
    const cv::Mat1b truth = blob & region;
    if (!present) {
      EXPECT_LT(o.outliers, 0.01 * o.samples) << "frame " << i;  // the surface alone fits
      EXPECT_TRUE(occluder.empty()) << "frame " << i;
      continue;
    }
    // The map is a view into buffers that are kept: no allocation once warmed up.
    if (i == 6) buffer = o.mask.datastart;
    if (i > 6) {
      EXPECT_EQ(o.mask.datastart, buffer) << "frame " << i;
    }
    if (count(truth) < 400) continue;
    ++frames;
    cv::Mat1b raw(kHeight, kWidth, uchar(0)), mask(kHeight, kWidth, uchar(0));
    const cv::Rect in = o.box & cv::Rect(0, 0, kWidth, kHeight);
    o.mask(in - o.box.tl()).copyTo(raw(in));
    raw &= region;
    if (!occluder.empty()) cv::Mat1b(occluder.mask() >= 128).copyTo(mask(occluder.box()));
    mask &= region;
    rawIou += double(count(raw & truth)) / count(raw | truth);
    cleanIou += double(count(mask & truth)) / count(mask | truth);
  }
  ASSERT_GT(frames, 10);
  rawIou /= frames;
  cleanIou /= frames;
  std::printf("dense registrar's outliers: IoU with the occluder %.3f raw, %.3f cleaned\n", rawIou,
              cleanIou);
  EXPECT_GT(cleanIou, 0.9);
  EXPECT_GT(cleanIou, rawIou + 0.05);
}

// Measures (never asserts) the cost at 1280x720: the scene scaled 4x, the engine's registration
// resolution (finest level 1) and 4 px cells.
TEST(OccluderMask, CostAt720p) {
  const BlobScene scene;
  const cv::Rect crop(0, 120, 1280, 720);
  auto big = [&](const cv::Mat& m, int interpolation) {
    cv::Mat out;
    cv::resize(m, out, cv::Size(), 4, 4, interpolation);
    return out(crop).clone();
  };
  const cv::Mat3b key = big(scene.frame(nullptr), cv::INTER_LINEAR);
  const cv::Mat1b region = big(BlobScene::region(), cv::INTER_NEAREST);
  const cv::Rect surface(kSurface.x * 4, kSurface.y * 4 - crop.y, kSurface.width * 4,
                         kSurface.height * 4);
  const Mesh mesh = gridMesh(surface, 32);
  cv::Mat1b keyLuma;
  cv::cvtColor(key, keyLuma, cv::COLOR_BGR2GRAY);
  RegistrationOptions ro;
  ro.finestLevel = 1;
  DenseRegistrar registrar(ro);
  registrar.setKey(keyLuma, region, mesh.positions, mesh.triangles);
  OccluderMask occluder;  // 4 px cells
  ASSERT_TRUE(occluder.learn(bgrView(key), region));
  BoxPyramid pyramid;
  std::vector<double> usWith, usWithout;  // medians: the machine is shared
  double pxWith = 0;
  int with = 0, without = 0;
  for (int i = 0; i < 30; ++i) {
    const bool present = i >= 10;
    const cv::Mat1b blob = scene.blobAt({present ? 80 + 8 * (i - 10) : -100, 115});
    const cv::Mat3b f = big(scene.frame(&blob), cv::INTER_LINEAR);
    const cv::Mat1b truth = big(blob, cv::INTER_NEAREST) & region;
    cv::Mat1b luma;
    cv::cvtColor(f, luma, cv::COLOR_BGR2GRAY);
    std::vector<cv::Point2f> positions = mesh.positions;
    registrar.buildPyramid(luma, cv::Rect(200, 40, 880, 640), pyramid);
    ASSERT_TRUE(registrar.run(pyramid, positions).solved);
    const OutlierMap& o = registrar.outliers();
    OccluderReport report;
    const double before = threadCpuUs();
    ASSERT_TRUE(occluder.update(bgrView(f), positions, mesh.triangles, o.mask, o.box, report));
    report.us = static_cast<int64_t>(threadCpuUs() - before);
    if (i < 3) continue;  // warming up
    if (present && count(truth) > 0) {
      usWith.push_back(report.us);
      cv::Mat1b mask(f.size(), uchar(0));
      if (!occluder.empty()) cv::Mat1b(occluder.mask() >= 128).copyTo(mask(occluder.box()));
      pxWith += double(count(truth & ~mask)) / count(truth);
      ++with;
    } else if (!present) {
      usWithout.push_back(report.us);
      ++without;
    }
  }
  ASSERT_GT(with, 10);
  ASSERT_GT(without, 5);
  std::printf(
      "occluder mask at 1280x720, median thread CPU: %.3f ms per frame with nothing in front, "
      "%.3f ms with "
      "the blob (%.2f %% of it textured)\n",
      median(usWithout) / 1000.0, median(usWith) / 1000.0, 100.0 * pxWith / with);
  EXPECT_LT(pxWith / with, 0.01);  // the mask is the blob at this scale too
}

TEST(OccluderMask, DoesNothingWithoutOutliers) {
  const BlobScene scene;
  cv::Mat3b key = scene.frame(nullptr);
  OccluderMask occluder;
  ASSERT_TRUE(occluder.learn(bgrView(key), BlobScene::region()));
  const Mesh mesh = gridMesh(kSurface, 20);
  const cv::Mat1b none(kHeight, kWidth, uchar(0));
  OccluderReport report;
  ASSERT_TRUE(occluder.update(bgrView(key), mesh.positions, mesh.triangles, none,
                              cv::Rect(0, 0, kWidth, kHeight), report));
  EXPECT_FALSE(report.ran);
  EXPECT_TRUE(occluder.empty());
  // Outliers whose colour is the surface's (a fold, a misfit): no occluder model, no mask.
  cv::RNG rng(5);
  const cv::Mat1b noise = fakeOutliers(scene.blobAt({160, 110}), rng);
  ASSERT_TRUE(occluder.update(bgrView(key), mesh.positions, mesh.triangles, noise,
                              cv::Rect(0, 0, kWidth, kHeight), report));
  EXPECT_FALSE(report.ran) << report.confidentCells << " of " << report.outlierCells;
  EXPECT_TRUE(occluder.empty());
}

TEST(OccluderMask, MultipliesTheCoverage) {
  const BlobScene scene;
  cv::Mat3b key = scene.frame(nullptr);
  OccluderMask occluder;
  ASSERT_TRUE(occluder.learn(bgrView(key), BlobScene::region()));
  const Mesh mesh = gridMesh(kSurface, 20);
  const cv::Mat1b blob = scene.blobAt({160, 110});
  cv::Mat3b f = scene.frame(&blob);
  cv::RNG rng(9);
  OccluderReport report;
  ASSERT_TRUE(occluder.update(bgrView(f), mesh.positions, mesh.triangles, fakeOutliers(blob, rng),
                              cv::Rect(0, 0, kWidth, kHeight), report));
  ASSERT_FALSE(occluder.empty());
  UvMap map;
  map.box = kSurface;
  map.coverage = cv::Mat1b(kSurface.size(), uchar(255));
  occluder.apply(map);
  EXPECT_EQ(map.coverage(110 - kSurface.y, 160 - kSurface.x), 0);  // the blob's centre
  EXPECT_EQ(map.coverage(5, 5), 255);                              // far from it
  EXPECT_NEAR(report.pixels, count(blob), 0.2 * count(blob));      // grown by a px, feathered
}

// Pixels the engine changed: the flat green texture is far from every colour of the scene.
cv::Mat1b texturedPixels(const cv::Mat3b& in, const cv::Mat3b& out) {
  cv::Mat diff;
  cv::absdiff(out, in, diff);
  cv::Mat1b sum;
  cv::transform(diff, sum, cv::Matx13f(1, 1, 1));
  return sum > 40;
}

// The engine end to end: the dense tracker's own outliers, the composite, the mesh.
class OccluderEngineTest : public ::testing::TestWithParam<bool> {
 protected:
  void SetUp() override {
    dir_ = ::testing::TempDir() + "retexture_occluder_" + (GetParam() ? "vis_" : "novis_");
    cv::imwrite(dir_ + "tex.png", cv::Mat3b(64, 64, cv::Vec3b(0, 255, 0)));  // flat green
    cv::imwrite(dir_ + "mask.png", BlobScene::region());
    config_.texturePath = dir_ + "tex.png";
    config_.regionSource = RegionSource::Mask;
    config_.regionMaskPath = dir_ + "mask.png";
    config_.tracker = TrackerKind::Dense;
    config_.visibility = GetParam();
  }
  std::string dir_;
  EngineConfig config_;
};

TEST_P(OccluderEngineTest, ABlobCrossingTheSurfaceStaysUntouched) {
  const BlobScene scene;
  Engine engine(config_);
  ASSERT_TRUE(engine.valid()) << engine.error().message();
  const cv::Mat1b region = BlobScene::region();
  int64_t blobPx = 0, blobTextured = 0, surfacePx = 0, surfaceBare = 0, maskPx = 0;
  int lastNodes = -1;
  int occluded = 0, interior = 0;
  for (int i = 0; i < 40; ++i) {
    // Frames 0-2: the surface alone; then the blob crosses it from left to right.
    const int x = i < 3 ? -100 : 20 + 8 * (i - 3);
    const cv::Mat1b blob = scene.blobAt({x, 115});
    const auto near = [x](int edge) { return x + kRadius > edge - 16 && x - kRadius < edge + 16; };
    // Inside: the blob lies within the outline, clear of it (once it has crossed the outline,
    // mesh appended onto it goes again when it leaves: only the key frame's mesh stays).
    const bool touchesOutline = near(kSurface.x) || near(kSurface.br().x) ||
                                x - kRadius < kSurface.x || x + kRadius > kSurface.br().x;
    const cv::Mat3b in = scene.frame(&blob);
    cv::Mat3b out = in.clone();
    FrameView v = bgrView(out);
    const FrameStats s = engine.process(v);
    ASSERT_EQ(s.state, EngineState::Tracking) << "frame " << i << ": " << s.message;
    // The mesh under it stays. (Where the blob crosses the outline, the band cut may still move
    // the outline onto it: that is the cut's business, not the occluder's.)
    if (GetParam() && !touchesOutline && i > 0) {
      EXPECT_EQ(s.nodes, lastNodes) << "frame " << i;
      EXPECT_EQ(s.nodesRemoved, 0) << "frame " << i;
      ++interior;
    }
    lastNodes = s.nodes;
    const cv::Mat1b textured = texturedPixels(in, out);
    cv::Mat1b inner, outer;
    cv::erode(blob & region, inner, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
    cv::dilate(blob, outer, cv::getStructuringElement(cv::MORPH_ELLIPSE, {5, 5}));
    cv::Mat1b surface;
    cv::erode(region, surface, cv::getStructuringElement(cv::MORPH_RECT, {7, 7}));
    surface &= ~outer;
    blobPx += count(inner);
    blobTextured += count(inner & textured);
    surfacePx += count(surface);
    surfaceBare += count(surface & ~textured);
    if (count(inner) > 0) {
      ++occluded;
      maskPx += s.occluderPixels;
    }
  }
  ASSERT_GT(occluded, 20);
  if (GetParam()) {
    EXPECT_GT(interior, 10);
  }
  std::printf(
      "visibility %d: occluder textured %.2f %%, surface untextured %.2f %%, mean "
      "occluder px %.0f\n",
      int(GetParam()), 100.0 * blobTextured / blobPx, 100.0 * surfaceBare / surfacePx,
      double(maskPx) / occluded);
  EXPECT_LT(double(blobTextured) / blobPx, 0.01);
  EXPECT_LT(double(surfaceBare) / surfacePx, 0.02);
  EXPECT_GT(maskPx, 0);
}

TEST_P(OccluderEngineTest, OffTexturesTheBlob) {
  // The option is what keeps the blob untouched: without it the blob gets the texture.
  config_.occluderMask = false;
  const BlobScene scene;
  Engine engine(config_);
  ASSERT_TRUE(engine.valid()) << engine.error().message();
  const cv::Mat1b region = BlobScene::region();
  int64_t blobPx = 0, blobTextured = 0;
  for (int i = 0; i < 20; ++i) {
    const cv::Mat1b blob = scene.blobAt({i < 3 ? -100 : 100 + 4 * (i - 3), 115});
    const cv::Mat3b in = scene.frame(&blob);
    cv::Mat3b out = in.clone();
    FrameView v = bgrView(out);
    const FrameStats s = engine.process(v);
    ASSERT_EQ(s.state, EngineState::Tracking) << "frame " << i << ": " << s.message;
    EXPECT_EQ(s.occluderPixels, 0);
    const cv::Mat1b inner = blob & region;
    blobPx += count(inner);
    blobTextured += count(inner & texturedPixels(in, out));
  }
  EXPECT_GT(double(blobTextured) / blobPx, 0.5);
}

INSTANTIATE_TEST_SUITE_P(Visibility, OccluderEngineTest, ::testing::Bool());

}  // namespace
}  // namespace retexture
