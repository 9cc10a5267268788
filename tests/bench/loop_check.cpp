// SPDX-License-Identifier: GPL-3.0-or-later
// LoopCheck: palindrome playback and the closing error.
#include "loop_check.hpp"

#include <algorithm>
#include <memory>
#include <opencv2/imgcodecs.hpp>

#include "metrics/code_decoder.hpp"
#include "metrics/loop_closure.hpp"
#include "metrics/temp_dir.hpp"

namespace retexture::bench {

LoopCheck::Result LoopCheck::run(const std::vector<cv::Mat3b>& frames, const cv::Mat1b& keyMask,
                                 const EngineMethod::Tweak& tweak, const std::string& userTexture,
                                 const StepHook& hook) {
  try {
    return play(frames, keyMask, tweak, userTexture, hook);
  } catch (const cv::Exception& e) {
    Result r;
    r.error = std::string("loop check failed: ") + e.what();
    return r;
  }
}

LoopCheck::Result LoopCheck::play(const std::vector<cv::Mat3b>& frames, const cv::Mat1b& keyMask,
                                  const EngineMethod::Tweak& tweak, const std::string& userTexture,
                                  const StepHook& hook) {
  Result r;
  if (frames.empty() || keyMask.size() != frames[0].size()) {
    r.error = "no frames, or the mask does not match them";
    return r;
  }
  metrics::TempDir tmp;
  const metrics::CoordinateTexture tex(metrics::CoordinateTexture::sizeFor(keyMask.size()));
  metrics::MethodContext ctx;
  ctx.texture = &tex;
  ctx.coarsePath = tmp.file("coarse.png");
  ctx.finePath = tmp.file("fine.png");
  ctx.maskPath = tmp.file("key_mask.png");
  ctx.size = keyMask.size();
  if (Status st = tex.write(ctx.coarsePath, ctx.finePath); !st) {
    r.error = st.message();
    return r;
  }
  if (!cv::imwrite(ctx.maskPath, keyMask)) {
    r.error = "cannot write " + ctx.maskPath;
    return r;
  }
  std::vector<std::unique_ptr<Engine>> engines;
  for (const std::string& path : {ctx.coarsePath, ctx.finePath, userTexture}) {
    if (path.empty()) continue;
    EngineConfig c = EngineMethod::benchConfig(ctx, path);
    if (tweak) tweak(c);
    if (path == userTexture) {  // the user's look: default shading and wrap
      const EngineConfig defaults;
      c.shadingWeight = defaults.shadingWeight;
      c.textureWrap = defaults.textureWrap;
      c.textureOffsetX = c.textureOffsetY = 0;
    }
    engines.push_back(std::make_unique<Engine>(c));
    if (!engines.back()->valid()) {
      r.error = engines.back()->error().message();
      return r;
    }
  }
  const std::vector<int> order = metrics::LoopClosure::palindrome(static_cast<int>(frames.size()));
  std::vector<cv::Mat3b> first(engines.size()), last(engines.size()), outs(engines.size());
  for (size_t step = 0; step < order.size(); ++step) {
    FrameStats stats;
    for (size_t e = 0; e < engines.size(); ++e) {
      outs[e] = frames[order[step]].clone();
      FrameView v = EngineMethod::viewOf(outs[e]);
      const FrameStats s = engines[e]->process(v);
      if (e == 0) stats = s;
      if (step == 0) first[e] = outs[e];
      if (step + 1 == order.size()) last[e] = outs[e];
    }
    if (hook) hook(step, order[step], outs, stats);
  }
  const metrics::CodeDecoder decoder(tex.size());
  const metrics::DecodedFrame a = decoder.decode(first[0], first[1]);
  const metrics::DecodedFrame b = decoder.decode(last[0], last[1]);
  std::vector<float> d;
  for (int y = 0; y < keyMask.rows; ++y)
    for (int x = 0; x < keyMask.cols; ++x)
      if (keyMask(y, x) && a.valid(y, x) && b.valid(y, x))
        d.push_back(static_cast<float>(cv::norm(a.coord(y, x) - b.coord(y, x))));
  const int region = cv::countNonZero(keyMask);
  r.measured = region ? double(d.size()) / region : 0;
  if (!d.empty()) {
    std::sort(d.begin(), d.end());
    r.medianPx = d[d.size() / 2];
    r.p90Px = d[static_cast<size_t>(0.9 * (d.size() - 1))];
  }
  const size_t look = engines.size() > 2 ? 2 : 0;
  r.meanAbsDiff = metrics::LoopClosure::meanAbsDiff(first[look], last[look], keyMask);
  return r;
}

}  // namespace retexture::bench
