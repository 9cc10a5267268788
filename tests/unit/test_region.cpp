// SPDX-License-Identifier: GPL-3.0-or-later
// Unit tests for the region stage: mask files, GrabCut rectangles and colour keys.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "region/color_region.hpp"
#include "region/rect_region.hpp"
#include "region/region_mask.hpp"

namespace retexture {
namespace {

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + name;
}

double iou(const cv::Mat1b& a, const cv::Mat1b& b) {
  const double both = cv::countNonZero((a != 0) & (b != 0));
  const double any = cv::countNonZero((a != 0) | (b != 0));
  return any > 0 ? both / any : 0.0;
}

bool isBinary(const cv::Mat1b& m) {
  return cv::countNonZero((m != 0) & (m != 255)) == 0;
}

cv::Mat1b discMask(cv::Size size, cv::Point centre, int radius) {
  cv::Mat1b m = cv::Mat1b::zeros(size);
  cv::circle(m, centre, radius, 255, cv::FILLED);
  return m;
}

TEST(RegionMaskTest, LoadsAnEightBitPng) {
  const cv::Mat1b disc = discMask({64, 48}, {30, 20}, 12);
  const std::string path = tempPath("region_disc.png");
  ASSERT_TRUE(cv::imwrite(path, disc));
  cv::Mat1b raw;
  const Status status = RegionMask::load(path, raw);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_EQ(raw.size(), disc.size());
  EXPECT_EQ(cv::countNonZero(raw != disc), 0);
}

TEST(RegionMaskTest, LoadsSixteenBitAndColourPngsKeepingNonZero) {
  // A 16-bit mask with value 1 must not vanish in the reduction to 8 bits.
  cv::Mat1w deep = cv::Mat1w::zeros(40, 50);
  deep(cv::Rect(10, 5, 20, 15)) = 1;
  const std::string deepPath = tempPath("region_16bit.png");
  ASSERT_TRUE(cv::imwrite(deepPath, deep));
  cv::Mat1b raw;
  ASSERT_TRUE(RegionMask::load(deepPath, raw).ok());
  EXPECT_EQ(cv::countNonZero(raw), 20 * 15);
  EXPECT_EQ(raw(10, 15), 255);
  EXPECT_EQ(raw(0, 0), 0);

  cv::Mat3b colour = cv::Mat3b::zeros(40, 50);
  colour(cv::Rect(0, 0, 7, 9)) = cv::Vec3b(0, 0, 200);
  const std::string colourPath = tempPath("region_colour.png");
  ASSERT_TRUE(cv::imwrite(colourPath, colour));
  ASSERT_TRUE(RegionMask::load(colourPath, raw).ok());
  EXPECT_EQ(raw.channels(), 1);
  EXPECT_EQ(cv::countNonZero(raw), 7 * 9);
}

TEST(RegionMaskTest, MissingFileErrorNamesThePath) {
  const std::string path = tempPath("no_such_region_mask.png");
  cv::Mat1b raw;
  const Status status = RegionMask::load(path, raw);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("cannot read region mask"), std::string::npos);
  EXPECT_NE(status.message().find(path), std::string::npos) << status.message();
}

TEST(RegionMaskTest, SizeMismatchIsAnErrorNamingBothSizes) {
  const cv::Mat1b raw = discMask({320, 240}, {160, 120}, 50);
  cv::Mat1b region;
  std::string warning;
  const Status status = RegionMask::prepare(raw, {640, 480}, false, region, &warning);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("320x240"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("640x480"), std::string::npos) << status.message();
  EXPECT_TRUE(warning.empty());
}

TEST(RegionMaskTest, SizeMismatchScalesWithAWarningWhenAllowed) {
  cv::Mat1b raw = discMask({320, 240}, {160, 120}, 50);
  raw(cv::Rect(10, 10, 5, 5)) = 7;  // a second, smaller blob: dropped
  cv::Mat1b region;
  std::string warning;
  const Status status = RegionMask::prepare(raw, {640, 480}, true, region, &warning);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_EQ(region.size(), cv::Size(640, 480));
  EXPECT_TRUE(isBinary(region));
  const cv::Mat1b expected = discMask({640, 480}, {320, 240}, 100);
  EXPECT_GT(iou(region, expected), 0.97);
  EXPECT_EQ(region(25, 25), 0);
  EXPECT_NE(warning.find("320x240"), std::string::npos) << warning;
  EXPECT_NE(warning.find("640x480"), std::string::npos) << warning;
}

