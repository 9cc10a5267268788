// SPDX-License-Identifier: GPL-3.0-or-later
// key-frame-mode through the element: a live stream passes frames through while the key frame
// is initialised aside, then textures the square; a non-live one textures the key frame itself.
#include <chrono>
#include <thread>

#include "element_fixture.hpp"
#include "moving_square.hpp"
#include "video_buffers.hpp"

class KeyFrameAsyncTest : public ElementFixture {
 protected:
  // Pushes frame i and returns the changed-pixel map against the input.
  cv::Mat1b push(GstHarness* h, const GstVideoInfo& info, int i) {
    GstBuffer* in = bufferFromBgr(square_.frame(i), info, i);
    GstBuffer* reference = gst_buffer_copy_deep(in);
    EXPECT_EQ(gst_harness_push(h, in), GST_FLOW_OK) << "frame " << i;
    GstBuffer* out = gst_harness_pull(h);
    cv::Mat1b changed;
    if (out) changed = changedPixels(reference, out, info);
    gst_buffer_unref(reference);
    if (out) gst_buffer_unref(out);
    return changed;
  }

  // Every "retexture-key-frame" message posted so far.
  std::vector<const GstStructure*> keyFrameMessages() {
    std::vector<const GstStructure*> out;
    for (const BusMessage& m : drain())
      if (m.structure && gst_structure_has_name(m.structure, "retexture-key-frame"))
        out.push_back(m.structure);
    return out;
  }

  MovingSquare square_;
};

TEST_F(KeyFrameAsyncTest, LiveStreamPassesFramesThroughThenTextures) {
  const std::string mask = writeImage("mask.png", square_.mask(0));
  GstElement* e = makeElement({{"texture", texture_}, {"region-mask", mask}});
  ASSERT_NE(e, nullptr);
  const GstVideoInfo info = videoInfo(GST_VIDEO_FORMAT_I420, square_.geometry().frame.width,
                                      square_.geometry().frame.height);
  GstHarness* h = harness(e, info);
  gst_harness_set_live(h, TRUE);  // a camera: auto is async
  // The first frames come faster than the key frame can be made (a few ms each, no pacing).
  int i = 0;
  for (; i < 3; ++i) {
    const cv::Mat1b changed = push(h, info, i);
    ASSERT_FALSE(changed.empty());
    EXPECT_EQ(cv::countNonZero(changed), 0) << "frame " << i << " was changed while initialising";
  }
  std::vector<const GstStructure*> started = keyFrameMessages();
  ASSERT_EQ(started.size(), 1u);
  EXPECT_STREQ(gst_structure_get_string(started[0], "event"), "key-frame-started");
  EXPECT_STREQ(gst_structure_get_string(started[0], "mode"), "async");
  // Give the job time (it takes tens of ms here; much longer under the sanitizers), pushing
  // untouched frames meanwhile as a camera would.
  bool textured = false;
  for (; i < 60 && !textured; ++i) {
    const cv::Mat1b changed = push(h, info, i);
    ASSERT_FALSE(changed.empty());
    const cv::Rect square = square_.rect(i);
    textured = cv::countNonZero(changed(square)) > square.area() * 6 / 10;
    if (!textured) {
      EXPECT_EQ(cv::countNonZero(changed), 0) << "frame " << i << " partly changed";
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    } else {
      const cv::Point2d c = centroid(changed), expected = square_.centre(i);
      EXPECT_LE(cv::norm(c - expected), 2.0) << "frame " << i << ": the catch-up missed";
    }
  }
  ASSERT_TRUE(textured) << "the key frame never took effect";
  const std::vector<const GstStructure*> all = keyFrameMessages();  // the bus log: both
  ASSERT_EQ(all.size(), 2u);
  EXPECT_STREQ(gst_structure_get_string(all[1], "event"), "initialised");
  int passed = 0;
  ASSERT_TRUE(gst_structure_get_int(all[1], "passed-through", &passed));
  EXPECT_EQ(passed, i - 1) << "every frame before the textured one passed through";
  // Tracking goes on from there.
  for (int k = 0; k < 5; ++k, ++i) {
    const cv::Mat1b changed = push(h, info, i);
    const cv::Point2d c = centroid(changed), expected = square_.centre(i);
    EXPECT_LE(cv::norm(c - expected), 2.0) << "frame " << i;
  }
  EXPECT_TRUE(ofType(GST_MESSAGE_ERROR).empty());
  gst_harness_teardown(h);
}

TEST_F(KeyFrameAsyncTest, FileStreamTexturesTheKeyFrame) {
  const std::string mask = writeImage("mask.png", square_.mask(0));
  GstElement* e = makeElement({{"texture", texture_}, {"region-mask", mask}});
  ASSERT_NE(e, nullptr);
  const GstVideoInfo info = videoInfo(GST_VIDEO_FORMAT_I420, square_.geometry().frame.width,
                                      square_.geometry().frame.height);
  GstHarness* h = harness(e, info);  // not live: auto is sync
  const cv::Mat1b changed = push(h, info, 0);
  EXPECT_GT(cv::countNonZero(changed(square_.rect(0))), square_.rect(0).area() * 6 / 10);
  const std::vector<const GstStructure*> done = keyFrameMessages();
  ASSERT_EQ(done.size(), 1u);
  EXPECT_STREQ(gst_structure_get_string(done[0], "mode"), "sync");
  int passed = -1;
  ASSERT_TRUE(gst_structure_get_int(done[0], "passed-through", &passed));
  EXPECT_EQ(passed, 0);
  gst_harness_teardown(h);
}

TEST_F(KeyFrameAsyncTest, StopAndReconfigureWhileInitialising) {
  const std::string mask = writeImage("mask.png", square_.mask(0));
  GstElement* e =
      makeElement({{"texture", texture_}, {"region-mask", mask}, {"key-frame-mode", "async"}});
  ASSERT_NE(e, nullptr);
  const GstVideoInfo info = videoInfo(GST_VIDEO_FORMAT_I420, square_.geometry().frame.width,
                                      square_.geometry().frame.height);
  GstHarness* h = harness(e, info);  // not live, but async was asked for
  EXPECT_EQ(cv::countNonZero(push(h, info, 0)), 0);
  g_object_set(e, "mesh-spacing", 12, nullptr);  // restarts the job on the next frame
  EXPECT_EQ(cv::countNonZero(push(h, info, 1)), 0);
  g_signal_emit_by_name(e, "reinit");
  EXPECT_EQ(cv::countNonZero(push(h, info, 2)), 0);
  gst_harness_teardown(h);  // stops with the job running: it is cancelled and joined
  EXPECT_TRUE(ofType(GST_MESSAGE_ERROR).empty());
}
