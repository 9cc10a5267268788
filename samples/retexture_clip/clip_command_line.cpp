// SPDX-License-Identifier: GPL-3.0-or-later
// ClipCommandLine: CLI11 options of retexture-clip; errors name the option that is wrong.
#include "clip_command_line.hpp"

#include <CLI/CLI.hpp>
#include <cctype>
#include <cstdio>

#include "retexture/engine_options.hpp"

namespace retexture_clip {

using retexture::Status;

namespace {

const char* kDescription =
    "retexture-clip: retextures a recorded clip in both directions from a key frame.\n"
    "IN is a video file or URI that GStreamer can decode. OUT is an MP4 (H.264, the input's\n"
    "audio copied through untouched; audio that MP4 cannot hold, e.g. Vorbis, is re-encoded\n"
    "to AAC) or a PNG sequence pattern like out_%04d.png (numbered from 0, no audio).\n"
    "Outputs are written under temporary names and renamed only when complete.";

CLI::Validator rectValidator() {
  return CLI::Validator(
      [](std::string& text) {
        retexture::RectI rect;
        return retexture::parseRegionRect(text, rect).message();
      },
      "X,Y,W,H");
}

CLI::Validator colorValidator() {
  return CLI::Validator(
      [](std::string& text) {
        retexture::ColorRgb color;
        return retexture::parseRegionColor(text, color).message();
      },
      "#RRGGBB");
}

std::string typeName(const retexture::EngineOption& option) {
  switch (option.kind) {
    case retexture::OptionKind::Bool:
      return "BOOL";
    case retexture::OptionKind::Int:
    case retexture::OptionKind::Unsigned:
      return "INT";
    case retexture::OptionKind::Double:
      return "NUMBER";
    case retexture::OptionKind::Choice:
      break;
  }
  std::string names;
  for (const auto& choice : option.choices)
    names += (names.empty() ? "" : "|") + std::string(choice.nick);
  return names;
}

std::string groupTitle(retexture::OptionGroup group) {
  std::string title = retexture::toString(group);
  title[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(title[0])));
  return title + " (as the element's properties)";
}

}  // namespace

ClipCommandLine::ClipCommandLine()
    : app_(std::make_unique<CLI::App>(kDescription, "retexture-clip")) {
  app_->add_option("IN", options_.input, "Input video (path or URI)")->required();
  app_->add_option("OUT", options_.output, "Output .mp4, or a PNG pattern like out_%04d.png")
      ->required();
  auto* texture = app_->add_option("--texture", options_.clip.engine.texturePath,
                                   "PNG or JPEG texture to put on the region")
                      ->check(CLI::ExistingFile);
  auto* swatch =
      app_->add_option(
              "--texture-swatch", options_.clip.engine.textureSwatchPath,
              "PNG or JPEG swatch (16-256 px a side) to synthesize a seamless texture from "
              "(see --swatch-seed, --swatch-max-size)")
          ->check(CLI::ExistingFile);
  texture->excludes(swatch);  // one of them is required: finish() says so
  addRegionOptions();
  addClipOptions();
  addEngineOptions();
  addOutputOptions();
}

ClipCommandLine::~ClipCommandLine() = default;

void ClipCommandLine::addRegionOptions() {
  const char* group = "Region at the key frame (one of)";
  auto* mask = app_->add_option("--mask", options_.clip.engine.regionMaskPath,
                                "8-bit image of the frame's size, non-zero inside the region")
                   ->check(CLI::ExistingFile)
                   ->group(group);
  auto* rect =
      app_->add_option("--rect", rect_, "Rectangle around the surface; segmented inside it")
          ->check(rectValidator())
          ->group(group);
  auto* color =
      app_->add_option("--color", color_, "Region of this colour (parts >= 1/10 of the largest)")
          ->check(colorValidator())
          ->group(group);
  mask->excludes(rect)->excludes(color);
  rect->excludes(color);
}

void ClipCommandLine::addClipOptions() {
  const char* group = "Clip";
  // One value per occurrence: a vector option would otherwise swallow IN and OUT.
  app_->add_option("--extra-key-frame", extraFrames_,
                   "A further key frame for surface the first one does not see (repeatable, with "
                   "--extra-mask)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->group(group);
  app_->add_option("--extra-mask", extraMasks_, "The region mask at the matching --extra-key-frame")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
      ->check(CLI::ExistingFile)
      ->group(group);
  app_->add_option("--smoothing", options_.clip.trajectorySmoothing,
                   "Look-ahead smoothing weight of the node trajectories; 0 = off")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0))
      ->group(group);
  app_->add_option("--seam-frames", options_.clip.seamFrames,
                   "Frames over which two propagations are blended")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000))
      ->group(group);
}

