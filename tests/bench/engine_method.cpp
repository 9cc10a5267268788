// SPDX-License-Identifier: GPL-3.0-or-later
// EngineMethod: config for measuring, and the two engines kept in lockstep.
#include "engine_method.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace retexture::bench {

FrameView EngineMethod::viewOf(cv::Mat3b& bgr) {
  FrameView v;
  v.format = PixelFormat::BGR;
  v.width = bgr.cols;
  v.height = bgr.rows;
  v.data[0] = bgr.data;
  v.stride[0] = static_cast<int>(bgr.step[0]);
  return v;
}

EngineMethod::EngineMethod(std::string name, Tweak tweak)
    : name_(std::move(name)), tweak_(std::move(tweak)) {}

EngineConfig EngineMethod::benchConfig(const metrics::MethodContext& ctx,
                                       const std::string& texture) {
  EngineConfig c;
  c.texturePath = texture;
  c.regionSource = RegionSource::Mask;
  c.regionMaskPath = ctx.maskPath;
  c.shadingWeight = 1.0;  // BGR output = the texture's colour: the code is read back exactly
  c.textureWrap = TextureWrap::Clamp;
  // The codes must be read back texel for texel: no mip blending across them.
  c.textureFilter = TextureFilter::Bilinear;
  // The engine starts u at the region's left edge; centre the region on the texture instead so
  // that coordinates stay decodable when the surface stretches.
  const cv::Mat1b mask = cv::imread(ctx.maskPath, cv::IMREAD_GRAYSCALE);
  const cv::Rect box = mask.empty() ? cv::Rect() : cv::boundingRect(mask);
  c.textureOffsetX = (ctx.texture->size() - box.width) / 2.0;
  c.textureOffsetY = (ctx.texture->size() - box.height) / 2.0;
  return c;
}

Status EngineMethod::start(const metrics::MethodContext& ctx) {
  EngineConfig c = benchConfig(ctx, ctx.coarsePath);
  if (tweak_) tweak_(c);
  coarse_ = std::make_unique<Engine>(c);
  if (!coarse_->valid()) return Status::error(name_ + ": " + coarse_->error().message());
  fine_.reset();
  if (ctx.measure) {
    c.texturePath = ctx.finePath;
    fine_ = std::make_unique<Engine>(c);
    if (!fine_->valid()) return Status::error(name_ + ": " + fine_->error().message());
  }
  return Status::success();
}

Status EngineMethod::process(const synth::ClipFrame& frame, cv::Mat3b& coarse, cv::Mat3b& fine,
                             FrameStats& stats) {
  if (!coarse_) return Status::error(name_ + ": not started");
  last_ = frame.image;
  coarse = frame.image.clone();
  FrameView cview = viewOf(coarse);
  stats = coarse_->process(cview);
  if (!fine_) return Status::success();
  fine = frame.image.clone();
  FrameView fv = viewOf(fine);
  const FrameStats other = fine_->process(fv);
  // The texture never steers tracking, so both engines must agree; if not, the code is void.
  if (other.state != stats.state || other.nodes != stats.nodes ||
      other.trackedNodes != stats.trackedNodes || other.unstable != stats.unstable)
    return Status::error(name_ + ": the coarse and fine engines diverged at frame " +
                         std::to_string(frame.index));
  return Status::success();
}

Status EngineMethod::flush(cv::Mat3b& coarse, cv::Mat3b& fine, FrameStats& stats) {
  if (!coarse_ || last_.empty()) return Status::error(name_ + ": nothing to flush");
  coarse = last_.clone();
  FrameView cview = viewOf(coarse);
  stats = coarse_->flush(cview);
  if (fine_) {
    fine = last_.clone();
    FrameView fv = viewOf(fine);
    fine_->flush(fv);
  }
  return Status::success();
}

}  // namespace retexture::bench
