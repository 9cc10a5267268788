// SPDX-License-Identifier: GPL-3.0-or-later
// Defects found by probing the element (issue 19): each test failed before its fix.
#include <opencv2/imgproc.hpp>

#include "element_fixture.hpp"
#include "moving_square.hpp"
#include "video_buffers.hpp"

class DefectTest : public ElementFixture {
 protected:
  // Pushes frame `index` (PTS = index frames) and returns the output; the caller unrefs it.
  GstBuffer* pushFrame(GstHarness* h, int index, GstBuffer** reference = nullptr) {
    GstBuffer* in = bufferFromBgr(square_.frame(index), info_, index);
    if (reference) *reference = gst_buffer_copy_deep(in);
    EXPECT_EQ(gst_harness_push(h, in), GST_FLOW_OK) << "frame " << index;
    return gst_harness_pull(h);
  }

  // Share of the square's pixels the output changed at frame `index`.
  double coverage(GstHarness* h, int index) {
    GstBuffer* reference = nullptr;
    GstBuffer* out = pushFrame(h, index, &reference);
    double share = 0;
    if (out) {
      const cv::Rect r = square_.rect(index);
      share = cv::countNonZero(changedPixels(reference, out, info_)(r)) / double(r.area());
      gst_buffer_unref(out);
    }
    gst_buffer_unref(reference);
    return share;
  }

  std::string rectAround(int index, int margin) const {
    const cv::Rect r = square_.rect(index);
    return std::to_string(r.x - margin) + "," + std::to_string(r.y - margin) + "," +
           std::to_string(r.width + 2 * margin) + "," + std::to_string(r.height + 2 * margin);
  }

  std::vector<std::string> events() {
    std::vector<std::string> out;
    for (const GstStructure* s : stats()) out.push_back(gst_structure_get_string(s, "event"));
    return out;
  }

  MovingSquare square_;
  const GstVideoInfo info_ = videoInfo(GST_VIDEO_FORMAT_I420, 320, 240);
};

// Defect 1: odd-width YUY2 was accepted and then never processed.
TEST_F(DefectTest, OddWidthYuy2IsRefusedInTheCaps) {
  GstElement* e = makeElement({{"texture", texture_}, {"region-rect", "50,50,100,100"}});
  ASSERT_NE(e, nullptr);
  GstPad* sink = gst_element_get_static_pad(e, "sink");
  const auto accepts = [sink](GstVideoFormat format, int width) {
    GstCaps* caps = gst_caps_from_string(capsString(videoInfo(format, width, 480)).c_str());
    const bool ok = gst_pad_query_accept_caps(sink, caps);
    gst_caps_unref(caps);
    return ok;
  };
  EXPECT_FALSE(accepts(GST_VIDEO_FORMAT_YUY2, 641));
  EXPECT_TRUE(accepts(GST_VIDEO_FORMAT_YUY2, 640));
  EXPECT_TRUE(accepts(GST_VIDEO_FORMAT_I420, 641));
  EXPECT_TRUE(accepts(GST_VIDEO_FORMAT_BGRx, 641));
  gst_object_unref(sink);
}

