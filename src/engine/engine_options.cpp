// SPDX-License-Identifier: GPL-3.0-or-later
// The option table: names, blurbs, ranges and accessors of EngineConfig's tunables.
#include "retexture/engine_options.hpp"

#include <cstdint>
#include <type_traits>

namespace retexture {
namespace {

// A row bound to a numeric or bool member; the kind follows the member's type.
template <typename T>
EngineOption field(const char* name, const char* title, const char* blurb, OptionGroup group,
                   T EngineConfig::*member, double lo, double hi, bool animatable = false) {
  EngineOption o;
  o.name = name;
  o.title = title;
  o.blurb = blurb;
  o.group = group;
  o.min = lo;
  o.max = hi;
  o.animatable = animatable;
  if constexpr (std::is_same_v<T, bool>)
    o.kind = OptionKind::Bool;
  else if constexpr (std::is_floating_point_v<T>)
    o.kind = OptionKind::Double;
  else
    o.kind = std::is_unsigned_v<T> ? OptionKind::Unsigned : OptionKind::Int;
  o.get = [member](const EngineConfig& c) { return static_cast<double>(c.*member); };
  o.set = [member](EngineConfig& c, double v) { c.*member = static_cast<T>(v); };
  return o;
}

template <typename E>
EngineOption choice(const char* name, const char* title, const char* blurb, OptionGroup group,
                    E EngineConfig::*member, std::vector<OptionChoice> choices) {
  EngineOption o;
  o.name = name;
  o.title = title;
  o.blurb = blurb;
  o.kind = OptionKind::Choice;
  o.group = group;
  o.min = 0.0;
  o.max = static_cast<double>(choices.size()) - 1.0;
  o.choices = std::move(choices);
  o.get = [member](const EngineConfig& c) { return static_cast<double>(c.*member); };
  o.set = [member](EngineConfig& c, double v) { c.*member = static_cast<E>(static_cast<int>(v)); };
  return o;
}

using G = OptionGroup;
using C = EngineConfig;

std::vector<EngineOption> regionAndLookRows() {
  return {
      field("region-tolerance", "Region tolerance", "Chroma distance accepted around region-color",
            G::Region, &C::regionTolerance, 0, 255),
      field("key-frame", "Key frame", "Index of the key frame; earlier frames pass through",
            G::Region, &C::keyFrame, 0, 9007199254740992.0),
      choice(
          "key-frame-mode", "Key frame mode",
          "Where the key frame is initialised: async keeps a live camera flowing (frames "
          "pass through untouched until it is ready, then tracking starts from the newest "
          "frame); sync textures the key frame itself, deterministically, as offline replay "
          "needs; auto is async when the pipeline is live (the element), else sync",
          G::Region, &C::keyFrameMode,
          {{"auto", "Async in a live pipeline, else sync"},
           {"sync", "On the streaming thread: the key frame's own output is textured"},
           {"async", "On a thread of its own: frames pass through until the key frame is ready"}}),
      field("shading-weight", "Shading weight",
            "1 shows the texture's own colours, 0 transfers the surface's shading fully", G::Look,
            &C::shadingWeight, 0.0, 1.0, true),
      choice("shading", "Shading", "How the surface's shading reaches the texture", G::Look,
             &C::shading,
             {{"guo", "Guo et al. eq. 10-12: a share of the image's luma replaces the texture's"},
              {"ratio",
               "The texture times the surface's shading (luma over albedo), plus "
               "highlights"}}),
      choice("texture-filter", "Texture filter", "How a minified texture is sampled", G::Look,
             &C::textureFilter,
             {{"bilinear", "Bilinear at full resolution (aliases where the texture is minified)"},
              {"trilinear", "Trilinear in a mip pyramid at the texture's footprint"}}),
      field(
          "outline-matte", "Outline matte",
          "Without the visibility cut, draw the outline's edge from the colours either side of it",
          G::Look, &C::outlineMatte, 0, 1),
      field("outline-pull", "Outline pull",
            "With the outline matte, pull the outline nodes towards the colour edge it found",
            G::Tracking, &C::outlinePull, 0, 1),
      field("texture-scale", "Texture scale", "Texture pixels per image pixel", G::Look,
            &C::textureScale, 0.01, 100.0, true),
      field("texture-angle", "Texture angle",
            "Texture rotation in degrees about the region's centre", G::Look, &C::textureAngle,
            -360.0, 360.0, true),
      field("texture-offset-x", "Texture offset x", "Horizontal texture shift in texture pixels",
            G::Look, &C::textureOffsetX, -1e6, 1e6, true),
      field("texture-offset-y", "Texture offset y", "Vertical texture shift in texture pixels",
            G::Look, &C::textureOffsetY, -1e6, 1e6, true),
      choice("texture-wrap", "Texture wrap", "What the texture does outside its image", G::Look,
             &C::textureWrap,
             {{"repeat", "Tile the texture"},
              {"mirror", "Tile the texture, mirroring every other tile"},
              {"clamp", "Repeat the texture's edge pixels"}}),
  };
}

std::vector<EngineOption> meshAndMappingRows() {
  return {
      field("mesh-spacing", "Mesh spacing", "Pixels between mesh nodes on the boundary and inside",
            G::Mesh, &C::meshSpacing, 4, 128),
      field("processing-size", "Processing size",
            "Region size (square root of its area, px) above which mesh spacing and the trackers' "
            "pyramid grow with the region, so that cost stays flat from 480p to 1080p; 0 = off",
            G::Mesh, &C::processingSize, 0, 8192),
      field("canny-low", "Canny low", "Lower Canny threshold of the edges that become mesh nodes",
            G::Mesh, &C::cannyLow, 0.0, 1000.0),
      field("canny-high", "Canny high",
            "Upper Canny threshold of the edges that become mesh nodes (>= canny-low)", G::Mesh,
            &C::cannyHigh, 0.0, 1000.0),
      field("k1", "k1", "Image-gradient weight along a texture axis (Guo et al. eq. 2, 4)",
            G::Mapping, &C::k1, 0.0, 10.0),
      field("k2", "k2", "Image-gradient weight across a texture axis (Guo et al. eq. 3, 5)",
            G::Mapping, &C::k2, 0.0, 10.0),
      choice("poisson-boundary", "Poisson boundary", "Where the Poisson solve takes fixed values",
             G::Mapping, &C::poissonBoundary,
             {{"mesh-edges", "On every mesh-edge pixel (Guo et al. eq. 7)"},
              {"free", "One anchor pixel; the whole region in the least-squares sense"}}),
      field("solver-tolerance", "Solver tolerance",
            "Relative residual at which the Poisson solve stops", G::Mapping, &C::solverTolerance,
            1e-14, 1e-2),
      field("solver-max-iterations", "Solver iterations",
            "Most conjugate-gradient iterations of the Poisson solve", G::Mapping,
            &C::solverMaxIterations, 1, 100000),
  };
}

std::vector<EngineOption> springAndSwatchRows() {
  return {
      choice("mapping", "Mapping", "How the key frame's texture coordinates are made", G::Mapping,
             &C::mapping,
             {{"poisson", "Guo et al. eq. 2-9: luma gradients stretch the coordinates"},
              {"spring",
               "Fang & Hart: a spring network foreshortened by the normals recovered "
               "from shading"}}),
      field("spring-coarse-spacing", "Spring coarse spacing",
            "Pixels between spring nodes in the first, coarse stage", G::Mapping,
            &C::springCoarseSpacing, 2.0, 256.0),
      field("spring-fine-spacing", "Spring fine spacing",
            "Pixels between spring nodes in the second, fine stage", G::Mapping,
            &C::springFineSpacing, 2.0, 64.0),
      field("spring-iterations", "Spring iterations", "Gauss-Newton steps per spring stage",
            G::Mapping, &C::springIterations, 0, 100),
      field("light-x", "Light x",
            "Light direction towards the light, x right (light-x = light-y = light-z = 0: "
            "estimated from the outline)",
            G::Mapping, &C::lightX, -1.0, 1.0),
      field("light-y", "Light y", "Light direction towards the light, y down", G::Mapping,
            &C::lightY, -1.0, 1.0),
      field("light-z", "Light z", "Light direction towards the light, z to the viewer (> 0)",
            G::Mapping, &C::lightZ, -1.0, 1.0),
      field("max-slant", "Maximum slant",
            "Degrees from the viewer that a recovered normal never tilts past", G::Mapping,
            &C::maxSlant, 0.0, 89.0),
      field("spring-per-frame", "Spring per frame",
            "Re-deform the spring network to each frame's shading, held by the tracked nodes",
            G::Mapping, &C::springPerFrame, 0, 1),
      field("feature-weight", "Feature weight",
            "Weight of the tracked nodes that hold the per-frame spring network (the paper's "
            "alpha)",
            G::Mapping, &C::featureWeight, 0.0, 1e6),
      field("spring-frame-iterations", "Spring frame iterations",
            "Gauss-Newton steps of the per-frame spring network", G::Mapping,
            &C::springFrameIterations, 0, 20),
      field("temporal-smoothing", "Temporal smoothing",
            "Per-frame spring: weight w of X += w/2 (X(t-1) - 2X + X(t+1)); holds one frame "
            "(0: off)",
            G::Mapping, &C::temporalSmoothing, 0.0, 1.0),
      field("node-smoothing", "Node smoothing",
            "With temporal-smoothing: weight of X += w/2 (...) on the mesh nodes' motion about "
            "the frame's homography (tracking noise); the homography's own motion keeps "
            "temporal-smoothing",
            G::Mapping, &C::nodeSmoothing, 0.0, 1.0),
      field("swatch-seed", "Swatch seed",
            "Seed of the texture synthesis from texture-swatch (the same seed: the same texture)",
            G::Look, &C::swatchSeed, 0, 9007199254740992.0),
      field("swatch-max-size", "Swatch texture size",
            "Largest side in pixels of the texture synthesized from texture-swatch", G::Look,
            &C::swatchMaxSize, 128, 4096),
  };
}

std::vector<EngineOption> trackingRows() {
  return {
      choice("tracker", "Tracker", "How the mesh follows the surface", G::Tracking, &C::tracker,
             {{"lk",
               "LK at the mesh nodes with unstable-node repair (Guo et al.), re-keys after "
               "a loss"},
              {"dense",
               "Every region pixel registered to the key frame; a loss recovers the key "
               "frame's texture"}}),
      field("lk-window", "LK window", "Odd side in pixels of the Lucas-Kanade window", G::Tracking,
            &C::lkWindow, 5, 101),
      field("lk-levels", "LK levels", "Pyramid levels of the Lucas-Kanade tracker", G::Tracking,
            &C::lkLevels, 0, 8),
      field("fb-threshold", "Forward-backward threshold",
            "Pixels of forward-backward error above which a tracked node is flagged", G::Tracking,
            &C::fbThreshold, 0.01, 100.0),
      field("track-high-pass", "Tracking high-pass",
            "Sigma in pixels of the high-pass the tracker works on (removes shading); 0: raw luma",
            G::Tracking, &C::trackHighPass, 0.0, 50.0),
      field("min-tracked-fraction", "Minimum tracked fraction",
            "Below this fraction of tracked nodes (lk) or fitting pixels (dense) tracking is lost",
            G::Tracking, &C::minTrackedFraction, 0.0, 1.0),
      field("reacquire-interval", "Re-acquire interval",
            "Frames between attempts to find the region again while lost", G::Tracking,
            &C::reacquireInterval, 1, 10000),
      field("rekey-after", "Re-key after",
            "Dense tracker: frames lost before a new key frame is taken (0: never)", G::Tracking,
            &C::rekeyAfter, 0, 1000000),
      field("max-node-motion", "Maximum node motion", "Pixels a node may move in one frame",
            G::Tracking, &C::maxNodeMotion, 1.0, 10000.0),
      field("stiffness", "Stiffness", "Smoothing of node motion about a global homography (0: off)",
            G::Tracking, &C::stiffness, 0.0, 1000.0),
  };
}

std::vector<EngineOption> repairRows() {
  return {
      field("stabilize", "Stabilize", "Detect and repair unstable mesh nodes", G::Tracking,
            &C::stabilize, 0, 1),
      field("match-threshold", "Match threshold",
            "Mean YCbCr patch difference above which a node is unstable", G::Tracking,
            &C::matchThreshold, 0.0, 255.0),
      field("motion-threshold", "Motion threshold",
            "Pixels from the neighbours' median motion above which a node is unstable", G::Tracking,
            &C::motionThreshold, 0.0, 1000.0),
      field("anchor-to-key", "Anchor to key",
            "Re-align the nodes to the key frame's appearance (stops drift accumulating)",
            G::Tracking, &C::anchorToKey, 0, 1),
      field("anchor-interval", "Anchor interval", "Frames between re-alignments to the key frame",
            G::Tracking, &C::anchorInterval, 1, 1000),
      field("anchor-level", "Anchor level", "Pyramid level of the re-alignment (0: full size)",
            G::Tracking, &C::anchorLevel, 0, 3),
      field("outline-snap", "Outline snap",
            "Without visibility, move the outline nodes onto the key frame's edge each frame",
            G::Tracking, &C::outlineSnap, 0, 1),
      field("visibility", "Visibility", "Update the region boundary for occlusion and disocclusion",
            G::Visibility, &C::visibility, 0, 1),
      field("visibility-reuse", "Visibility reuse",
            "Reuse the graph cut's flow from the previous frame when its band is unchanged",
            G::Visibility, &C::visibilityReuse, 0, 1),
      field("visibility-window", "Visibility window",
            "Pixels across the local colour windows along the outline (0: one global colour model)",
            G::Visibility, &C::visibilityWindow, 0, 256),
      field("occluder-mask", "Occluder mask",
            "Leave what passes in front of the region (a hand, a cup) untouched; tracker=dense",
            G::Visibility, &C::occluderMask, 0, 1),
      field("debug-overlay", "Debug overlay",
            "Draw the mesh, unstable nodes and the boundary on the output", G::Debug,
            &C::debugOverlay, 0, 1),
  };
}

std::vector<EngineOption> makeTable() {
  std::vector<EngineOption> table;
  for (auto rows : {regionAndLookRows(), meshAndMappingRows(), springAndSwatchRows(),
                    trackingRows(), repairRows()})
    for (auto& row : rows) table.push_back(std::move(row));
  return table;
}

}  // namespace

const std::vector<EngineOption>& engineOptions() {
  static const std::vector<EngineOption> table = makeTable();
  return table;
}

const EngineOption* findEngineOption(const std::string& name) {
  for (const EngineOption& o : engineOptions())
    if (name == o.name) return &o;
  return nullptr;
}

Status setEngineOption(EngineConfig& config, const std::string& name, const std::string& value) {
  const EngineOption* o = findEngineOption(name);
  if (!o) return Status::error("there is no option '" + name + "'");
  return o->parse(config, value);
}

}  // namespace retexture