TEST(RegionMaskTest, MatchingSizeBinarisesWithoutWarning) {
  cv::Mat1b raw = cv::Mat1b::zeros(30, 40);
  raw(cv::Rect(5, 5, 10, 10)) = 1;
  raw(cv::Rect(15, 5, 10, 10)) = 200;
  cv::Mat1b region;
  std::string warning;
  ASSERT_TRUE(RegionMask::prepare(raw, raw.size(), false, region, &warning).ok());
  EXPECT_TRUE(warning.empty());
  EXPECT_TRUE(isBinary(region));
  EXPECT_EQ(cv::countNonZero(region), 200);
  EXPECT_EQ(region(10, 7), 255);
  EXPECT_EQ(region(10, 20), 255);
}

TEST(RegionMaskTest, EmptyMaskIsAnError) {
  cv::Mat1b region;
  Status status = RegionMask::prepare(cv::Mat1b::zeros(48, 64), {64, 48}, false, region);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("empty"), std::string::npos) << status.message();
  status = RegionMask::prepare(cv::Mat1b(), {64, 48}, true, region);
  EXPECT_FALSE(status.ok());
}

TEST(RegionMaskTest, KeepsEveryPartAndDropsSpecksWithAWarning) {
  cv::Mat1b raw = cv::Mat1b::zeros(100, 120);
  cv::circle(raw, {30, 50}, 15, 255, cv::FILLED);  // a second part: kept
  cv::rectangle(raw, cv::Rect(60, 20, 40, 50), 255, cv::FILLED);
  cv::rectangle(raw, cv::Rect(100, 70, 10, 10), 255, cv::FILLED);  // touches only diagonally
  const cv::Mat1b parts = raw.clone();
  raw(5, 5) = 255;                         // brush spatter: 1 px
  raw(cv::Rect(110, 5, 7, 7)).setTo(255);  // 49 px: under the 64 px floor
  cv::Mat1b region;
  std::string warning;
  ASSERT_TRUE(RegionMask::prepare(raw, raw.size(), false, region, &warning).ok());
  EXPECT_EQ(cv::countNonZero(region != parts), 0);
  EXPECT_EQ(region(75, 105), 255);
  EXPECT_EQ(region(50, 30), 255);
  EXPECT_NE(warning.find("dropped 2 specks (50 px)"), std::string::npos) << warning;
  EXPECT_NE(warning.find("kept 2 parts"), std::string::npos) << warning;
  // Nothing dropped: no warning.
  warning.clear();
  ASSERT_TRUE(RegionMask::prepare(parts, parts.size(), false, region, &warning).ok());
  EXPECT_TRUE(warning.empty()) << warning;

  // The share: a part under minShare of the largest goes even above minArea; the largest
  // always stays, however small.
  cv::Mat1b copy = raw.clone();
  const PartsKept kept = RegionMask::keepParts(copy, PartRule{64, 0.5});
  EXPECT_EQ(kept.kept, 1);
  EXPECT_EQ(kept.area, 40 * 50 + 10 * 10);
  EXPECT_EQ(kept.dropped, 3);
  EXPECT_EQ(copy(50, 30), 0);
  cv::Mat1b dot = cv::Mat1b::zeros(10, 10);
  dot(3, 3) = 255;
  EXPECT_EQ(RegionMask::keepParts(dot, PartRule{}).area, 1);
  cv::Mat1b none = cv::Mat1b::zeros(10, 10);
  EXPECT_EQ(RegionMask::keepParts(none, PartRule{}).area, 0);
  EXPECT_EQ(cv::countNonZero(none), 0);
}

// A textured reddish square on a textured bluish-green background.
cv::Mat3b squareScene(cv::Rect square) {
  cv::Mat3b image(240, 320);
  cv::RNG rng(3);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const bool inside = square.contains({x, y});
      const int n = rng.uniform(-25, 26);
      image(y, x) = inside ? cv::Vec3b(cv::saturate_cast<uint8_t>(40 + n), 50,
                                       cv::saturate_cast<uint8_t>(190 + n))
                           : cv::Vec3b(cv::saturate_cast<uint8_t>(170 + n),
                                       cv::saturate_cast<uint8_t>(140 - n), 40);
    }
  }
  return image;
}

