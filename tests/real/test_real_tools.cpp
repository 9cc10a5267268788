// SPDX-License-Identifier: GPL-3.0-or-later
// The real-clip bench's helpers on generated data: mask scores, options, the clip list, the
// mask propagator, the loop check's hook with the engine's coverage, and stage timings.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine_options.hpp"
#include "generator/scene_renderer.hpp"
#include "loop_check.hpp"
#include "mask_propagator.hpp"
#include "mask_score.hpp"
#include "metrics/temp_dir.hpp"
#include "real_bench.hpp"
#include "real_clip_list.hpp"
#include "stage_timing.hpp"

using namespace retexture;
using namespace retexture::bench;

namespace {
cv::Mat1b rect(cv::Rect r, cv::Size size = {200, 150}) {
  cv::Mat1b m = cv::Mat1b::zeros(size);
  m(r).setTo(255);
  return m;
}
}  // namespace

TEST(MaskScore, CountsOverlapFloodAndOccluder) {
  const cv::Mat1b ref = rect({20, 20, 100, 100});
  const cv::Mat1b tex = rect({40, 20, 100, 100});  // slid 20 px: 80x100 shared
  const cv::Mat1b occ = rect({130, 20, 20, 50});   // half of it under the slid texture
  const MaskScore s = MaskScore::of(tex, ref, occ);
  EXPECT_NEAR(s.iou, 8000.0 / 12000.0, 1e-9);
  EXPECT_NEAR(s.coverageRatio, 1.0, 1e-9);
  EXPECT_NEAR(s.occluderTextured, 0.5, 1e-9);
  const MaskScore flood = MaskScore::of(rect({0, 0, 150, 120}), ref, {});
  EXPECT_NEAR(flood.coverageRatio, 1.8, 1e-9);
  EXPECT_LT(flood.occluderTextured, 0);
  EXPECT_NEAR(MaskScore::of(ref, ref, {}).iou, 1.0, 1e-12);
}

TEST(EngineOptions, MapsKeysOntoTheConfigAndRejectsOthers) {
  EngineOptions o;
  EXPECT_TRUE(o.add("visibility=false"));
  EXPECT_TRUE(o.add("mesh-spacing=24"));
  EXPECT_TRUE(o.add("stabilize=0"));
  EXPECT_FALSE(o.add("mesh-spacing=abc"));
  EXPECT_FALSE(o.add("no-such-key=1"));
  EXPECT_FALSE(o.add("visibility"));
  EngineConfig c;
  o.apply(c);
  EXPECT_FALSE(c.visibility);
  EXPECT_FALSE(c.stabilize);
  EXPECT_EQ(c.meshSpacing, 24);
  EXPECT_EQ(o.label(), "visibility=false,mesh-spacing=24,stabilize=0");
  EXPECT_EQ(EngineOptions().label(), "default");
}

TEST(RealClipList, ReadsTheListAndScalesMasksBackWithNearest) {
  metrics::TempDir tmp;
  const std::string dir = tmp.file("masks/a");
  std::filesystem::create_directories(dir);
  const cv::Mat1b half = rect({10, 10, 30, 20}, {100, 75});
  ASSERT_TRUE(cv::imwrite(dir + "/key.png", half));
  ASSERT_TRUE(cv::imwrite(dir + "/ref_0030.png", half));
  ASSERT_TRUE(cv::imwrite(dir + "/occ_0030.png", half));
  std::ofstream(tmp.file("clips.txt"))
      << "# comment\n"
      << "a | o/r | v.mp4 | MIT | 0-9 | 200x150 | cloth | masks/a\n";
  std::vector<RealClip> clips;
  std::string error;
  ASSERT_TRUE(RealClipList::read(tmp.file("clips.txt"), clips, error)) << error;
  ASSERT_EQ(clips.size(), 1u);
  EXPECT_EQ(clips[0].licence, "MIT");
  const cv::Mat1b key = RealClipList::keyMask(clips[0], {200, 150});
  ASSERT_EQ(key.size(), cv::Size(200, 150));
  EXPECT_EQ(cv::countNonZero(key != rect({20, 20, 60, 40})), 0);
  const auto refs = RealClipList::masks(clips[0], "ref", {200, 150});
  ASSERT_EQ(refs.size(), 1u);
  EXPECT_EQ(refs.begin()->first, 30);
  std::ofstream(tmp.file("bad.txt")) << "a | b | c\n";
  EXPECT_FALSE(RealClipList::read(tmp.file("bad.txt"), clips, error));
}

