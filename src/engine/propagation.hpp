// SPDX-License-Identifier: GPL-3.0-or-later
// Propagation: one key frame's engine and the mesh it recorded for every frame of the clip.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/engine_impl.hpp"
#include "engine/mesh_frame.hpp"

namespace retexture {

struct Propagation {
  uint64_t keyFrame = 0;
  std::unique_ptr<EngineImpl> engine;
  std::vector<MeshFrame> states;                           // per clip frame
  uint32_t forwardGeneration = 0, backwardGeneration = 0;  // of the key frame in each pass
};

}  // namespace retexture
