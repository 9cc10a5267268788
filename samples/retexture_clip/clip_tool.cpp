// SPDX-License-Identifier: GPL-3.0-or-later
// ClipTool: the order of retexture-clip's work, and what it tells the user on the way.
#include "clip_tool.hpp"

#include <opencv2/imgcodecs.hpp>

#include "clip_writer.hpp"

namespace retexture_clip {

using retexture::Status;

namespace {

const char* passName(retexture::ClipPass pass) {
  switch (pass) {
    case retexture::ClipPass::Forward:
      return "forward";
    case retexture::ClipPass::Backward:
      return "backward";
    case retexture::ClipPass::Render:
      return "render+encode";
  }
  return "?";
}

}  // namespace

ClipTool::ClipTool(const ClipToolOptions& options, const std::atomic<bool>& interrupted)
    : options_(options),
      interrupted_(interrupted),
      meter_(ProgressMeter::modeFor(stderr, options.quiet)) {}

Status ClipTool::run() {
  // The config (texture, masks) is checked before the clip is decoded.
  retexture::ClipConfig config = options_.clip;
  config.overlay = !options_.overlayPath.empty();
  retexturer_ = std::make_unique<retexture::ClipRetexturer>(config);
  if (!retexturer_->valid()) return retexturer_->error();
  Status st = stageOutputs();
  if (st) st = decode();
  if (st) st = checkKeyFrames();
  if (st) st = openEncoders();
  if (st) st = retexture();
  if (st) st = finishOutputs();
  if (!st) meter_.abandon();
  if (!st && interrupted_) return Status::error("interrupted; no output was written");
  return st;
}

Status ClipTool::stageOutputs() {
  if (Status st = output_.open(options_.output); !st) return st;
  if (!options_.overlayPath.empty())
    if (Status st = overlayOutput_.open(options_.overlayPath); !st) return st;
  if (!options_.contactSheetPath.empty())
    if (Status st = sheetOutput_.open(options_.contactSheetPath); !st) return st;
  return Status::success();
}

Status ClipTool::checkMask(const std::string& path, const char* option) const {
  const cv::Mat mask = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (mask.empty())
    return Status::error(std::string(option) + ": cannot read the image '" + path + "'");
  const int width = decoder_.info().width, height = decoder_.info().height;
  if (mask.cols != width || mask.rows != height)
    return Status::error(std::string(option) + " '" + path + "' is " + std::to_string(mask.cols) +
                         "x" + std::to_string(mask.rows) + ", the video is " +
                         std::to_string(width) + "x" + std::to_string(height));
  return Status::success();
}

Status ClipTool::decode() {
  ClipDecoder::Options options;
  options.memoryBudget = options_.memoryMiB << 20;
  Status sizeError;
  meter_.begin("decode", 0);
  // The masks are checked against the first frame, not after a long decode.
  const auto progress = [&](uint64_t done, uint64_t total) {
    if (done == 1) {
      const auto& engine = options_.clip.engine;
      if (engine.regionSource == retexture::RegionSource::Mask)
        sizeError = checkMask(engine.regionMaskPath, "--mask");
      for (const auto& extra : options_.clip.extraKeys)
        if (sizeError) sizeError = checkMask(extra.maskPath, "--extra-mask");
      meter_.setTotal(total);
    }
    meter_.update(done);
    return sizeError.ok() && !interrupted_;
  };
  Status st = decoder_.decode(options_.input, options, progress);
  if (!sizeError) return sizeError;
  if (st) meter_.end();
  return st;
}

Status ClipTool::checkKeyFrames() const {
  const uint64_t count = decoder_.pts().size();
  const auto beyond = [count](const char* option, uint64_t frame) {
    return Status::error(std::string(option) + " " + std::to_string(frame) +
                         " is beyond the clip: it has " + std::to_string(count) + " frames (0 to " +
                         std::to_string(count - 1) + ")");
  };
  if (options_.clip.engine.keyFrame >= count)
    return beyond("--key-frame", options_.clip.engine.keyFrame);
  for (const auto& extra : options_.clip.extraKeys)
    if (extra.frame >= count) return beyond("--extra-key-frame", extra.frame);
  return Status::success();
}

Status ClipTool::openEncoders() {
  ClipEncoder::Options video;
  video.location = output_.stagingPath();
  video.pngSequence = output_.sequence();
  video.audioFrom =
      decoder_.hasAudio() && !video.pngSequence ? ClipDecoder::uriOf(options_.input) : "";
  video.x264Preset = options_.x264Preset;
  video.quality = options_.quality;
  if (Status st = encoder_.open(video, decoder_.info(), decoder_.pts(), decoder_.durations()); !st)
    return st;
  noteAudio();
  if (!options_.overlayPath.empty()) {
    ClipEncoder::Options overlay = video;
    overlay.location = overlayOutput_.stagingPath();
    overlay.pngSequence = false;
    overlay.audioFrom.clear();
    overlayEncoder_ = std::make_unique<ClipEncoder>();
    if (Status st =
            overlayEncoder_->open(overlay, decoder_.info(), decoder_.pts(), decoder_.durations());
        !st)
      return st;
  }
  if (!options_.contactSheetPath.empty())
    sheet_ = std::make_unique<ContactSheet>(decoder_.pts().size(), options_.clip.engine.keyFrame,
                                            options_.sheetColumns);
  return Status::success();
}

void ClipTool::noteAudio() {
  if (!decoder_.hasAudio()) return;
  if (output_.sequence())
    meter_.note("audio: not written (a PNG sequence has none)");
  else if (encoder_.audio() == ClipEncoder::Audio::Copied)
    meter_.note("audio: copied through untouched");
  else if (encoder_.audio() == ClipEncoder::Audio::Reencoded)
    meter_.note("audio: re-encoded to AAC (MP4 cannot hold " +
                encoder_.audioCaps().substr(0, encoder_.audioCaps().find(',')) + ")");
  else
    meter_.note("audio: the input's audio stream could not be read; the output has none");
}

Status ClipTool::retexture() {
  ClipWriter writer(&encoder_, overlayEncoder_.get(), sheet_.get());
  bool started = false;
  retexture::ClipPass pass = retexture::ClipPass::Forward;
  uint64_t last = 0;
  const auto progress = [&](const retexture::ClipProgress& p) {
    if (!started || p.pass != pass || p.done < last) meter_.begin(passName(p.pass), p.total);
    started = true;
    pass = p.pass;
    last = p.done;
    meter_.update(p.done);
    return !interrupted_.load();
  };
  Status st = retexturer_->run(decoder_.frames(), writer, progress);
  if (st && writer.written() != decoder_.frames().count())
    return Status::error("the engine rendered " + std::to_string(writer.written()) + " of " +
                             std::to_string(decoder_.frames().count()) + " frames",
                         retexture::StatusCode::Internal);
  return st;
}

Status ClipTool::finishOutputs() {
  meter_.end();
  const uint64_t count = decoder_.frames().count();
  if (Status st = encoder_.finish(); !st) return st;
  if (overlayEncoder_)
    if (Status st = overlayEncoder_->finish(); !st) return st;
  if (sheet_)
    if (Status st = sheet_->write(decoder_.frames(), sheetOutput_.stagingPath()); !st) return st;
  // Renamed last, together: a failure above leaves none of them.
  if (Status st = output_.commit(count); !st) return st;
  if (overlayEncoder_)
    if (Status st = overlayOutput_.commit(); !st) return st;
  if (sheet_)
    if (Status st = sheetOutput_.commit(); !st) return st;
  meter_.note("wrote " + options_.output + ": " + std::to_string(count) + " frames");
  return Status::success();
}

}  // namespace retexture_clip
