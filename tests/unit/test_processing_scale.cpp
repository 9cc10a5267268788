// SPDX-License-Identifier: GPL-3.0-or-later
// ProcessingScale: mesh spacing and the trackers' first level follow the key region's size.
#include <gtest/gtest.h>

#include "engine/processing_scale.hpp"

namespace retexture {
namespace {

cv::Mat1b square(int frame, int side) {
  cv::Mat1b m(frame, frame, uchar(0));
  m(cv::Rect(0, 0, side, side)).setTo(255);
  return m;
}

TEST(ProcessingScale, RegionsUpToTheProcessingSizeStayAtFullResolution) {
  EngineConfig c;
  c.processingSize = 300;
  const ProcessingScale s = ProcessingScale::of(square(640, 300), c);
  EXPECT_DOUBLE_EQ(s.factor, 1.0);
  EXPECT_EQ(s.level, 0);
  EXPECT_EQ(s.spacing, c.meshSpacing);
}

// The same surface at 2.25x the size (480p -> 1080p) keeps its node count: spacing 2.25x, and
// the trackers start one level down.
TEST(ProcessingScale, LargerRegionsScaleSpacingAndLevel) {
  EngineConfig c;
  c.processingSize = 300;
  c.meshSpacing = 16;
  const ProcessingScale s = ProcessingScale::of(square(1200, 675), c);
  EXPECT_NEAR(s.factor, 2.25, 1e-9);
  EXPECT_EQ(s.level, 1);
  EXPECT_EQ(s.spacing, 36);
  EXPECT_EQ(ProcessingScale::of(square(1200, 400), c).level, 0) << "factor 1.33 rounds to 0";
  EXPECT_EQ(ProcessingScale::of(square(1200, 1190), c).level, 2) << "factor 3.97";
}

TEST(ProcessingScale, ZeroTurnsItOff) {
  EngineConfig c;
  c.processingSize = 0;
  const ProcessingScale s = ProcessingScale::of(square(1200, 1000), c);
  EXPECT_EQ(s.level, 0);
  EXPECT_EQ(s.spacing, c.meshSpacing);
}

}  // namespace
}  // namespace retexture