TEST(RectRegionTest, GrabCutRecoversATexturedSquare) {
  const cv::Rect square(110, 70, 90, 80);
  const cv::Mat3b image = squareScene(square);
  cv::Mat1b region;
  const Status status = RectRegion::select(image, {90, 50, 135, 125}, region);
  ASSERT_TRUE(status.ok()) << status.message();
  ASSERT_EQ(region.size(), image.size());
  EXPECT_TRUE(isBinary(region));
  cv::Mat1b truth = cv::Mat1b::zeros(image.size());
  truth(square) = 255;
  EXPECT_GT(iou(region, truth), 0.9) << iou(region, truth);
}

// Two cushions side by side, the background showing between them: one rectangle around both
// gives both.
TEST(RectRegionTest, GrabCutKeepsBothPartsOfASplitSurface) {
  const cv::Rect square(110, 70, 90, 80), gap(150, 70, 12, 80);
  const cv::Mat3b whole = squareScene(square), background = squareScene(cv::Rect());
  cv::Mat3b image = whole.clone();
  background(gap).copyTo(image(gap));
  cv::Mat1b region;
  std::string warning;
  ASSERT_TRUE(RectRegion::select(image, {90, 50, 135, 125}, region, &warning).ok());
  cv::Mat1b truth = cv::Mat1b::zeros(image.size());
  truth(square) = 255;
  truth(gap) = 0;
  EXPECT_GT(iou(region, truth), 0.9) << iou(region, truth) << " " << warning;
  EXPECT_EQ(region(110, 130), 255);
  EXPECT_EQ(region(110, 180), 255);
  EXPECT_EQ(region(110, 156), 0);
}

// GrabCut's k-means starts from cv::theRNG(). Whatever drew from it before (another engine in the
// process, a test) must not change the region: two engines on one clip would otherwise key
// differently, and a re-acquisition could not be reproduced.
TEST(RectRegionTest, GrabCutDoesNotDependOnTheSharedRandomState) {
  // A square whose colours overlap the background's: where k-means starts matters.
  const cv::Rect square(110, 70, 90, 80);
  cv::Mat3b image(240, 320);
  cv::RNG rng(11);
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      const int n = rng.uniform(-70, 71), m = rng.uniform(-70, 71);
      const cv::Vec3i c =
          square.contains({x, y}) ? cv::Vec3i(100, 90, 150) : cv::Vec3i(130, 120, 110);
      image(y, x) =
          cv::Vec3b(cv::saturate_cast<uint8_t>(c[0] + n), cv::saturate_cast<uint8_t>(c[1] + m),
                    cv::saturate_cast<uint8_t>(c[2] - n));
    }
  cv::Mat1b first, second;
  cv::theRNG().state = 1;
  ASSERT_TRUE(RectRegion::select(image, {80, 60, 160, 120}, first).ok());
  cv::theRNG().state = 0x123456789ULL;
  ASSERT_TRUE(RectRegion::select(image, {80, 60, 160, 120}, second).ok());
  EXPECT_EQ(cv::countNonZero(first != second), 0);
  EXPECT_EQ(cv::theRNG().state, 0x123456789ULL);  // and the caller's random state is left alone
}

TEST(RectRegionTest, RectOutsideOrTooSmallIsAnError) {
  const cv::Mat3b image = squareScene({110, 70, 90, 80});
  cv::Mat1b region;
  Status status = RectRegion::select(image, {400, 300, 50, 50}, region);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("400,300,50,50"), std::string::npos) << status.message();
  EXPECT_NE(status.message().find("320x240"), std::string::npos) << status.message();
  status = RectRegion::select(image, {315, 10, 40, 40}, region);  // 5 px wide inside the frame
  EXPECT_FALSE(status.ok());
  status = RectRegion::select(image, {10, 10, 0, 20}, region);
  EXPECT_FALSE(status.ok());
}

TEST(RectRegionTest, ForegroundNeverLeavesTheRect) {
  // Whatever GrabCut makes of a flat frame, nothing outside the rect is foreground.
  cv::Mat3b image(120, 160, cv::Vec3b(90, 90, 90));
  image(cv::Rect(50, 40, 30, 30)) = cv::Vec3b(200, 30, 30);
  const cv::Rect rect(20, 20, 100, 80);
  cv::Mat1b region;
  const Status status =
      RectRegion::select(image, {rect.x, rect.y, rect.width, rect.height}, region);
  if (!status.ok()) {
    EXPECT_NE(status.message().find("20,20,100,80"), std::string::npos) << status.message();
  } else {
    cv::Mat1b outside = region.clone();
    outside(rect) = 0;
    EXPECT_GT(cv::countNonZero(region), 0);
    EXPECT_EQ(cv::countNonZero(outside), 0);
  }
}

