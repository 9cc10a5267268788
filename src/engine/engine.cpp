// SPDX-License-Identifier: GPL-3.0-or-later
// Engine: the public facade over EngineImpl, and still-image retexturing.
#include "retexture/engine.hpp"

#include "engine/engine_impl.hpp"

namespace retexture {

Engine::Engine(const EngineConfig& config) : impl_(std::make_unique<EngineImpl>(config)) {}
Engine::~Engine() = default;
bool Engine::valid() const {
  return impl_->error().ok();
}
const Status& Engine::error() const {
  return impl_->error();
}
const EngineConfig& Engine::config() const {
  return impl_->config();
}
Status Engine::update(const EngineConfig& config) {
  return impl_->update(config);
}
void Engine::reinit() {
  impl_->reinit();
}
void Engine::resync() {
  impl_->resync();
}
FrameStats Engine::process(FrameView& frame) {
  return impl_->process(frame);
}

bool Engine::initialising() const {
  return impl_->initialising();
}

void Engine::passFrame(const FrameView& frame) {
  impl_->passFrame(frame);
}

int Engine::latencyFrames() const {
  return impl_->latencyFrames();
}
FrameStats Engine::flush(FrameView& frame) {
  return impl_->flush(frame);
}

const char* toString(EngineState state) {
  switch (state) {
    case EngineState::WaitingForKeyFrame:
      return "waiting-for-key-frame";
    case EngineState::Tracking:
      return "tracking";
    case EngineState::Lost:
      return "lost";
    case EngineState::Idle:
      return "idle";
  }
  return "unknown";
}

Status retextureImage(const EngineConfig& config, FrameView& image, FrameStats* stats) {
  EngineConfig still = config;
  still.keyFrame = 0;
  still.temporalSmoothing = 0.0;  // one image: nothing to wait for
  Engine engine(still);
  if (!engine.valid()) return engine.error();
  const FrameStats result = engine.process(image);
  if (stats) *stats = result;
  if (result.event != FrameEvent::Initialised)
    return Status::error(result.message.empty() ? "the image was not retextured" : result.message);
  return Status::success();
}

}  // namespace retexture
