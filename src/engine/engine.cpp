// SPDX-License-Identifier: GPL-3.0-or-later
// Engine: public facade; forwards to EngineImpl.
#include "retexture/engine.hpp"

namespace retexture {

class EngineImpl {
 public:
  explicit EngineImpl(const EngineConfig& c) : config(c), error(c.check()) {}
  EngineConfig config;
  Status error;
};

Engine::Engine(const EngineConfig& config) : impl_(std::make_unique<EngineImpl>(config)) {}
Engine::~Engine() = default;
bool Engine::valid() const { return impl_->error.ok(); }
const Status& Engine::error() const { return impl_->error; }
const EngineConfig& Engine::config() const { return impl_->config; }
Status Engine::update(const EngineConfig& config) {
  impl_->config = config;
  return config.check();
}
void Engine::reinit() {}
FrameStats Engine::process(FrameView&) { return FrameStats(); }
Status retextureImage(const EngineConfig& config, FrameView&, FrameStats*) { return config.check(); }

}  // namespace retexture
