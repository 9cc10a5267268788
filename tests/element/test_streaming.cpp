// SPDX-License-Identifier: GPL-3.0-or-later
// Streaming: stats messages, caps changes, reinit, live property changes and property stress.
#include "element_fixture.hpp"
#include "moving_square.hpp"
#include "video_buffers.hpp"

class StreamingTest : public ElementFixture {
 protected:
  // Pushes frames [first, first + count) and returns the outputs' change maps.
  std::vector<cv::Mat1b> push(GstHarness* h, const MovingSquare& square, const GstVideoInfo& info,
                              int first, int count) {
    std::vector<cv::Mat1b> changes;
    for (int i = first; i < first + count; ++i) {
      GstBuffer* in = bufferFromBgr(square.frame(i), info, i);
      GstBuffer* reference = gst_buffer_copy_deep(in);
      EXPECT_EQ(gst_harness_push(h, in), GST_FLOW_OK) << "frame " << i;
      if (GstBuffer* out = gst_harness_try_pull(h)) {
        EXPECT_EQ(gst_buffer_get_size(out), GST_VIDEO_INFO_SIZE(&info));
        changes.push_back(changedPixels(reference, out, info));
        gst_buffer_unref(out);
      }
      gst_buffer_unref(reference);
    }
    return changes;
  }

  MovingSquare square_;
  const GstVideoInfo info_ = videoInfo(GST_VIDEO_FORMAT_I420, 320, 240);
};

