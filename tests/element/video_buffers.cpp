// SPDX-License-Identifier: GPL-3.0-or-later
// Test helpers: BGR images to raw video buffers of any format, and per-pixel change maps.
#include "video_buffers.hpp"

#include <opencv2/imgproc.hpp>

GstVideoInfo videoInfo(GstVideoFormat format, int width, int height) {
  GstVideoInfo info;
  gst_video_info_set_format(&info, format, width, height);
  GST_VIDEO_INFO_FPS_N(&info) = 30;
  GST_VIDEO_INFO_FPS_D(&info) = 1;
  return info;
}

std::string capsString(const GstVideoInfo& info) {
  GstCaps* caps = gst_video_info_to_caps(&info);
  gchar* text = gst_caps_to_string(caps);
  std::string out = text;
  g_free(text);
  gst_caps_unref(caps);
  return out;
}

GstBuffer* bufferFromBgr(const cv::Mat3b& bgr, const GstVideoInfo& info, int index) {
  GstVideoInfo bgrInfo = videoInfo(GST_VIDEO_FORMAT_BGR, bgr.cols, bgr.rows);
  GstBuffer* in = gst_buffer_new_allocate(nullptr, GST_VIDEO_INFO_SIZE(&bgrInfo), nullptr);
  GstVideoFrame src;
  gst_video_frame_map(&src, &bgrInfo, in, GST_MAP_WRITE);
  for (int y = 0; y < bgr.rows; ++y)
    memcpy(static_cast<uint8_t*>(GST_VIDEO_FRAME_PLANE_DATA(&src, 0)) +
               y * GST_VIDEO_FRAME_PLANE_STRIDE(&src, 0),
           bgr.ptr(y), bgr.cols * 3);

  GstBuffer* out = gst_buffer_new_allocate(nullptr, GST_VIDEO_INFO_SIZE(&info), nullptr);
  GstVideoFrame dst;
  gst_video_frame_map(&dst, &info, out, GST_MAP_WRITE);
  GstVideoInfo infoCopy = info;
  GstVideoConverter* converter = gst_video_converter_new(
      &bgrInfo, &infoCopy,
      gst_structure_new("options", GST_VIDEO_CONVERTER_OPT_DITHER_METHOD,
                        GST_TYPE_VIDEO_DITHER_METHOD, GST_VIDEO_DITHER_NONE,
                        GST_VIDEO_CONVERTER_OPT_THREADS, G_TYPE_UINT, 1u, nullptr));
  gst_video_converter_frame(converter, &src, &dst);
  gst_video_converter_free(converter);
  gst_video_frame_unmap(&dst);
  gst_video_frame_unmap(&src);
  gst_buffer_unref(in);

  const GstClockTime duration = gst_util_uint64_scale_int(GST_SECOND, 1, 30);
  GST_BUFFER_PTS(out) = index * duration;
  GST_BUFFER_DURATION(out) = duration;
  return out;
}

cv::Mat1b changedPixels(GstBuffer* a, GstBuffer* b, const GstVideoInfo& info) {
  const int width = GST_VIDEO_INFO_WIDTH(&info), height = GST_VIDEO_INFO_HEIGHT(&info);
  cv::Mat1b changed(height, width, uchar(0));
  GstVideoFrame fa, fb;
  GstVideoInfo ia = info, ib = info;
  gst_video_frame_map(&fa, &ia, a, GST_MAP_READ);
  gst_video_frame_map(&fb, &ib, b, GST_MAP_READ);
  const GstVideoFormatInfo* finfo = info.finfo;
  for (guint c = 0; c < GST_VIDEO_FORMAT_INFO_N_COMPONENTS(finfo); ++c) {
    const int cw = GST_VIDEO_FRAME_COMP_WIDTH(&fa, c), ch = GST_VIDEO_FRAME_COMP_HEIGHT(&fa, c);
    const int wsub = GST_VIDEO_FORMAT_INFO_W_SUB(finfo, c);
    const int hsub = GST_VIDEO_FORMAT_INFO_H_SUB(finfo, c);
    const int pstride = GST_VIDEO_FRAME_COMP_PSTRIDE(&fa, c);
    for (int y = 0; y < ch; ++y) {
      const uint8_t* ra =
          GST_VIDEO_FRAME_COMP_DATA(&fa, c) + y * GST_VIDEO_FRAME_COMP_STRIDE(&fa, c);
      const uint8_t* rb =
          GST_VIDEO_FRAME_COMP_DATA(&fb, c) + y * GST_VIDEO_FRAME_COMP_STRIDE(&fb, c);
      for (int x = 0; x < cw; ++x) {
        if (ra[x * pstride] == rb[x * pstride]) continue;
        // A subsampled sample covers a block of pixels: mark them all.
        const cv::Rect block(x << wsub, y << hsub, 1 << wsub, 1 << hsub);
        changed(block & cv::Rect(0, 0, width, height)).setTo(255);
      }
    }
  }
  gst_video_frame_unmap(&fb);
  gst_video_frame_unmap(&fa);
  return changed;
}

cv::Point2d centroid(const cv::Mat1b& map) {
  const cv::Moments m = cv::moments(map, true);
  if (m.m00 <= 0) return cv::Point2d(-1, -1);
  return cv::Point2d(m.m10 / m.m00, m.m01 / m.m00);
}
