// SPDX-License-Identifier: GPL-3.0-or-later
// ShapeBench: the RotoTexture rows (issue 17): key-frame distortion of Poisson vs spring against
// the true surface metric, drift with mapping=spring, and the key frame's mapping cost at 720p.
#pragma once

#include <functional>
#include <string>

#include "engine_method.hpp"
#include "engine_options.hpp"
#include "generator/scene_config.hpp"
#include "metrics/distortion_meter.hpp"

namespace retexture::bench {

class ShapeBench {
 public:
  using Row = std::function<void(const std::string& scene, const std::string& what, double v)>;
  // The key frame of `kind` at 640x480 retextured by the engine with `tweak`, decoded and
  // measured against the true metric.
  static metrics::DistortionResult distortion(synth::SceneKind kind,
                                              const EngineMethod::Tweak& tweak, uint64_t seed = 1);
  // All rows: distortion on cylinder, sphere, cloth-fabric, cloth-plain and panel; drift on the
  // default scenes (frames each, 0 = their own length); cost at 720p.
  // only: "jitter", "cost" or "distortion" runs those rows alone; empty = all.
  // extra: the bench's --engine-opt pairs, applied to every spring configuration.
  static void run(const Row& row, int frames, uint64_t seed, bool drift, bool cost,
                  const std::string& only = "", const EngineOptions& extra = {});
  // docs/spring_cylinder.png: the turning cylinder's key frame with a checker texture, mapped by
  // Poisson (left) and by the spring network (right), cropped to the cylinder, half size.
  static Status picture(const std::string& path, uint64_t seed = 1);
};

}  // namespace retexture::bench
