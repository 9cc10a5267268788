// SPDX-License-Identifier: GPL-3.0-or-later
// GStreamer conventions: passthrough without copies, controllable look, stream frame numbers.
#include <gst/base/gstbasetransform.h>
#include <gst/controller/gstdirectcontrolbinding.h>
#include <gst/controller/gstinterpolationcontrolsource.h>

#include <opencv2/imgproc.hpp>

#include "element_fixture.hpp"
#include "moving_square.hpp"
#include "video_buffers.hpp"

class ConventionTest : public ElementFixture {
 protected:
  // Pushes frame `index` while holding a second reference to it, as a tee before the element
  // does; true if the element handed on that same buffer (no copy, no write).
  bool pushedUncopied(GstHarness* h, int index) {
    GstBuffer* in = bufferFromBgr(square_.frame(index), info_, index);
    gst_buffer_ref(in);  // the tee's other branch
    EXPECT_EQ(gst_harness_push(h, in), GST_FLOW_OK);
    GstBuffer* out = gst_harness_pull(h);
    const bool same = out == in;
    if (out) gst_buffer_unref(out);
    gst_buffer_unref(in);
    return same;
  }

  // Mean absolute luma difference between two I420 buffers inside rect.
  double lumaDifference(GstBuffer* a, GstBuffer* b, const cv::Rect& rect) {
    GstMapInfo ma, mb;
    gst_buffer_map(a, &ma, GST_MAP_READ);
    gst_buffer_map(b, &mb, GST_MAP_READ);
    const int stride = GST_VIDEO_INFO_PLANE_STRIDE(&info_, 0);
    const cv::Mat1b ya(info_.height, info_.width, ma.data, stride);
    const cv::Mat1b yb(info_.height, info_.width, mb.data, stride);
    cv::Mat1b diff;
    cv::absdiff(ya(rect), yb(rect), diff);
    const double mean = cv::mean(diff)[0];
    gst_buffer_unmap(a, &ma);
    gst_buffer_unmap(b, &mb);
    return mean;
  }

  MovingSquare square_;
  const GstVideoInfo info_ = videoInfo(GST_VIDEO_FORMAT_I420, 320, 240);
};

TEST_F(ConventionTest, NoRegionIsPassthroughAndDoesNotCopyATeedBuffer) {
  GstElement* e = makeElement({{"texture", texture_}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(pushedUncopied(h, i)) << "frame " << i;
  EXPECT_TRUE(gst_base_transform_is_passthrough(GST_BASE_TRANSFORM(e)));
  EXPECT_TRUE(ofType(GST_MESSAGE_ERROR).empty());
  // Told once that nothing will happen, naming the properties that would make it happen.
  const auto warnings = ofType(GST_MESSAGE_WARNING);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0]->text.find("region-rect"), std::string::npos) << warnings[0]->text;
  gst_harness_teardown(h);
}

