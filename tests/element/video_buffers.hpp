// SPDX-License-Identifier: GPL-3.0-or-later
// Test helpers: BGR images to raw video buffers of any format, and per-pixel change maps.
#pragma once

#include <gst/video/video.h>

#include <opencv2/core.hpp>
#include <string>

GstVideoInfo videoInfo(GstVideoFormat format, int width, int height);
std::string capsString(const GstVideoInfo& info);

// A new buffer in info's format (converted by GStreamer's own converter), PTS = index frames.
GstBuffer* bufferFromBgr(const cv::Mat3b& bgr, const GstVideoInfo& info, int index = 0);

// 255 where any component sample covering the pixel differs between a and b (at luma size).
cv::Mat1b changedPixels(GstBuffer* a, GstBuffer* b, const GstVideoInfo& info);

// Centroid of the non-zero pixels; (-1, -1) if there are none.
cv::Point2d centroid(const cv::Mat1b& map);