TEST(MaskPropagator, FollowsAMovingDiscBehindABar) {
  // A red speckled disc moves 3 px a frame over green noise; a grey bar enters from the right
  // and crosses in front of it (wholly inside the disc at frames 9-12).
  real::MaskSpec spec;
  spec.rect = {30, 40, 80, 80};
  spec.band = 8;
  spec.holeRadius = 12;
  spec.relearn = true;
  real::MaskPropagator p(spec);
  cv::RNG rng(3);
  double worst = 1;
  for (int t = 0; t < 16; ++t) {
    cv::Mat3b f(160, 240);
    rng.fill(f, cv::RNG::UNIFORM, cv::Scalar(0, 90, 0), cv::Scalar(60, 160, 60));
    cv::Mat1b truth = cv::Mat1b::zeros(f.size());
    cv::circle(truth, {70 + 3 * t, 80}, 32, 255, -1);
    cv::Mat3b disc(f.size());
    rng.fill(disc, cv::RNG::UNIFORM, cv::Scalar(0, 0, 160), cv::Scalar(60, 60, 255));
    disc.copyTo(f, truth);
    const cv::Rect bar(170 - 8 * t, 70, 30, 12);
    f(bar).setTo(cv::Vec3b(128, 128, 128));
    truth(bar).setTo(0);
    cv::Mat1b occ;
    const cv::Mat1b m = p.next(f, t, 1.0, occ);
    worst = std::min(worst, MaskScore::of(m, truth, {}).iou);
    if (t >= 9 && t <= 12) {
      EXPECT_GT(cv::countNonZero(occ(bar)), bar.area() / 2) << "frame " << t;
    }
  }
  EXPECT_GT(worst, 0.9);
}

TEST(RealBench, TheHookSeesThePalindromeAndTheEnginesCoverage) {
  synth::SceneConfig c;
  c.noiseSigma = 0;
  synth::SceneRenderer renderer(c);
  const synth::ClipFrame f = renderer.render(0);
  const std::vector<cv::Mat3b> frames(4, f.image);
  std::vector<int> order;
  double iou = 0;
  const LoopCheck::StepHook hook = [&](size_t, int frame, const std::vector<cv::Mat3b>& outs,
                                       const FrameStats&) {
    order.push_back(frame);
    if (order.size() == 3) iou = MaskScore::of(RealBench::textured(outs), f.mask, {}).iou;
  };
  const LoopCheck::Result r = LoopCheck::run(frames, f.mask, {}, {}, hook);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 2, 1, 0}));
  EXPECT_GT(iou, 0.95);
}

TEST(StageTiming, SummarisesTrackedFramesOnly) {
  StageTiming t;
  for (int i = 1; i <= 100; ++i) {
    FrameStats s;
    s.state = EngineState::Tracking;
    s.us.track = 1000 * i;
    s.us.pyramid = 500;
    s.us.total = 2000 * i;
    t.add(s);
  }
  FrameStats key;
  key.state = EngineState::Tracking;
  key.event = FrameEvent::Initialised;
  key.us.total = 1000000;
  t.add(key);
  EXPECT_EQ(t.frames(), 100u);
  EXPECT_NEAR(t.summary("track").mean, 50.5, 1e-9);
  EXPECT_NEAR(t.summary("tracking").mean, 51.0, 1e-9);
  EXPECT_NEAR(t.summary("total").max, 200.0, 1e-9);
  EXPECT_NEAR(t.summary("total").p99, 198.0, 1e-9);
}