// Every option of the engine's table under the element's property name, its default and range
// (the Debug group is left out: --overlay writes the mesh to its own file).
void ClipCommandLine::addEngineOptions() {
  const retexture::EngineConfig defaults;
  for (const retexture::EngineOption& option : retexture::engineOptions()) {
    if (option.group == retexture::OptionGroup::Debug) continue;
    std::string& value = engineValues_[option.name];
    const bool key = std::string(option.name) == "key-frame";
    CLI::Option* cli =
        app_->add_option("--" + std::string(option.name), value,
                         key ? "Frame where the region is given; the frames before it are "
                               "retextured backwards from it"
                             : option.blurb)
            ->default_str(option.format(defaults))
            ->type_name(typeName(option))
            ->group(key ? "Clip" : groupTitle(option.group));
    // A bool given alone means true: --stabilize, --stabilize=false.
    if (option.kind == retexture::OptionKind::Bool) cli->expected(0, 1);
    engineOptions_.push_back({&option, cli});
  }
}

void ClipCommandLine::addOutputOptions() {
  const char* group = "Output";
  app_->add_option("--overlay", options_.overlayPath, "Also write an MP4 with the mesh drawn")
      ->group(group);
  app_->add_option("--contact-sheet", options_.contactSheetPath,
                   "Also write a PNG of before/after at the key frame and evenly spaced frames")
      ->group(group);
  app_->add_option("--sheet-frames", options_.sheetColumns, "Frames on the contact sheet")
      ->capture_default_str()
      ->group(group);
  app_->add_option("--preset", options_.x264Preset, "x264 speed preset")
      ->check(CLI::IsMember({"ultrafast", "superfast", "veryfast", "faster", "fast", "medium",
                             "slow", "slower", "veryslow"}))
      ->capture_default_str()
      ->group(group);
  app_->add_option("--quality", options_.quality, "x264 constant quality, 0-51, lower is better")
      ->capture_default_str()
      ->group(group);
  app_->add_option("--memory", options_.memoryMiB,
                   "MiB of decoded frames kept in memory; the rest go to a file in $TMPDIR")
      ->capture_default_str()
      ->group(group);
  app_->add_flag("--quiet,-q", options_.quiet, "No progress output")->group(group);
}

Status ClipCommandLine::finish() {
  retexture::EngineConfig& engine = options_.clip.engine;
  for (const auto& [option, cli] : engineOptions_) {
    if (cli->count() == 0) continue;
    const std::string& text = engineValues_[option->name];
    // The table's messages start with the option's name: "shading-weight is 2; it must be ...".
    if (Status st = option->parse(
            engine, text.empty() && option->kind == retexture::OptionKind::Bool ? "true" : text);
        !st)
      return Status::error("--" + st.message());
  }
  if (engine.texturePath.empty() && engine.textureSwatchPath.empty())
    return Status::error("give a texture: --texture or --texture-swatch");
  if (!engine.regionMaskPath.empty()) {
    engine.regionSource = retexture::RegionSource::Mask;
  } else if (!rect_.empty()) {
    engine.regionSource = retexture::RegionSource::Rect;
    retexture::parseRegionRect(rect_, engine.regionRect);
  } else if (!color_.empty()) {
    engine.regionSource = retexture::RegionSource::Color;
    retexture::parseRegionColor(color_, engine.regionColor);
  } else {
    return Status::error("give the region at the key frame: --mask, --rect or --color");
  }
  if (extraFrames_.size() != extraMasks_.size())
    return Status::error("--extra-key-frame and --extra-mask come in pairs: got " +
                         std::to_string(extraFrames_.size()) + " --extra-key-frame and " +
                         std::to_string(extraMasks_.size()) + " --extra-mask");
  options_.clip.extraKeys.clear();
  for (size_t i = 0; i < extraFrames_.size(); ++i)
    options_.clip.extraKeys.push_back({extraFrames_[i], extraMasks_[i]});
  return options_.check();
}

int ClipCommandLine::parse(int argc, const char* const* argv) {
  try {
    app_->parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(help().c_str(), stdout);
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "retexture-clip: %s\nRun retexture-clip --help for the options.\n",
                 e.what());
    return 2;
  }
  if (Status st = finish(); !st) {
    std::fprintf(stderr, "retexture-clip: %s\n", st.message().c_str());
    return 2;
  }
  return -1;
}

std::string ClipCommandLine::help() const {
  return app_->help();
}

}  // namespace retexture_clip
