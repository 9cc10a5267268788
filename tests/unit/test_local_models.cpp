// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests for the local colour windows (Video SnapCut) and the visibility stage that cuts with
// them.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "mesh/mesh.hpp"
#include "mesh/mesh_builder.hpp"
#include "moving_square.hpp"
#include "visibility/band_cut.hpp"
#include "visibility/color_model.hpp"
#include "visibility/frame_colour.hpp"
#include "visibility/local_models.hpp"
#include "visibility/visibility_stage.hpp"

namespace retexture {
namespace {

const cv::Size kFrame(320, 240);
const cv::Rect kShirt(100, 50, 120, 100);  // the region: white, bottom edge at y = 150
const cv::Vec3b kWhite(232, 234, 236), kWall(170, 120, 80);

// White shirt on a bluish wall; below it a white table (the shirt's colours) whose top edge is
// at tableTop, spanning the shirt's lower edge only. Noise +-12 levels, seeded per frame.
cv::Mat3b scene(int tableTop, uint64_t seed) {
  cv::Mat3b image(kFrame);
  const cv::Rect table(110, tableTop, 100, kFrame.height - tableTop);
  cv::RNG rng(seed);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const bool white = kShirt.contains({x, y}) || table.contains({x, y});
      const cv::Vec3b base = white ? kWhite : kWall;
      for (int c = 0; c < 3; ++c)
        image(y, x)[c] = cv::saturate_cast<uint8_t>(base[c] + rng.uniform(-12, 13));
    }
  }
  return image;
}

cv::Mat1b shirtMask() {
  cv::Mat1b m = cv::Mat1b::zeros(kFrame);
  m(kShirt).setTo(255);
  return m;
}

cv::Mat1b coverage(const std::vector<cv::Point2f>& positions, const Mesh& mesh) {
  cv::Mat1b m = cv::Mat1b::zeros(kFrame);
  for (const cv::Vec3i& t : mesh.triangles) {
    const cv::Point p[3] = {positions[t[0]], positions[t[1]], positions[t[2]]};
    cv::fillConvexPoly(m, p, 3, 255);
  }
  return m;
}

double iou(const cv::Mat1b& a, const cv::Mat1b& b) {
  return double(cv::countNonZero(a & b)) / std::max(1, cv::countNonZero(a | b));
}

// The worst outline IoU of the visibility stage over 20 frames in which the table rises from
// 6 px below the shirt to touch it (frame 6) and stays; the shirt holds still, so the tracked
// positions are the stage's own.
double worstIou(int window) {
  VisibilityOptions options;
  options.window = window;
  VisibilityStage stage(options);
  const cv::Mat3b key = scene(156, 1);
  EXPECT_TRUE(stage.learn(bgrView(key), shirtMask()));
  Mesh mesh;
  EXPECT_TRUE(MeshBuilder(MeshOptions{}).build(cv::Mat1b(kFrame, 128), shirtMask(), mesh));
  std::vector<cv::Point2f> positions = mesh.positions;
  double worst = 1.0;
  int refused = 0;
  for (int frame = 1; frame <= 20; ++frame) {
    const cv::Mat3b image = scene(std::max(150, 156 - frame), 100 + frame);
    VisibilityReport report;
    const Status st = stage.update(bgrView(image), mesh, positions, report);
    if (window > 0) {
      EXPECT_GT(report.windows, 8);
      EXPECT_LT(report.separabilityMin, 0.8f);    // the windows that see the table
      EXPECT_GT(report.separabilityMean, 0.85f);  // the others see the wall
    }
    // The local models never refuse a frame; the global one may (its area rule), and then
    // keeps the tracked mesh, which is what it draws.
    if (window > 0) {
      EXPECT_TRUE(st) << "frame " << frame << ": " << st.message();
    }
    if (!st) ++refused;
    worst = std::min(worst, iou(coverage(positions, mesh), shirtMask()));
  }
  std::printf("window %d: %d of 20 frames refused\n", window, refused);
  return worst;
}

