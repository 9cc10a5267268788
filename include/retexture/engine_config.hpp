// SPDX-License-Identifier: GPL-3.0-or-later
// EngineConfig: every tunable of the retexturing engine, with defaults and validation.
#pragma once

#include <cstdint>
#include <string>

#include "retexture/status.hpp"

namespace retexture {

enum class TextureWrap { Repeat, Mirror, Clamp };

// Where the Poisson solve takes Dirichlet values (see PoissonMapper).
enum class PoissonBoundary {
  MeshEdges,  // Guo et al. eq. 7 on every mesh-edge pixel; the interior of each triangle is solved
  Free,       // one anchor pixel; the whole region integrates eq. 2-5 in the least-squares sense
};

enum class RegionSource { None, Mask, Rect, Color };

// How node positions are found each frame.
enum class TrackerKind {
  Lk,     // Guo et al.: pyramidal LK at the nodes, unstable-node repair (eq. 13-14), key anchor
  Dense,  // every region pixel registered to the key frame through the mesh (DenseRegistrar)
};

// How the surface's shading reaches the texture (see Compositor).
enum class ShadingModel {
  Guo,    // Guo et al. eq. 10-12: a share of the image's luma replaces the texture's
  Ratio,  // the texture times the shade (image luma / albedo estimate), plus highlights
};

// How the texture is sampled where the surface shows it smaller than 1 texel per pixel.
enum class TextureFilter {
  Bilinear,   // level 0 only: aliases (shimmers) under minification
  Trilinear,  // mip pyramid, levels picked by the UV map's derivatives
};

// Where the key frame's texture coordinates come from.
enum class MappingKind {
  Poisson,  // Guo et al. eq. 2-9: luma gradients stretch the coordinates
  Spring,   // Fang & Hart: a spring network foreshortened by the normals recovered from shading
};

// Where the key frame is initialised (region, mesh, mapping, colour models, texture synthesis).
enum class KeyFrameMode {
  // The element: Async when the pipeline is live (its upstream answers the latency query with
  // live = true), else Sync. The engine and the offline tools: Sync.
  Auto,
  Sync,   // on the streaming thread, in the key frame's process(): its output is textured
  Async,  // on a thread of its own from a copy of the frame, which passes through untouched, as
          // do the frames after it until the key frame is ready; then the newest frame is
          // registered to the key frame and tracking goes on from there
};

struct RectI {
  int x = 0, y = 0, width = 0, height = 0;
  bool empty() const { return width <= 0 || height <= 0; }
};

struct ColorRgb {
  uint8_t r = 0, g = 0, b = 0;
};

struct EngineConfig {
  // Texture: a PNG or JPEG file.
  std::string texturePath;
  // Or a small swatch (PNG or JPEG, 16-256 px a side; exclusive with texturePath) to synthesize
  // the texture from, by graph-cut quilting (Kwatra et al. 2003). It is made at each key frame,
  // as large as the region's texture coordinates reach at the placement (at most swatchMaxSize
  // px a side, beyond which it repeats); with TextureWrap::Repeat it tiles without a seam.
  std::string textureSwatchPath;
  uint64_t swatchSeed = 1;   // the same seed, swatch and region: the same texture
  int swatchMaxSize = 1024;  // px, 128-4096

  // Region at the key frame: exactly one source.
  RegionSource regionSource = RegionSource::None;
  std::string regionMaskPath;        // Mask: 8-bit image, non-zero = region
  RectI regionRect;                  // Rect: GrabCut inside it
  ColorRgb regionColor;              // Color: the parts of this colour (>= 1/10 of the largest)
  int regionTolerance = 40;          // chroma distance, 0-255
  bool scaleMismatchedMask = false;  // true: scale (nearest) with a warning; false: error

  uint64_t keyFrame = 0;  // frames before it pass through
  // A live camera must not stall for the key frame's initialisation (hundreds of ms at 720p):
  // there Async passes frames through meanwhile. Offline replay wants the key frame's own output
  // and the same result on every run: Sync. Auto picks by liveness where it is known (the
  // element), else Sync.
  KeyFrameMode keyFrameMode = KeyFrameMode::Auto;

