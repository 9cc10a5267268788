// SPDX-License-Identifier: GPL-3.0-or-later
// ContactSheet: two rows (input above, output below), one column per picked frame, labelled.
#include "contact_sheet.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace retexture_clip {

using retexture::FrameView;
using retexture::PixelFormat;
using retexture::Status;

namespace {
constexpr int kLabelHeight = 22;
}

std::vector<uint64_t> ContactSheet::pick(uint64_t count, uint64_t keyFrame, int columns) {
  std::vector<uint64_t> frames;
  if (count == 0) return frames;
  const uint64_t others = static_cast<uint64_t>(std::max(columns - 1, 1));
  if (count <= others + 1) {
    for (uint64_t i = 0; i < count; ++i) frames.push_back(i);
    return frames;
  }
  for (uint64_t i = 0; i < others; ++i)
    frames.push_back(others == 1 ? 0 : i * (count - 1) / (others - 1));
  if (keyFrame < count) frames.push_back(keyFrame);
  std::sort(frames.begin(), frames.end());
  frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
  return frames;
}

cv::Mat ContactSheet::toBgr(const FrameView& frame) {
  cv::Mat bgr;
  const int w = frame.width & ~1, h = frame.height & ~1;
  if (frame.format == PixelFormat::I420) {
    // cvtColor wants the three planes one after the other without padding.
    cv::Mat yuv(h * 3 / 2, w, CV_8UC1);
    for (int y = 0; y < h; ++y)
      std::copy_n(frame.data[0] + static_cast<size_t>(y) * frame.stride[0], w, yuv.ptr(y));
    uint8_t* chroma = yuv.ptr(h);
    for (int p = 1; p < 3; ++p)
      for (int y = 0; y < h / 2; ++y, chroma += w / 2)
        std::copy_n(frame.data[p] + static_cast<size_t>(y) * frame.stride[p], w / 2, chroma);
    cv::cvtColor(yuv, bgr, cv::COLOR_YUV2BGR_I420);
    return bgr;
  }
  const int type = retexture::bytesPerPixel(frame.format) == 4 ? CV_8UC4 : CV_8UC3;
  const cv::Mat packed(frame.height, frame.width, type, frame.data[0], frame.stride[0]);
  switch (frame.format) {
    case PixelFormat::BGR:
      bgr = packed.clone();
      break;
    case PixelFormat::RGB:
      cv::cvtColor(packed, bgr, cv::COLOR_RGB2BGR);
      break;
    case PixelFormat::BGRx:
    case PixelFormat::BGRA:
      cv::cvtColor(packed, bgr, cv::COLOR_BGRA2BGR);
      break;
    case PixelFormat::RGBx:
    case PixelFormat::RGBA:
      cv::cvtColor(packed, bgr, cv::COLOR_RGBA2BGR);
      break;
    default:
      break;  // not produced by the decoder or the engine here
  }
  return bgr;
}

ContactSheet::ContactSheet(uint64_t count, uint64_t keyFrame, int columns, int thumbWidth)
    : keyFrame_(keyFrame), thumbWidth_(thumbWidth), frames_(pick(count, keyFrame, columns)) {
  after_.resize(frames_.size());
}

bool ContactSheet::wants(uint64_t index) const {
  return std::binary_search(frames_.begin(), frames_.end(), index);
}

cv::Mat ContactSheet::thumbnail(const FrameView& frame) const {
  const cv::Mat bgr = toBgr(frame);
  if (bgr.empty()) return bgr;
  const int width = std::min(thumbWidth_, bgr.cols);
  const int height = std::max(1, bgr.rows * width / bgr.cols);
  cv::Mat thumb;
  cv::resize(bgr, thumb, cv::Size(width, height), 0, 0, cv::INTER_AREA);
  return thumb;
}

void ContactSheet::addAfter(uint64_t index, const FrameView& frame) {
  const auto it = std::lower_bound(frames_.begin(), frames_.end(), index);
  if (it == frames_.end() || *it != index) return;
  after_[it - frames_.begin()] = thumbnail(frame);
}

cv::Mat ContactSheet::cell(const cv::Mat& thumb, const std::string& label) const {
  cv::Mat out(thumb.rows + kLabelHeight, thumb.cols, CV_8UC3, cv::Scalar(24, 24, 24));
  thumb.copyTo(out(cv::Rect(0, kLabelHeight, thumb.cols, thumb.rows)));
  cv::putText(out, label, cv::Point(6, kLabelHeight - 6), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return out;
}

Status ContactSheet::write(retexture::ClipFrames& input, const std::string& path) {
  std::vector<cv::Mat> top, bottom;
  for (size_t i = 0; i < frames_.size(); ++i) {
    FrameView view;
    if (Status st = input.frame(frames_[i], view); !st) return st;
    const cv::Mat before = thumbnail(view);
    if (before.empty() || after_[i].empty() || after_[i].size() != before.size())
      return Status::error("the contact sheet is missing frame " + std::to_string(frames_[i]),
                           retexture::StatusCode::Internal);
    const std::string name =
        (frames_[i] == keyFrame_ ? "key frame " : "frame ") + std::to_string(frames_[i]);
    top.push_back(cell(before, name + " before"));
    bottom.push_back(cell(after_[i], name + " after"));
  }
  if (top.empty())
    return Status::error("the contact sheet has no frames", retexture::StatusCode::Empty);
  cv::Mat rows[2], sheet;
  cv::hconcat(top, rows[0]);
  cv::hconcat(bottom, rows[1]);
  cv::vconcat(rows, 2, sheet);
  std::vector<uint8_t> png;
  if (!cv::imencode(".png", sheet, png))
    return Status::error("cannot encode the contact sheet", retexture::StatusCode::Internal);
  std::FILE* file = std::fopen(path.c_str(), "wb");
  const bool ok = file && std::fwrite(png.data(), 1, png.size(), file) == png.size();
  if (file && std::fclose(file) != 0) return Status::error("cannot write " + path);
  return ok ? Status::success()
            : Status::error("cannot write " + path, retexture::StatusCode::NotFound);
}

}  // namespace retexture_clip
