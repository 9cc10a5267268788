// SPDX-License-Identifier: GPL-3.0-or-later
// key-frame-mode=async: frames pass through untouched while the key frame is built aside, the
// catch-up puts the mesh where a synchronous run has it, and reconfiguring, resyncing or
// destroying the engine mid-job is safe.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "engine/engine_impl.hpp"
#include "generator/scene_renderer.hpp"
#include "metrics/surface_lookup.hpp"
#include "moving_square.hpp"

namespace retexture {
namespace {

// Waits for the aside key frame (minutes at most: the sanitizer build is slow).
bool waitForKeyFrame(const EngineImpl& e) {
  for (int i = 0; i < 6000 && e.initialising(); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  return !e.initialising();
}

// A rendered clip whose surface moves, shared by the tests (rendered once).
class AsyncKeyFrameTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    synth::SceneConfig scene;
    scene.kind = synth::SceneKind::ClothFabric;
    scene.width = 480;
    scene.height = 360;
    scene.frames = kFrames;
    scene.supersample = 1;
    synth::SceneRenderer renderer(scene);
    frames_ = new std::vector<cv::Mat3b>;
    truth_ = new std::vector<metrics::SurfaceLookup>(kFrames);
    cv::Mat1b mask;
    cv::Mat2f pixel(scene.height, scene.width);
    for (int y = 0; y < pixel.rows; ++y)
      for (int x = 0; x < pixel.cols; ++x) pixel(y, x) = cv::Vec2f(float(x), float(y));
    for (int i = 0; i < kFrames; ++i) {
      synth::ClipFrame f = renderer.render(i);
      if (i == 0) mask = f.mask, keyGt_ = new cv::Mat2f(f.gt.clone());
      frames_->push_back(f.image);
      (*truth_)[static_cast<size_t>(i)].build(f.gt, f.mask, pixel);
    }
    dir_ = new std::string(::testing::TempDir() + "retexture_async_");
    cv::imwrite(*dir_ + "mask.png", mask);
    cv::Mat3b tex(64, 64);
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x)
        tex(y, x) = ((x / 8 + y / 8) % 2) ? cv::Vec3b(40, 200, 90) : cv::Vec3b(200, 40, 160);
    cv::imwrite(*dir_ + "tex.png", tex);
  }
  static void TearDownTestSuite() {
    delete truth_;
    delete keyGt_;
    delete frames_;
    delete dir_;
  }

  static EngineConfig config(KeyFrameMode mode, TrackerKind tracker) {
    EngineConfig c;
    c.texturePath = *dir_ + "tex.png";
    c.regionSource = RegionSource::Mask;
    c.regionMaskPath = *dir_ + "mask.png";
    c.tracker = tracker;
    c.keyFrameMode = mode;
    return c;
  }

  static cv::Mat3b frame(int i) { return (*frames_)[static_cast<size_t>(i)].clone(); }

  // Node positions by id after each frame (empty where not tracked).
  using Nodes = std::map<int, cv::Point2f>;
  static Nodes nodesOf(EngineImpl& e) {
    MeshFrame m;
    e.capture(m);
    Nodes n;
    if (!m.tracked) return n;
    for (size_t k = 0; k < m.positions.size(); ++k) n[m.topology->ids[k]] = m.positions[k];
    return n;
  }

  static std::vector<Nodes> syncRun(TrackerKind tracker) {
    EngineImpl e(config(KeyFrameMode::Sync, tracker));
    EXPECT_TRUE(e.error().ok()) << e.error().message();
    std::vector<Nodes> out;
    for (int i = 0; i < kFrames; ++i) {
      cv::Mat3b f = frame(i);
      FrameView v = bgrView(f);
      const FrameStats s = e.process(v);
      EXPECT_EQ(s.state, EngineState::Tracking) << "sync frame " << i << ": " << s.message;
      out.push_back(nodesOf(e));
    }
    return out;
  }

