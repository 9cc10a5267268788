// SPDX-License-Identifier: GPL-3.0-or-later
// Tracking through the element: the retextured pixels follow a moving square, nothing else changes.
#include <opencv2/imgproc.hpp>

#include "element_fixture.hpp"
#include "moving_square.hpp"
#include "video_buffers.hpp"

class TrackingTest : public ElementFixture {
 protected:
  // Pushes 30 frames of the square moving 2 px/frame and checks every output frame.
  void run(GstElement* e, GstVideoFormat format) {
    const GstVideoInfo info =
        videoInfo(format, square_.geometry().frame.width, square_.geometry().frame.height);
    GstHarness* h = harness(e, info);
    for (int i = 0; i < 30; ++i) {
      GstBuffer* in = bufferFromBgr(square_.frame(i), info, i);
      GstBuffer* reference = gst_buffer_copy_deep(in);
      ASSERT_EQ(gst_harness_push(h, in), GST_FLOW_OK) << "frame " << i;
      GstBuffer* out = gst_harness_pull(h);
      ASSERT_NE(out, nullptr) << "frame " << i;
      const cv::Mat1b changed = changedPixels(reference, out, info);
      gst_buffer_unref(reference);
      gst_buffer_unref(out);

      const cv::Rect square = square_.rect(i);
      cv::Rect near = square - cv::Point(3, 3);
      near += cv::Size(6, 6);
      cv::Mat1b far(changed.size(), uchar(255));
      far(near & cv::Rect(cv::Point(), far.size())).setTo(0);
      EXPECT_EQ(cv::countNonZero(changed & far), 0)
          << "frame " << i << ": pixels more than 3 px outside the square changed";
      EXPECT_GT(cv::countNonZero(changed(square)), square.area() * 6 / 10)
          << "frame " << i << ": the square was not retextured";
      const cv::Point2d c = centroid(changed), expected = square_.centre(i);
      EXPECT_LE(cv::norm(c - expected), 2.0)
          << "frame " << i << ": changed pixels centred at " << c << ", square at " << expected;
    }
    EXPECT_TRUE(ofType(GST_MESSAGE_ERROR).empty());
    EXPECT_TRUE(ofType(GST_MESSAGE_WARNING).empty());
    for (const GstStructure* s : stats())
      EXPECT_STREQ(gst_structure_get_string(s, "state"), "tracking") << gst_structure_to_string(s);
    gst_harness_teardown(h);
  }

  MovingSquare square_;
};

TEST_F(TrackingTest, I420FollowsTheSquareFromAMask) {
  const std::string mask = writeImage("mask.png", square_.mask(0));
  GstElement* e =
      makeElement({{"texture", texture_}, {"region-mask", mask}, {"stats-interval", "1"}});
  ASSERT_NE(e, nullptr);
  run(e, GST_VIDEO_FORMAT_I420);
}

TEST_F(TrackingTest, BGRxFollowsTheSquareFromARect) {
  const cv::Rect r = square_.rect(0);
  const std::string rect = std::to_string(r.x - 10) + "," + std::to_string(r.y - 10) + "," +
                           std::to_string(r.width + 20) + "," + std::to_string(r.height + 20);
  GstElement* e =
      makeElement({{"texture", texture_}, {"region-rect", rect}, {"stats-interval", "1"}});
  ASSERT_NE(e, nullptr);
  run(e, GST_VIDEO_FORMAT_BGRx);
}