  // Mesh (Guo et al., "Mesh Generation").
  int meshSpacing = 16;  // px between boundary samples and fill nodes, 4-128
  // Processing resolution: a region larger than this (the square root of its area, px) is meshed
  // and tracked as if the video were smaller, so that 1080p costs what 480p does: mesh spacing
  // and the trackers' first pyramid level grow with the region. 0: always full resolution.
  int processingSize = 300;
  double cannyLow = 50.0;  // Canny hysteresis thresholds on 8-bit luma
  double cannyHigh = 150.0;

  // Poisson texture coordinates (eq. 2-9).
  double k1 = 0.6;
  double k2 = 0.3;
  PoissonBoundary poissonBoundary = PoissonBoundary::MeshEdges;
  double solverTolerance = 1e-8;  // relative residual of the conjugate-gradient solve
  int solverMaxIterations = 4000;

  // Texture coordinates: Poisson (above) or the RotoTexture spring network.
  MappingKind mapping = MappingKind::Poisson;
  double springCoarseSpacing = 32.0;  // px, the paper's first stage
  double springFineSpacing = 6.0;     // px, the second
  int springIterations = 5;           // Gauss-Newton steps per stage
  // Shape from shading for the spring mapping: the light (towards it; x right, y down, z to the
  // viewer), all zero = estimated from the occluding contour; normals never tilt past maxSlant.
  double lightX = 0.0, lightY = 0.0, lightZ = 0.0;
  double maxSlant = 75.0;  // degrees from the viewer, 0-89
  // Per frame (mapping=spring): the spring network re-deforms to the frame's normal field at the
  // coarse spacing, the tracked mesh nodes holding it as feature points (weight featureWeight,
  // the paper's alpha; a tapered neighbourhood around each) so it does not swim.
  bool springPerFrame = false;
  double featureWeight = 50.0;
  int springFrameIterations = 1;  // Gauss-Newton steps per frame
  // Per-frame mode: X(t) += w/2 (X(t-1) - 2 X(t) + X(t+1)) on the texture coordinates and the
  // mesh nodes, w = temporalSmoothing (0 = off). It needs the next frame, so the engine then
  // holds one frame: Engine::latencyFrames() is 1.
  double temporalSmoothing = 0.1;
  // With temporal smoothing, the mesh nodes' motion about the frame's global homography (LK's
  // per-node noise) takes eq. 4 with this weight instead; the homography's motion (a hand-held
  // camera's shake, which is real) keeps w. 0.5 = the [1 2 1] / 4 filter.
  double nodeSmoothing = 0.5;

  // Initial texture placement.
  double textureScale = 1.0;    // texture px per image px, > 0
  double textureAngle = 0.0;    // degrees, about the region's centre
  double textureOffsetX = 0.0;  // texture px
  double textureOffsetY = 0.0;
  TextureWrap textureWrap = TextureWrap::Repeat;

  // Compositing: m_t; 1 shows the texture's own colours, 0 transfers the surface's shading fully.
  double shadingWeight = 0.6;
  // Ratio measured better (issue 20: output / texture luma at weight 0 against the rendered
  // clips' true shade, median relative error over 30 frames 1.3-4.6 % for ratio, 14-15 % for
  // eq. 12, on panel, cloth-fabric, cloth-plain and cylinder).
  ShadingModel shading = ShadingModel::Ratio;
  // Trilinear: a still 60-degree panel with a 1-texel checker at texture-scale 2 shimmers with a
  // temporal luma std of 20.5 levels bilinear, 0.13 trilinear (input noise: 0.75).
  TextureFilter textureFilter = TextureFilter::Trilinear;
  // Where no visibility cut draws the outline (visibility off, or turned off for a key frame whose
  // colours do not separate), the drawn outline is the mesh's: refine its coverage within a few
  // px from the colours on either side of each outline edge (OutlineMatte). Edges whose two
  // sides look alike keep the mesh's outline.
  bool outlineMatte = true;
  // With the outline matte, LK: pull the outline nodes half-way each frame to where the matte
  // found the colour edge the frame before, so that they stay within its reach. Off by default:
  // it holds the texture (rendered cylinder over 30 frames: outline MAE 0.202 -> 0.103; real
  // clips' loop closure p90: blazer 55 -> 3.9 px, blanket 34 -> 7.4, and with visibility=false
  // vest 45 -> 9.6, printed 25 -> 15), but the blazer's coverage grows to 1.17 of the shirt with
  // a jagged edge by the collar, and the hoodie's IoU falls 0.79 -> 0.75 (docs/benchmarks.md).
  bool outlinePull = false;