  // Async: `lag` frames pass while the key frame is built (as at 720p on two cores), then the
  // rest; returns the frame the key frame took effect on.
  static int asyncRun(TrackerKind tracker, int lag, std::vector<Nodes>& out) {
    EngineImpl e(config(KeyFrameMode::Async, tracker));
    EXPECT_TRUE(e.error().ok()) << e.error().message();
    int tookEffect = -1;
    for (int i = 0; i < kFrames; ++i) {
      if (i == lag) {
        EXPECT_TRUE(waitForKeyFrame(e));
      }
      cv::Mat3b f = frame(i);
      const cv::Mat3b input = f.clone();
      FrameView v = bgrView(f);
      const FrameStats s = e.process(v);
      if (i == 0) {
        EXPECT_EQ(s.event, FrameEvent::KeyFrameStarted);
      }
      if (s.initialising) {
        EXPECT_FALSE(s.modified);
        EXPECT_EQ(cv::norm(f, input, cv::NORM_INF), 0.0) << "frame " << i << " changed";
      } else if (tookEffect < 0) {
        tookEffect = i;
        EXPECT_EQ(s.event, FrameEvent::Initialised) << "frame " << i << ": " << s.message;
        EXPECT_EQ(s.passedThrough, i);
        EXPECT_GT(s.us.initAside, 0);
        EXPECT_TRUE(s.modified);
      }
      if (tookEffect >= 0) {
        EXPECT_EQ(s.state, EngineState::Tracking) << "frame " << i << ": " << s.message;
      }
      out.push_back(nodesOf(e));
    }
    return tookEffect;
  }

  // The mean distance between the runs' nodes of the same id, worst frame from `from` on.
  static double worstMeanDistance(const std::vector<Nodes>& a, const std::vector<Nodes>& b,
                                  int from) {
    double worst = 0.0;
    for (size_t i = static_cast<size_t>(from); i < a.size() && i < b.size(); ++i) {
      double sum = 0.0;
      int n = 0;
      for (const auto& [id, p] : a[i]) {
        const auto it = b[i].find(id);
        if (it == b[i].end()) continue;
        sum += cv::norm(p - it->second);
        ++n;
      }
      EXPECT_GT(n, 0) << "frame " << i << ": no node in common";
      if (n > 0) worst = std::max(worst, sum / n);
    }
    return worst;
  }

  void catchUpMatchesSync(TrackerKind tracker) {
    const std::vector<Nodes> sync = syncRun(tracker);
    std::vector<Nodes> async;
    const int lag = 12;
    const int at = asyncRun(tracker, lag, async);
    ASSERT_GE(at, 1) << "the key frame never took effect, or not aside";
    const double worst = worstMeanDistance(async, sync, at);
    keyNodes_ = sync[0];
    const double syncError = worstTruthError(sync, at), asyncError = worstTruthError(async, at);
    std::printf(
        "catch-up after %d frames: worst mean node distance to sync %.2f px; to the truth, "
        "sync %.2f px, async %.2f px\n",
        at, worst, syncError, asyncError);
    // Measured at lag 12 (the job registers frame 11, LK tracks on to 12): lk 1.70 px from
    // sync (truth 1.59 against 0.53: the dense registrar that takes LK to frame 11 is coarser
    // than LK; LK from the key frame straight to frame 12 loses most nodes on the cloth), dense
    // 0.46 px (truth 4.59 both).
    EXPECT_LE(worst, 2.5);
    EXPECT_LE(asyncError, syncError + 1.5) << "the catch-up put the texture elsewhere";
  }

  // Where each key node's surface point truly is in frame i: its mean distance to the nodes.
  static double truthError(const Nodes& nodes, const Nodes& key, size_t i) {
    double sum = 0.0;
    int n = 0;
    for (const auto& [id, p] : nodes) {
      const auto k = key.find(id);
      if (k == key.end()) continue;  // added after the key frame
      const cv::Point q(cvRound(k->second.x), cvRound(k->second.y));
      if (!cv::Rect(0, 0, keyGt_->cols, keyGt_->rows).contains(q)) continue;
      const cv::Vec2f st = (*keyGt_)(q);
      cv::Vec2f at;
      if (std::isnan(st[0]) || !(*truth_)[i].lookup(st, at)) continue;
      // The rounded key position's own offset is carried along (a near-rigid motion here).
      const cv::Point2f truth = cv::Point2f(at[0], at[1]) + (k->second - cv::Point2f(q));
      sum += cv::norm(p - truth);
      ++n;
    }
    return n ? sum / n : -1.0;
  }

  // The worst frame's mean ground-truth error from `from` on.
  static double worstTruthError(const std::vector<Nodes>& run, int from) {
    double worst = 0.0;
    for (size_t i = static_cast<size_t>(from); i < run.size(); ++i)
      worst = std::max(worst, truthError(run[i], run[0].empty() ? keyNodes_ : run[0], i));
    return worst;
  }

  static constexpr int kFrames = 36;
  static Nodes keyNodes_;  // the sync run's key frame, for the async run's truth error
  static std::vector<metrics::SurfaceLookup>* truth_;
  static cv::Mat2f* keyGt_;
  static std::vector<cv::Mat3b>* frames_;
  static std::string* dir_;
};

