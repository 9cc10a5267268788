// SPDX-License-Identifier: GPL-3.0-or-later
// ClipCommandLine: retexture-clip's options, parsed with CLI11 into ClipToolOptions.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "clip_tool_options.hpp"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace retexture {
struct EngineOption;
}

namespace retexture_clip {

class ClipCommandLine {
 public:
  ClipCommandLine();
  ~ClipCommandLine();

  // -1: run with options(); otherwise the exit code (0 after --help, 2 for a bad command line,
  // with the message, which names the option, written to stderr).
  int parse(int argc, const char* const* argv);
  const ClipToolOptions& options() const { return options_; }
  std::string help() const;

 private:
  void addRegionOptions();
  void addClipOptions();
  void addEngineOptions();
  void addOutputOptions();
  retexture::Status finish();

  std::unique_ptr<CLI::App> app_;
  ClipToolOptions options_;
  std::string rect_;
  std::string color_;
  std::vector<uint64_t> extraFrames_;
  std::vector<std::string> extraMasks_;
  std::map<std::string, std::string> engineValues_;  // by option name; stable for CLI11
  std::vector<std::pair<const retexture::EngineOption*, CLI::Option*>> engineOptions_;
};

}  // namespace retexture_clip