// Defect 2: a new texture or placement re-took the key frame and threw the tracked mesh away.
TEST_F(DefectTest, TextureAndPlacementChangesKeepTheTrackedMesh) {
  cv::Mat3b checks(64, 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x)
      checks(y, x) = ((x / 8 + y / 8) % 2) ? cv::Vec3b(250, 250, 250) : cv::Vec3b(10, 10, 10);
  const std::string other = writeImage("checks.png", checks);
  GstElement* e = makeElement(
      {{"texture", texture_}, {"region-rect", rectAround(0, 10)}, {"stats-interval", "1"}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  for (int i = 0; i < 8; ++i) EXPECT_GT(coverage(h, i), 0.6) << "frame " << i;
  g_object_set(e, "texture", other.c_str(), nullptr);
  EXPECT_GT(coverage(h, 8), 0.6);
  g_object_set(e, "texture-angle", 30.0, "texture-scale", 2.0, "texture-offset-x", 7.0, nullptr);
  for (int i = 9; i < 14; ++i) EXPECT_GT(coverage(h, i), 0.6) << "frame " << i;
  const auto ev = events();
  ASSERT_EQ(ev.size(), 14u);
  EXPECT_EQ(ev[0], "initialised");
  for (size_t i = 1; i < ev.size(); ++i) EXPECT_NE(ev[i], "initialised") << "frame " << i;
  // The mesh survived: the same nodes, still tracking.
  const auto all = stats();
  gint before = 0, after = 0;
  gst_structure_get_int(all[7], "nodes", &before);
  gst_structure_get_int(all[13], "nodes", &after);
  EXPECT_EQ(before, after);
  EXPECT_STREQ(gst_structure_get_string(all[13], "state"), "tracking");
  EXPECT_TRUE(ofType(GST_MESSAGE_ERROR).empty());
  gst_harness_teardown(h);
}

// Defect 2: the re-placed map is the map a key frame with that placement would have had.
TEST_F(DefectTest, LivePlacementEqualsPlacementFromTheStart) {
  const std::string rect = rectAround(0, 10);
  GstElement* live =
      makeElement({{"texture", texture_}, {"region-rect", rect}, {"shading", "guo"}});
  GstElement* fresh = makeElement({{"texture", texture_},
                                   {"region-rect", rect},
                                   {"shading", "guo"},
                                   {"texture-angle", "25"},
                                   {"texture-scale", "1.5"},
                                   {"texture-offset-y", "-11"}});
  ASSERT_NE(live, nullptr);
  ASSERT_NE(fresh, nullptr);
  GstHarness* hl = harness(live, info_);
  GstHarness* hf = harness(fresh, info_);
  // The same still frame: the live element keys with the default placement, then changes it.
  gst_buffer_unref(gst_harness_push_and_pull(hl, bufferFromBgr(square_.frame(0), info_, 0)));
  g_object_set(live, "texture-angle", 25.0, "texture-scale", 1.5, "texture-offset-y", -11.0,
               nullptr);
  GstBuffer* a = gst_harness_push_and_pull(hl, bufferFromBgr(square_.frame(0), info_, 1));
  GstBuffer* b = gst_harness_push_and_pull(hf, bufferFromBgr(square_.frame(0), info_, 0));
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  const cv::Rect inner = square_.rect(0) + cv::Point(6, 6) - cv::Size(12, 12);
  const cv::Mat1b differ = changedPixels(a, b, info_)(inner);
  // Sub-pixel tracking noise on a still frame moves a few edge texels, nothing more.
  EXPECT_LT(cv::countNonZero(differ), inner.area() / 10);
  gst_buffer_unref(a);
  gst_buffer_unref(b);
  gst_harness_teardown(hl);
  gst_harness_teardown(hf);
}

// Defect 3: a bad region-rect or region-color while PLAYING stopped the pipeline.
TEST_F(DefectTest, BadRegionWhilePlayingIsRefusedAndTheStreamGoesOn) {
  GstElement* e = makeElement(
      {{"texture", texture_}, {"region-rect", rectAround(0, 10)}, {"stats-interval", "1"}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  for (int i = 0; i < 3; ++i) EXPECT_GT(coverage(h, i), 0.6);
  gst_util_set_object_arg(G_OBJECT(e), "region-rect", "50;50;100;100");
  gst_util_set_object_arg(G_OBJECT(e), "region-color", "#zzzzzz");
  g_object_set(e, "texture-scale", 1e-3, nullptr);  // below the range: GLib refuses it too
  gchar* rect = nullptr;
  gchar* color = nullptr;
  g_object_get(e, "region-rect", &rect, "region-color", &color, nullptr);
  EXPECT_STREQ(rect, rectAround(0, 10).c_str()) << "the previous value stays";
  EXPECT_EQ(color, nullptr);
  g_free(rect);
  g_free(color);
  for (int i = 3; i < 6; ++i) EXPECT_GT(coverage(h, i), 0.6) << "frame " << i;
  EXPECT_TRUE(ofType(GST_MESSAGE_ERROR).empty());
  for (const std::string& ev : events()) EXPECT_NE(ev, "error");
  const auto ev = events();
  for (size_t i = 1; i < ev.size(); ++i) EXPECT_NE(ev[i], "initialised") << "frame " << i;
  gst_harness_teardown(h);
}

// Defect 4: a flushing seek looked like motion and lost the tracking.
TEST_F(DefectTest, FlushingSeekBackRetexturesTheFirstFrameAfterIt) {
  GstElement* e = makeElement(
      {{"texture", texture_}, {"region-rect", rectAround(0, 10)}, {"stats-interval", "1"}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  for (int i = 0; i < 40; ++i) EXPECT_GT(coverage(h, i), 0.6) << "frame " << i;
  // A flushing seek back to the start: the square jumps back 80 px to the left, 40 up.
  ASSERT_TRUE(gst_harness_push_event(h, gst_event_new_flush_start()));
  ASSERT_TRUE(gst_harness_push_event(h, gst_event_new_flush_stop(TRUE)));
  GstSegment segment;
  gst_segment_init(&segment, GST_FORMAT_TIME);
  ASSERT_TRUE(gst_harness_push_event(h, gst_event_new_segment(&segment)));
  for (int i = 0; i < 5; ++i) EXPECT_GT(coverage(h, i), 0.6) << "frame " << i << " after the seek";
  const auto all = stats();
  ASSERT_EQ(all.size(), 45u);
  guint64 index = 99;
  gst_structure_get_uint64(all[40], "frame-index", &index);
  EXPECT_EQ(index, 0u) << "frames are numbered from the segment";
  for (size_t i = 40; i < all.size(); ++i)
    EXPECT_STREQ(gst_structure_get_string(all[i], "state"), "tracking") << "frame " << i;
  gst_harness_teardown(h);
}

// Defect 4: a DISCONT buffer (lost packets, a jump) is a resync too.
TEST_F(DefectTest, DiscontBufferResyncs) {
  GstElement* e = makeElement(
      {{"texture", texture_}, {"region-rect", rectAround(0, 10)}, {"stats-interval", "1"}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  for (int i = 0; i < 40; ++i) gst_buffer_unref(pushFrame(h, i));
  GstBuffer* in = bufferFromBgr(square_.frame(0), info_, 40);
  GstBuffer* reference = gst_buffer_copy_deep(in);
  GST_BUFFER_FLAG_SET(in, GST_BUFFER_FLAG_DISCONT);
  ASSERT_EQ(gst_harness_push(h, in), GST_FLOW_OK);
  GstBuffer* out = gst_harness_pull(h);
  ASSERT_NE(out, nullptr);
  const cv::Rect r = square_.rect(0);
  EXPECT_GT(cv::countNonZero(changedPixels(reference, out, info_)(r)), r.area() * 6 / 10);
  gst_buffer_unref(out);
  gst_buffer_unref(reference);
  gst_harness_teardown(h);
}

// Defect 5: a huge texture took 23 s and 4 GB; now too large is refused, large is downscaled.
TEST_F(DefectTest, TextureAboveTheHardLimitIsRefusedNamingItsSize) {
  const std::string huge = writeImage("wide.png", cv::Mat3b(2, 16385, cv::Vec3b(1, 2, 3)));
  GstElement* e = makeElement({{"texture", huge}, {"region-rect", "50,50,100,100"}});
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(gst_element_set_state(e, GST_STATE_PAUSED), GST_STATE_CHANGE_FAILURE);
  gst_element_set_state(e, GST_STATE_NULL);
  const auto errors = ofType(GST_MESSAGE_ERROR);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0]->domain, GST_RESOURCE_ERROR);
  EXPECT_EQ(errors[0]->code, int(GST_RESOURCE_ERROR_SETTINGS));
  EXPECT_NE(errors[0]->text.find("16385x2"), std::string::npos) << errors[0]->text;
}

TEST_F(DefectTest, LargeTextureIsDownscaledWithAWarningAndKeepsItsLook) {
  // Vertical stripes 16 px wide in an 8192 px wide file: downscaled to 4096 they are 8 texels
  // wide, and the texture coordinates must follow, so that they still cover 16 image px.
  cv::Mat3b wide(64, 8192);
  for (int x = 0; x < wide.cols; ++x)
    wide.col(x).setTo((x / 16) % 2 ? cv::Vec3b(240, 240, 240) : cv::Vec3b(20, 20, 20));
  const std::string big = writeImage("big.png", wide);
  GstElement* e =
      makeElement({{"texture", big}, {"region-rect", rectAround(0, 10)}, {"shading-weight", "1"}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  GstBuffer* out = gst_harness_push_and_pull(h, bufferFromBgr(square_.frame(0), info_, 0));
  ASSERT_NE(out, nullptr);
  GstMapInfo map;
  gst_buffer_map(out, &map, GST_MAP_READ);
  const cv::Rect r = square_.rect(0);
  const uint8_t* row = map.data + (r.y + r.height / 2) * GST_VIDEO_INFO_PLANE_STRIDE(&info_, 0);
  // Mean length of the runs between light/dark changes, ignoring the partial first and last.
  std::vector<int> changes;
  for (int x = r.x + 5; x < r.x + r.width - 5; ++x)
    if ((row[x] > 128) != (row[x - 1] > 128)) changes.push_back(x);
  gst_buffer_unmap(out, &map);
  gst_buffer_unref(out);
  ASSERT_GE(changes.size(), 3u) << "no stripes on the square";
  const double run = double(changes.back() - changes.front()) / double(changes.size() - 1);
  EXPECT_NEAR(run, 16.0, 2.0) << "the stripes changed width";
  const auto warnings = ofType(GST_MESSAGE_WARNING);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0]->text.find("downscaled"), std::string::npos) << warnings[0]->text;
  EXPECT_NE(warnings[0]->text.find("8192x64"), std::string::npos) << warnings[0]->text;
  EXPECT_TRUE(ofType(GST_MESSAGE_ERROR).empty());
  gst_harness_teardown(h);
}

// Defect 7: a key-frame beyond the end passed everything through silently.
TEST_F(DefectTest, EosBeforeTheKeyFrameWarns) {
  GstElement* e =
      makeElement({{"texture", texture_}, {"region-rect", "50,50,100,100"}, {"key-frame", "1000"}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  for (int i = 0; i < 3; ++i) gst_buffer_unref(pushFrame(h, i));
  ASSERT_TRUE(gst_harness_push_event(h, gst_event_new_eos()));
  const auto warnings = ofType(GST_MESSAGE_WARNING);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0]->text.find("1000"), std::string::npos) << warnings[0]->text;
  gst_harness_teardown(h);
}

TEST_F(DefectTest, EosAfterTheKeyFrameIsQuiet) {
  GstElement* e = makeElement({{"texture", texture_}, {"region-rect", "50,50,100,100"}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  for (int i = 0; i < 3; ++i) gst_buffer_unref(pushFrame(h, i));
  ASSERT_TRUE(gst_harness_push_event(h, gst_event_new_eos()));
  EXPECT_TRUE(ofType(GST_MESSAGE_WARNING).empty());
  gst_harness_teardown(h);
}

// The per-frame spring mapping's temporal smoothing needs the next frame: the element holds one,
// so each buffer leaves with the next one and the last at EOS, every one with its own timestamp
// and in order, and the latency query reports one frame more than upstream's.
TEST_F(DefectTest, SpringPerFrameHoldsOneFrameAndReportsItsLatency) {
  GstElement* e = makeElement({{"texture", texture_},
                               {"region-rect", rectAround(0, 10)},
                               {"mapping", "spring"},
                               {"spring-per-frame", "true"}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  const GstClockTime frame = gst_util_uint64_scale_int(GST_SECOND, 1, 30);
  gst_harness_set_upstream_latency(h, 0);
  const int n = 5;
  std::vector<GstClockTime> out;
  // Each output is frame i's own result: retextured where frame i's square is.
  auto take = [&](GstBuffer* b) {
    const int i = static_cast<int>(out.size());
    out.push_back(GST_BUFFER_PTS(b));
    GstBuffer* in = bufferFromBgr(square_.frame(i), info_, i);
    const cv::Rect r = square_.rect(i);
    EXPECT_GT(cv::countNonZero(changedPixels(in, b, info_)(r)), r.area() / 2) << "output " << i;
    gst_buffer_unref(in);
    gst_buffer_unref(b);
  };
  for (int i = 0; i < n; ++i) {
    ASSERT_EQ(gst_harness_push(h, bufferFromBgr(square_.frame(i), info_, i)), GST_FLOW_OK) << i;
    while (GstBuffer* b = gst_harness_try_pull(h)) take(b);
    EXPECT_EQ(out.size(), static_cast<size_t>(i)) << "after frame " << i;
  }
  EXPECT_EQ(gst_harness_query_latency(h), frame);
  ASSERT_TRUE(gst_harness_push_event(h, gst_event_new_eos()));
  while (GstBuffer* b = gst_harness_try_pull(h)) take(b);
  ASSERT_EQ(out.size(), static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) EXPECT_EQ(out[i], i * frame) << i;
  EXPECT_TRUE(ofType(GST_MESSAGE_WARNING).empty());
  gst_harness_teardown(h);
}