TEST(LocalModels, HoldTheOutlineOnAWhiteTableThatAGlobalModelFloods) {
  const double local = worstIou(48);
  const double global = worstIou(0);
  EXPECT_GE(local, 0.97);
  EXPECT_LT(global, local - 0.05);
  std::printf("worst IoU: local %.3f, global %.3f\n", local, global);
}

// Key-frame colour crop of `image` (as the stage makes it) and the models learnt from it.
LocalModels learnt(const cv::Mat3b& image, int window) {
  cv::Mat3b colour;
  EXPECT_TRUE(FrameColour::crop(bgrView(image), cv::Rect(cv::Point(), kFrame), colour));
  LocalModels models;
  LocalModelsOptions options;
  options.window = window;
  EXPECT_TRUE(models.learn(colour, {0, 0}, shirtMask(), options));
  return models;
}

TEST(LocalModels, SeparabilityIsHighOnDistinctColoursAndLowOnLookalikes) {
  // The table 6 px below the shirt: the windows on its lower edge see white on both sides.
  const LocalModels models = learnt(scene(156, 3), 48);
  ASSERT_GT(models.windows().size(), 8u);
  int lookalike = 0, distinct = 0;
  for (const LocalWindow& w : models.windows()) {
    const bool onTable = w.key.y >= kShirt.br().y - 4 && w.key.x >= 130 && w.key.x <= 190;
    const bool farFromTable = w.key.y < kShirt.y + 40;
    if (onTable) {
      ++lookalike;
      EXPECT_LT(w.separability, 0.75f) << w.key;
      EXPECT_NEAR(w.sigma, 2.f, 0.01f) << w.key;  // follows the tracked shape
    }
    if (farFromTable) {
      ++distinct;
      EXPECT_GT(w.separability, 0.95f) << w.key;
      EXPECT_GT(w.sigma, 20.f) << w.key;  // follows the colours
    }
  }
  EXPECT_GT(lookalike, 0);
  EXPECT_GT(distinct, 2);
  EXPECT_GT(models.separabilityMean(), models.separabilityMin());
}

TEST(LocalModels, WindowZeroIsOffAndBadOptionsAreRefused) {
  EXPECT_TRUE(learnt(scene(156, 3), 0).empty());
  LocalModelsOptions bad;
  bad.window = -1;
  EXPECT_FALSE(bad.check());
  bad.window = 48;
  bad.fCutoff = 1.0;
  EXPECT_FALSE(bad.check());
}

TEST(LocalModels, ProbabilityFollowsTheWindowsAndTheMesh) {
  // Without the table, every window separates: the probability is high on the shirt's side of
  // the band and low on the wall's, and the windows move with the mesh.
  const cv::Mat3b image = scene(kFrame.height, 5);
  LocalModels models = learnt(image, 48);
  Mesh mesh;
  ASSERT_TRUE(MeshBuilder(MeshOptions{}).build(cv::Mat1b(kFrame, 128), shirtMask(), mesh));
  std::vector<cv::Point2f> moved = mesh.positions;
  for (cv::Point2f& p : moved) p += cv::Point2f(3.f, 0.f);
  models.place(mesh, moved);
  for (const LocalWindow& w : models.windows()) EXPECT_NEAR(w.centre.x - w.key.x, 3.f, 1e-3f);
  // The same scene shifted right by 3 px, as the moved mesh says.
  cv::Mat3b shifted(kFrame, kWall);
  image(cv::Rect(0, 0, kFrame.width - 3, kFrame.height))
      .copyTo(shifted(cv::Rect(3, 0, kFrame.width - 3, kFrame.height)));
  Trimap trimap;
  TrimapOptions to;
  to.scale = 4;
  ASSERT_TRUE(trimap.build(moved, mesh.triangles, kFrame, to));
  cv::Mat3b colour;
  ASSERT_TRUE(FrameColour::crop(bgrView(shifted), trimap.box, colour));
  cv::Mat1b meshMask = coverage(moved, mesh)(trimap.box).clone();
  cv::Mat1w p;
  models.probability(trimap, moved, mesh.triangles, colour, meshMask, p);
  ASSERT_EQ(p.size(), trimap.box.size());
  const cv::Rect truth = kShirt + cv::Point(3, 0);
  int checked = 0, wrong = 0, none = 0;
  for (int y = 0; y < p.rows; ++y) {
    for (int x = 0; x < p.cols; ++x) {
      const cv::Point f = cv::Point(x, y) + trimap.box.tl();
      if (trimap.at(f) != Trimap::kUnknown) {
        EXPECT_EQ(p(y, x), LocalModels::kNone);
        continue;
      }
      if (p(y, x) == LocalModels::kNone) {
        ++none;
        continue;
      }
      const bool in = truth.contains(f);
      const int d = std::min({std::abs(f.x - truth.x), std::abs(f.x - truth.br().x),
                              std::abs(f.y - truth.y), std::abs(f.y - truth.br().y)});
      if (d < 2) continue;  // the noise's own blend at the edge
      ++checked;
      wrong += in != (p(y, x) > LocalModels::kOne / 2);
    }
  }
  EXPECT_GT(checked, 2000);
  EXPECT_LT(wrong, checked / 100);
  EXPECT_LT(none, checked / 20);
}