// A green disc (with a few specks of background) on a textured grey background.
cv::Mat3b discScene(cv::Mat1b* truth) {
  cv::Mat3b image(240, 320);
  cv::RNG rng(5);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const uint8_t g = cv::saturate_cast<uint8_t>(120 + rng.uniform(-40, 41));
      image(y, x) = cv::Vec3b(g, g, g);
    }
  }
  *truth = discMask(image.size(), {150, 110}, 60);
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      if ((*truth)(y, x)) {
        const int n = rng.uniform(-20, 21);
        image(y, x) =
            cv::Vec3b(cv::saturate_cast<uint8_t>(50 + n), cv::saturate_cast<uint8_t>(180 + n), 60);
      }
    }
  }
  image(cv::Rect(140, 100, 3, 3)) = cv::Vec3b(120, 120, 120);  // a speck: closed
  cv::circle(image, {290, 40}, 12, cv::Scalar(60, 180, 60),
             cv::FILLED);  // smaller same-colour disc
  return image;
}

TEST(ColorRegionTest, FindsAColouredDisc) {
  cv::Mat1b truth, region;
  const cv::Mat3b image = discScene(&truth);
  const Status status = ColorRegion::select(image, ColorRgb{60, 180, 50}, 30, region);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_TRUE(isBinary(region));
  EXPECT_GT(iou(region, truth), 0.95) << iou(region, truth);
  EXPECT_EQ(region(101, 141), 255);  // hole closed
  EXPECT_EQ(region(40, 290), 0);     // a part under a tenth of the largest: a look-alike
}

// A shirt split by a tie, keyed by its colour: both sides are the surface.
TEST(ColorRegionTest, KeepsBothPartsOfASurfaceSplitByAnOccluder) {
  cv::Mat1b truth, region;
  cv::Mat3b image = discScene(&truth);
  image(cv::Rect(140, 40, 16, 150)).setTo(cv::Vec3b(40, 40, 160));  // the tie
  truth(cv::Rect(140, 40, 16, 150)).setTo(0);
  std::string warning;
  const Status status = ColorRegion::select(image, ColorRgb{60, 180, 50}, 30, region, &warning);
  ASSERT_TRUE(status.ok()) << status.message();
  EXPECT_GT(iou(region, truth), 0.95) << iou(region, truth);
  EXPECT_EQ(region(110, 100), 255);
  EXPECT_EQ(region(110, 200), 255);
  EXPECT_NE(warning.find("dropped 1 speck"), std::string::npos) << warning;  // the small disc
}

TEST(ColorRegionTest, FarColourIsAnErrorNamingIt) {
  cv::Mat1b truth, region;
  const cv::Mat3b image = discScene(&truth);
  const Status status = ColorRegion::select(image, ColorRgb{255, 0, 255}, 30, region);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("#FF00FF"), std::string::npos) << status.message();
}

TEST(ColorRegionTest, ToleranceBoundsTheChromaDistance) {
  // Two flat patches whose chroma differs from the key by known amounts.
  cv::Mat3b image(60, 120, cv::Vec3b(128, 128, 128));
  image(cv::Rect(10, 10, 40, 40)) = cv::Vec3b(60, 180, 60);
  cv::Mat3b keyPixel(1, 1, cv::Vec3b(60, 180, 60)), ycc;
  cv::cvtColor(keyPixel, ycc, cv::COLOR_BGR2YCrCb);
  const int grey = 128;
  const double greyDistance = std::hypot(ycc(0, 0)[1] - grey, ycc(0, 0)[2] - grey);
  cv::Mat1b region;
  ASSERT_TRUE(ColorRegion::select(image, ColorRgb{60, 180, 60}, 5, region).ok());
  EXPECT_EQ(cv::countNonZero(region), 40 * 40);
  // With a tolerance above the grey's distance, the whole frame is one region.
  ASSERT_TRUE(
      ColorRegion::select(image, ColorRgb{60, 180, 60}, int(greyDistance) + 1, region).ok());
  EXPECT_EQ(cv::countNonZero(region), image.total());
}

}  // namespace
}  // namespace retexture