TEST_F(StreamingTest, StatsMessagesCarryEveryField) {
  GstElement* e = makeElement(
      {{"texture", texture_}, {"region-rect", "50,50,100,100"}, {"stats-interval", "2"}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  EXPECT_EQ(push(h, square_, info_, 0, 7).size(), 7u);
  const auto all = stats();
  ASSERT_EQ(all.size(), 3u);  // frames 1, 3 and 5
  const char* ints[] = {"nodes",          "tracked-nodes",        "unstable",
                        "unstable-match", "unstable-orientation", "unstable-motion",
                        "repaired",       "band-pixels",          "nodes-added",
                        "nodes-removed",  "hidden-nodes",         "occluder-pixels",
                        "outline-windows"};
  const char* times[] = {"cut-us",    "us-init",       "us-pyramid", "us-track",     "us-stabilize",
                         "us-anchor", "us-visibility", "us-warp",    "us-composite", "us-total"};
  for (size_t k = 0; k < all.size(); ++k) {
    const GstStructure* s = all[k];
    const char* state = gst_structure_get_string(s, "state");
    ASSERT_NE(state, nullptr);
    EXPECT_TRUE(g_str_equal(state, "tracking") || g_str_equal(state, "lost") ||
                g_str_equal(state, "idle") || g_str_equal(state, "waiting-for-key-frame"))
        << state;
    EXPECT_NE(gst_structure_get_string(s, "event"), nullptr);
    guint64 index = 0;
    EXPECT_TRUE(gst_structure_get_uint64(s, "frame-index", &index));
    EXPECT_EQ(index, 2 * k + 1);
    for (const char* f : ints) {
      gint v = -1;
      EXPECT_TRUE(gst_structure_get_int(s, f, &v)) << f;
      EXPECT_GE(v, 0) << f;
    }
    for (const char* f : times) {
      gint64 v = -1;
      EXPECT_TRUE(gst_structure_get_int64(s, f, &v)) << f;
      EXPECT_GE(v, 0) << f;
    }
    for (const char* f : {"separability-min", "separability-mean"}) {
      gdouble v = -1;
      EXPECT_TRUE(gst_structure_get_double(s, f, &v)) << f;
      EXPECT_GE(v, 0.0) << f;
      EXPECT_LE(v, 1.0) << f;
    }
  }
  EXPECT_STREQ(gst_structure_get_string(all.back(), "state"), "tracking");
  gint nodes = 0;
  gst_structure_get_int(all.back(), "nodes", &nodes);
  EXPECT_GT(nodes, 3);
  gint64 total = 0;
  gst_structure_get_int64(all.back(), "us-total", &total);
  EXPECT_GT(total, 0);
  gst_harness_teardown(h);
}

TEST_F(StreamingTest, CapsChangeReinitialises) {
  GstElement* e = makeElement(
      {{"texture", texture_}, {"region-rect", "40,40,110,110"}, {"stats-interval", "1"}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  EXPECT_EQ(push(h, square_, info_, 0, 4).size(), 4u);
  auto before = stats();
  ASSERT_EQ(before.size(), 4u);
  EXPECT_STREQ(gst_structure_get_string(before[0], "event"), "initialised");
  guint64 index = 0;
  gst_structure_get_uint64(before[3], "frame-index", &index);
  EXPECT_EQ(index, 3u);

  MovingSquare::Geometry g;
  g.frame = cv::Size(240, 180);
  g.side = 60;
  g.start = cv::Point(50, 50);
  const MovingSquare small(g);
  const GstVideoInfo smallInfo = videoInfo(GST_VIDEO_FORMAT_NV12, 240, 180);
  gst_harness_set_src_caps_str(h, capsString(smallInfo).c_str());
  const auto changes = push(h, small, smallInfo, 0, 3);
  ASSERT_EQ(changes.size(), 3u);
  for (const cv::Mat1b& c : changes) EXPECT_EQ(c.size(), g.frame);
  auto after = stats();
  ASSERT_EQ(after.size(), 7u);
  // A fresh engine: counting restarts and the first new frame is the key frame.
  gst_structure_get_uint64(after[4], "frame-index", &index);
  EXPECT_EQ(index, 0u);
  EXPECT_STREQ(gst_structure_get_string(after[4], "event"), "initialised");
  EXPECT_STREQ(gst_structure_get_string(after[6], "state"), "tracking");
  EXPECT_GT(cv::countNonZero(changes.back()(small.rect(2))), small.rect(2).area() / 2);
  EXPECT_TRUE(ofType(GST_MESSAGE_ERROR).empty());
  gst_harness_teardown(h);
}

TEST_F(StreamingTest, ReinitSignalMakesTheNextFrameTheKeyFrame) {
  GstElement* e = makeElement(
      {{"texture", texture_}, {"region-rect", "40,40,110,110"}, {"stats-interval", "1"}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  push(h, square_, info_, 0, 3);
  g_signal_emit_by_name(e, "reinit");
  push(h, square_, info_, 3, 2);
  const auto all = stats();
  ASSERT_EQ(all.size(), 5u);
  EXPECT_STREQ(gst_structure_get_string(all[0], "event"), "initialised");
  EXPECT_STRNE(gst_structure_get_string(all[2], "event"), "initialised");
  EXPECT_STREQ(gst_structure_get_string(all[3], "event"), "initialised");
  EXPECT_STRNE(gst_structure_get_string(all[4], "event"), "initialised");
  gst_harness_teardown(h);
}

TEST_F(StreamingTest, PropertyChangeWhilePlayingTakesEffectAtTheNextFrame) {
  GstElement* e = makeElement({{"texture", texture_},
                               {"region-rect", "40,40,110,110"},
                               {"shading-weight", "0.6"},
                               {"stats-interval", "1"}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  push(h, square_, info_, 0, 2);
  // The same frame twice (no motion), composited with two shading weights.
  GstBuffer* a = gst_harness_push_and_pull(h, bufferFromBgr(square_.frame(1), info_, 2));
  g_object_set(e, "shading-weight", 1.0, nullptr);
  GstBuffer* b = gst_harness_push_and_pull(h, bufferFromBgr(square_.frame(1), info_, 3));
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  const cv::Mat1b diff = changedPixels(a, b, info_);
  EXPECT_GT(cv::countNonZero(diff(square_.rect(1))), square_.rect(1).area() / 4);
  gst_buffer_unref(a);
  gst_buffer_unref(b);
  // Only the look changed: tracking continued, no new key frame.
  const auto all = stats();
  ASSERT_EQ(all.size(), 4u);
  EXPECT_STRNE(gst_structure_get_string(all[3], "event"), "initialised");
  gst_harness_teardown(h);
}

TEST_F(StreamingTest, PropertyStressWhileStreaming) {
  GstElement* e = makeElement(
      {{"texture", texture_}, {"region-rect", "40,40,110,110"}, {"stats-interval", "1"}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  GValue weight = G_VALUE_INIT, angle = G_VALUE_INIT;
  g_value_init(&weight, G_TYPE_DOUBLE);
  g_value_set_double(&weight, 0.25);
  g_value_init(&angle, G_TYPE_DOUBLE);
  g_value_set_double(&angle, 30.0);
  GstHarnessThread* t1 = gst_harness_stress_property_start_full(h, "shading-weight", &weight, 100);
  GstHarnessThread* t2 = gst_harness_stress_property_start_full(h, "texture-angle", &angle, 100);
  const auto changes = push(h, square_, info_, 0, 40);
  const guint sets1 = gst_harness_stress_thread_stop(t1);
  const guint sets2 = gst_harness_stress_thread_stop(t2);
  g_value_unset(&weight);
  g_value_unset(&angle);
  EXPECT_EQ(changes.size(), 40u);
  EXPECT_GT(sets1, 0u);
  EXPECT_GT(sets2, 0u);
  double w = 0, a = 0;
  g_object_get(e, "shading-weight", &w, "texture-angle", &a, nullptr);
  EXPECT_DOUBLE_EQ(w, 0.25);
  EXPECT_DOUBLE_EQ(a, 30.0);
  EXPECT_TRUE(ofType(GST_MESSAGE_ERROR).empty());
  EXPECT_EQ(stats().size(), 40u);
  gst_harness_teardown(h);
}
