// SPDX-License-Identifier: GPL-3.0-or-later
// Caps: every supported format negotiates, is processed in place and comes out unchanged in caps.
#include <opencv2/imgproc.hpp>

#include "element_fixture.hpp"
#include "moving_square.hpp"
#include "video_buffers.hpp"

namespace {

const GstVideoFormat kFormats[] = {
    GST_VIDEO_FORMAT_I420, GST_VIDEO_FORMAT_NV12, GST_VIDEO_FORMAT_YUY2,
    GST_VIDEO_FORMAT_BGR,  GST_VIDEO_FORMAT_RGB,  GST_VIDEO_FORMAT_BGRx,
    GST_VIDEO_FORMAT_RGBx, GST_VIDEO_FORMAT_BGRA, GST_VIDEO_FORMAT_RGBA,
};

}  // namespace

class CapsTest : public ElementFixture, public ::testing::WithParamInterface<GstVideoFormat> {};

TEST_P(CapsTest, NegotiatesAndRetexturesInPlace) {
  const MovingSquare square;
  const std::string mask = writeImage("mask.png", square.mask(0));
  GstElement* e = makeElement({{"texture", texture_}, {"region-mask", mask}});
  ASSERT_NE(e, nullptr);
  const GstVideoInfo info = videoInfo(GetParam(), 320, 240);
  GstHarness* h = harness(e, info);

  for (int i = 0; i < 3; ++i) {
    GstBuffer* in = bufferFromBgr(square.frame(i), info, i);
    GstBuffer* reference = gst_buffer_copy_deep(in);
    ASSERT_EQ(gst_harness_push(h, in), GST_FLOW_OK) << "frame " << i;
    GstBuffer* out = gst_harness_pull(h);
    ASSERT_NE(out, nullptr);
    EXPECT_EQ(gst_buffer_get_size(out), GST_VIDEO_INFO_SIZE(&info));

    const cv::Mat1b changed = changedPixels(reference, out, info);
    cv::Mat1b outside(changed.size(), uchar(255));
    cv::Rect near = square.rect(i);
    near -= cv::Point(3, 3);
    near += cv::Size(6, 6);
    outside(near).setTo(0);
    EXPECT_EQ(cv::countNonZero(changed & outside), 0)
        << "frame " << i << ": pixels far outside changed";
    EXPECT_GT(cv::countNonZero(changed), square.rect(i).area() / 2)
        << "frame " << i << " not retextured";
    gst_buffer_unref(reference);
    gst_buffer_unref(out);
  }

  GstCaps* expected = gst_video_info_to_caps(&info);
  GstCaps* got = gst_pad_get_current_caps(h->sinkpad);
  ASSERT_NE(got, nullptr);
  EXPECT_TRUE(gst_caps_is_equal(got, expected)) << capsString(info);
  gst_caps_unref(got);
  gst_caps_unref(expected);
  EXPECT_TRUE(ofType(GST_MESSAGE_ERROR).empty());
  gst_harness_teardown(h);
}

INSTANTIATE_TEST_SUITE_P(AllFormats, CapsTest, ::testing::ValuesIn(kFormats),
                         [](const ::testing::TestParamInfo<GstVideoFormat>& p) {
                           return std::string(gst_video_format_to_string(p.param));
                         });

using CapsRefusalTest = ElementFixture;

TEST_F(CapsRefusalTest, AcceptsOnlyTheSupportedFormats) {
  GstElement* e = makeElement({});
  ASSERT_NE(e, nullptr);
  GstPad* sink = gst_element_get_static_pad(e, "sink");
  for (GstVideoFormat f : kFormats) {
    GstVideoInfo info = videoInfo(f, 64, 48);
    GstCaps* caps = gst_video_info_to_caps(&info);
    EXPECT_TRUE(gst_pad_query_accept_caps(sink, caps)) << gst_video_format_to_string(f);
    gst_caps_unref(caps);
  }
  for (GstVideoFormat f : {GST_VIDEO_FORMAT_GRAY8, GST_VIDEO_FORMAT_Y444, GST_VIDEO_FORMAT_UYVY,
                           GST_VIDEO_FORMAT_I420_10LE}) {
    GstVideoInfo info = videoInfo(f, 64, 48);
    GstCaps* caps = gst_video_info_to_caps(&info);
    EXPECT_FALSE(gst_pad_query_accept_caps(sink, caps)) << gst_video_format_to_string(f);
    gst_caps_unref(caps);
  }
  gst_object_unref(sink);
}

TEST_F(CapsRefusalTest, UnsupportedFormatIsNotNegotiated) {
  const MovingSquare square;
  GstElement* e = makeElement({{"texture", texture_}, {"region-rect", "50,50,100,100"}});
  ASSERT_NE(e, nullptr);
  const GstVideoInfo info = videoInfo(GST_VIDEO_FORMAT_Y444, 320, 240);
  GstHarness* h = harness(e, info);
  EXPECT_EQ(gst_harness_push(h, bufferFromBgr(square.frame(0), info)), GST_FLOW_NOT_NEGOTIATED);
  gst_harness_teardown(h);
}