TEST(LocalModels, ReusedCutWithChangingProbabilitiesEqualsARebuild) {
  // The band holds still while the probabilities change every frame (new noise, a table that
  // rises): the reused graph must update the changed cells' capacities and label as a rebuild.
  const cv::Mat3b key = scene(156, 9);
  LocalModels models = learnt(key, 48);
  cv::Mat3b keyColour;
  ASSERT_TRUE(FrameColour::crop(bgrView(key), cv::Rect(cv::Point(), kFrame), keyColour));
  ColorModel global;
  ASSERT_TRUE(global.learn(keyColour, shirtMask(), ColorModelOptions{}));
  Mesh mesh;
  ASSERT_TRUE(MeshBuilder(MeshOptions{}).build(cv::Mat1b(kFrame, 128), shirtMask(), mesh));
  models.place(mesh, mesh.positions);
  Trimap trimap;
  TrimapOptions to;
  to.scale = 4;
  ASSERT_TRUE(trimap.build(mesh.positions, mesh.triangles, kFrame, to));
  const cv::Mat1b meshMask = coverage(mesh.positions, mesh)(trimap.box).clone();
  BandCutOptions rebuildOptions;
  rebuildOptions.forceRebuild = true;
  BandCut reused, rebuilt(rebuildOptions);
  ASSERT_TRUE(reused.setModel(global));
  ASSERT_TRUE(rebuilt.setModel(global));
  int reuses = 0;
  for (int frame = 0; frame < 8; ++frame) {
    cv::Mat3b colour;
    ASSERT_TRUE(FrameColour::crop(bgrView(scene(156 - frame, 40 + frame)), trimap.box, colour));
    cv::Mat1w p;
    models.probability(trimap, mesh.positions, mesh.triangles, colour, meshMask, p);
    cv::Mat1b a, b;
    BandCutReport ra, rb;
    ASSERT_TRUE(reused.solve(trimap, colour, trimap.box.tl(), a, ra, &p));
    ASSERT_TRUE(rebuilt.solve(trimap, colour, trimap.box.tl(), b, rb, &p));
    EXPECT_EQ(cv::countNonZero(a != b), 0) << "frame " << frame;
    EXPECT_FALSE(rb.reused);
    reuses += ra.reused;
  }
  EXPECT_GE(reuses, 6);
  // A map of the wrong size is refused, not read out of bounds.
  cv::Mat1w small(4, 4, LocalModels::kNone);
  cv::Mat1b region;
  BandCutReport report;
  EXPECT_FALSE(
      reused.solve(trimap, keyColour(trimap.box), trimap.box.tl(), region, report, &small));
}

}  // namespace
}  // namespace retexture