  TrackerKind tracker = TrackerKind::Lk;

  // Tracking (pyramidal Lucas-Kanade).
  int lkWindow = 21;         // odd, 5-101
  int lkLevels = 3;          // 0-8
  double fbThreshold = 1.0;  // px of forward-backward error before a node is flagged
  // Gaussian sigma (px of each pyramid level) of the high-pass LK tracks on; 0 tracks the raw
  // luma. Shading on smooth material is low-frequency: removing it stops it from dragging the
  // nodes (ground-truth rig, 90 frames: turning cylinder drift 28.9 -> 3.3 px median; 2, 3, 6 and
  // 8 px were each worse overall than 4).
  double trackHighPass = 4.0;
  // Below this fraction the engine is Lost: of the trackable nodes LK tracked (lk), or of the
  // region's pixels in view that fit the key or the last frame (dense).
  double minTrackedFraction = 0.3;
  int reacquireInterval = 15;  // frames between region re-acquisition attempts while Lost
  // Dense tracker: frames Lost before a new key frame is taken (the texture then starts again at
  // a new place); until then the key frame's surface is searched for. 0 = never.
  int rekeyAfter = 150;

  // Unstable-node repair and visibility (their own stages).
  bool stabilize = true;
  double matchThreshold = 30.0;  // mean YCbCr patch difference, 0-255
  double motionThreshold = 4.0;  // px from the neighbours' median motion
  // Re-align nodes to the key frame's appearance every anchorInterval frames: it stops drift from
  // accumulating. Every frame it costs more and fights surfaces whose look changes (folds, turns);
  // every 5th frame was best on the ground-truth rig (panel drift 2.1 -> 0.6 px).
  bool anchorToKey = true;
  // Pyramid level of that alignment, 0-3. Full resolution measures the residual precisely enough
  // to hold the texture (90-frame rig, drift median: cloth-fabric 1.42 -> 0.27 px, cylinder
  // 3.13 -> 1.21 px against level 1); level 2 doubled the drift.
  int anchorLevel = 0;
  int anchorInterval = 5;  // frames between anchor passes, 1 = every frame
  // LK without the visibility stage (visibility=false, or off for a key frame whose colours do
  // not separate): each frame, move the mesh's outline nodes along their normals onto the key
  // frame's edge profile (OutlineSnap), since the drawn outline is then the mesh's. Off by
  // default: on the rendered clips it halves the outline error without visibility (cloth-plain
  // 0.149 -> 0.104, cylinder 0.360 -> 0.178) and on real clips it holds the texture (blazer loop
  // p90 55 -> 4.8 px), but on the blazer's white-on-white edge the outline turns jagged and
  // grows (coverage max 1.10 -> 1.21), and the hoodie's IoU falls 0.87 -> 0.84.
  bool outlineSnap = false;
  double maxNodeMotion = 80.0;  // px a node may move in one frame
  double stiffness = 4.0;       // smoothing of node motion about a global homography; 0 = off
  bool visibility = true;
  // Reuse the graph cut's graph and flow from the previous frame when its band is unchanged
  // (libmaxflow's reuse_trees); false rebuilds every frame, to measure what reuse saves.
  bool visibilityReuse = true;
  // Side in px of the local colour windows along the outline (Video SnapCut): each learns its own
  // colours at the key frame, and where they do not separate the outline follows the tracked
  // shape. 0 = one colour model for the whole outline. Off by default until the occluder mask
  // and hidden nodes land: at 48 the blazer clip's occluder share falls from 63 % to 35 % and its
  // loop p90 from 48 to 7 px, but the cut eats the shirt under the hands (IoU mean 0.76 -> 0.65),
  // and the lookalike scene's table (an occluder the windows never saw at the key frame) is
  // textured throughout (IoU min 0.61 -> 0.56).
  int visibilityWindow = 0;
  // Dense tracker: leave what is in front of the region (its outliers that look like an occluder:
  // a hand, a cup) untouched, and keep the mesh under it.
  bool occluderMask = true;

  bool debugOverlay = false;

  // Explains the first invalid value, or succeeds.
  Status check() const;
};

const char* toString(RegionSource source);
const char* toString(TextureWrap wrap);
const char* toString(TrackerKind tracker);
const char* toString(ShadingModel shading);
const char* toString(TextureFilter filter);
const char* toString(MappingKind mapping);
const char* toString(KeyFrameMode mode);

}  // namespace retexture