std::vector<cv::Mat3b>* AsyncKeyFrameTest::frames_ = nullptr;
std::vector<metrics::SurfaceLookup>* AsyncKeyFrameTest::truth_ = nullptr;
cv::Mat2f* AsyncKeyFrameTest::keyGt_ = nullptr;
AsyncKeyFrameTest::Nodes AsyncKeyFrameTest::keyNodes_;
std::string* AsyncKeyFrameTest::dir_ = nullptr;

TEST_F(AsyncKeyFrameTest, LkCatchUpPutsTheMeshWhereSyncHasIt) {
  catchUpMatchesSync(TrackerKind::Lk);
}

TEST_F(AsyncKeyFrameTest, DenseCatchUpPutsTheMeshWhereSyncHasIt) {
  catchUpMatchesSync(TrackerKind::Dense);
}

TEST_F(AsyncKeyFrameTest, AutoIsSyncInTheEngine) {
  EngineImpl e(config(KeyFrameMode::Auto, TrackerKind::Lk));
  cv::Mat3b f = frame(0);
  FrameView v = bgrView(f);
  const FrameStats s = e.process(v);
  EXPECT_EQ(s.event, FrameEvent::Initialised);
  EXPECT_TRUE(s.modified);
  EXPECT_EQ(s.passedThrough, 0);
}

TEST_F(AsyncKeyFrameTest, DestroyedWhileInitialising) {
  for (int k = 0; k < 3; ++k) {
    EngineImpl e(config(KeyFrameMode::Async, TrackerKind::Dense));
    cv::Mat3b f = frame(0);
    FrameView v = bgrView(f);
    EXPECT_EQ(e.process(v).event, FrameEvent::KeyFrameStarted);
    if (k == 1) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }  // the job is cancelled and joined; the sanitizer pass checks for leaks and races
}

TEST_F(AsyncKeyFrameTest, ReconfiguredResyncedAndResizedWhileInitialising) {
  EngineConfig c = config(KeyFrameMode::Async, TrackerKind::Lk);
  c.scaleMismatchedMask = true;  // the frames change size below
  EngineImpl e(c);
  cv::Mat3b f = frame(0);
  FrameView v = bgrView(f);
  EXPECT_EQ(e.process(v).event, FrameEvent::KeyFrameStarted);
  c.meshSpacing = 12;
  ASSERT_TRUE(e.update(c).ok());
  f = frame(1);
  v = bgrView(f);
  EXPECT_EQ(e.process(v).event, FrameEvent::KeyFrameStarted);  // again, with the new spacing
  e.resync();  // a flush: the catch-up registers to the key frame anyway
  cv::Mat3b half;
  cv::resize(frame(2), half, cv::Size(240, 180));
  v = bgrView(half);
  FrameStats s = e.process(v);  // a caps change: starts again at this size
  EXPECT_EQ(s.event, FrameEvent::KeyFrameStarted);
  ASSERT_TRUE(waitForKeyFrame(e));
  cv::resize(frame(3), half, cv::Size(240, 180));
  v = bgrView(half);
  s = e.process(v);
  EXPECT_EQ(s.event, FrameEvent::Initialised) << s.message;
  EXPECT_EQ(s.passedThrough, 1);
  EXPECT_EQ(s.state, EngineState::Tracking);
  EXPECT_EQ(e.generation(), 1u) << "only the last job's key frame is taken";
}

TEST_F(AsyncKeyFrameTest, ErrorsComeBackAsTheEnginesStatus) {
  EngineConfig c = config(KeyFrameMode::Async, TrackerKind::Lk);
  c.regionSource = RegionSource::Color;
  c.regionColor = ColorRgb{255, 0, 255};  // nowhere in the clip
  c.regionTolerance = 5;
  EngineImpl e(c);
  cv::Mat3b f = frame(0);
  FrameView v = bgrView(f);
  EXPECT_EQ(e.process(v).event, FrameEvent::KeyFrameStarted);
  ASSERT_TRUE(waitForKeyFrame(e));
  f = frame(1);
  v = bgrView(f);
  const FrameStats s = e.process(v);
  EXPECT_EQ(s.event, FrameEvent::EmptyRegion) << s.message;
  EXPECT_EQ(s.state, EngineState::Idle);
  EXPECT_FALSE(s.modified);
}

}  // namespace
}  // namespace retexture