TEST_F(ConventionTest, BeforeTheKeyFrameIsPassthroughThenRetextures) {
  GstElement* e =
      makeElement({{"texture", texture_}, {"region-rect", "50,50,100,100"}, {"key-frame", "3"}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(pushedUncopied(h, i)) << "frame " << i;
  // Frame 3 is the key frame: it is written, so the teed buffer must be copied.
  EXPECT_FALSE(pushedUncopied(h, 3));
  EXPECT_FALSE(gst_base_transform_is_passthrough(GST_BASE_TRANSFORM(e)));
  gst_harness_teardown(h);
}

TEST_F(ConventionTest, ControllerFadesShadingWeight) {
  const cv::Rect r = square_.rect(0);
  const std::string rect = std::to_string(r.x - 10) + "," + std::to_string(r.y - 10) + "," +
                           std::to_string(r.width + 20) + "," + std::to_string(r.height + 20);
  // Eq. 12 (shading=guo) keeps the image's luma at weight 0, which is what the fade ends on.
  GstElement* e = makeElement({{"texture", texture_}, {"region-rect", rect}, {"shading", "guo"}});
  ASSERT_NE(e, nullptr);
  GstControlSource* cs = gst_interpolation_control_source_new();
  g_object_set(cs, "mode", GST_INTERPOLATION_MODE_LINEAR, nullptr);
  // A direct binding maps 0..1 onto the property's range, which is 0..1 for shading-weight.
  GstTimedValueControlSource* tv = GST_TIMED_VALUE_CONTROL_SOURCE(cs);
  gst_timed_value_control_source_set(tv, 0, 1.0);
  gst_timed_value_control_source_set(tv, 2 * GST_SECOND, 0.0);
  ASSERT_TRUE(gst_object_add_control_binding(
      GST_OBJECT(e), gst_direct_control_binding_new(GST_OBJECT(e), "shading-weight", cs)));
  gst_object_unref(cs);

  // The same still frame for 2 s at 30 fps: only the weight changes. At weight 0 the image's
  // luma is kept; at 1 the texture's. The luma difference from the input follows the weight.
  GstHarness* h = harness(e, info_);
  const cv::Rect inner(r.x + 8, r.y + 8, r.width - 16, r.height - 16);
  std::vector<double> diffs;
  for (int i = 0; i <= 60; ++i) {
    GstBuffer* in = bufferFromBgr(square_.frame(0), info_, i);
    GstBuffer* reference = gst_buffer_copy_deep(in);
    ASSERT_EQ(gst_harness_push(h, in), GST_FLOW_OK);
    GstBuffer* out = gst_harness_pull(h);
    ASSERT_NE(out, nullptr);
    diffs.push_back(lumaDifference(reference, out, inner));
    gst_buffer_unref(out);
    gst_buffer_unref(reference);
  }
  double weight = -1;
  g_object_get(e, "shading-weight", &weight, nullptr);
  EXPECT_NEAR(weight, 0.0, 1e-6) << "the controller did not drive the property";
  ASSERT_GT(diffs[0], 20.0) << "the texture's luma should differ clearly from the image's";
  EXPECT_LT(diffs[60], 1.5) << "at weight 0 the image's luma stays";
  for (int i = 0; i <= 60; i += 5) {
    const double expected = diffs[0] * (1.0 - i / 60.0);
    EXPECT_NEAR(diffs[i], expected, 0.1 * diffs[0] + 1.0) << "frame " << i;
  }
  for (int i = 1; i <= 60; ++i) EXPECT_LE(diffs[i], diffs[i - 1] + 0.5) << "frame " << i;
  EXPECT_TRUE(ofType(GST_MESSAGE_ERROR).empty());
  gst_harness_teardown(h);
}

TEST_F(ConventionTest, KeyFrameIsAStreamFrameNumber) {
  // The stream starts at frame 10 (a segment from 10/30 s, e.g. after a seek): with key-frame 10
  // the first buffer is the key frame and the stats number frames from the stream.
  GstElement* e = makeElement({{"texture", texture_},
                               {"region-rect", "50,50,100,100"},
                               {"key-frame", "10"},
                               {"stats-interval", "1"}});
  ASSERT_NE(e, nullptr);
  GstHarness* h = harness(e, info_);
  GstSegment segment;
  gst_segment_init(&segment, GST_FORMAT_TIME);
  segment.start = segment.time = 10 * gst_util_uint64_scale_int(GST_SECOND, 1, 30);
  ASSERT_TRUE(gst_harness_push_event(h, gst_event_new_segment(&segment)));
  for (int i = 10; i < 13; ++i) {
    GstBuffer* out = gst_harness_push_and_pull(h, bufferFromBgr(square_.frame(i), info_, i));
    ASSERT_NE(out, nullptr);
    gst_buffer_unref(out);
  }
  const auto all = stats();
  ASSERT_EQ(all.size(), 3u);
  EXPECT_STREQ(gst_structure_get_string(all[0], "event"), "initialised");
  guint64 index = 0;
  gst_structure_get_uint64(all[0], "frame-index", &index);
  EXPECT_EQ(index, 10u);
  gst_harness_teardown(h);
}
