// SPDX-License-Identifier: GPL-3.0-or-later
// SwatchSynthesizer: raster-order patch placement on a (wrapping) canvas, seams by SeamCut.
#include "render/swatch_synthesizer.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <new>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace retexture {
namespace {

std::string sizeText(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

// Patch origins along one side. Wrapping: n evenly spread origins, so that the last patch
// overlaps the first as much as any other pair; otherwise a fixed step, the canvas then ends a
// patch after the last origin.
std::vector<int> origins(int length, int side, int step, bool wrap) {
  std::vector<int> starts;
  const int n = wrap ? std::max(2, (length + step - 1) / step)
                     : std::max(1, (length - side + step - 1) / step + 1);
  for (int i = 0; i < n; ++i)
    starts.push_back(wrap ? static_cast<int>(int64_t(i) * length / n) : i * step);
  return starts;
}

// Each patch's generator: the seed and the patch's index, whatever thread places it.
uint64_t patchSeed(uint64_t seed, int id) {
  return seed + 0x9E3779B97F4A7C15ull * static_cast<uint64_t>(id + 1);
}

// Whether two patches of `side` px at a and b touch along one axis: one's window (its ring
// included) meets the other's pixels.
bool touches(int a, int b, int side, int length, bool wrap) {
  int d = b - a;
  if (wrap) {
    d = cv::borderInterpolate(d, length, cv::BORDER_WRAP);
    if (d > length / 2) d -= length;
  }
  return std::abs(d) <= side + 1;
}

}  // namespace

SwatchSynthesizer::SwatchSynthesizer(const SwatchOptions& options) : options_(options) {
  for (auto& p : placers_) p = std::make_unique<PatchPlacer>(options.tolerance, options.reconcile);
}

// A wavefront: patch (r, c) is in wave c + 2 r, so that it follows its left neighbour and the
// three above it, as in raster order, while patches two columns and a row apart, which do not
// touch, are placed at once. (Two bands of rows at once, the other way to use two cores, starts
// the second band at a random place: a periodic texture's rows then miss each other's phase.)
// Where patches of one wave would touch (a canvas of a few patches), every patch is a wave.
std::vector<std::vector<int>> SwatchSynthesizer::wavePlan(const std::vector<int>& xs,
                                                          const std::vector<int>& ys, int side,
                                                          cv::Size canvas, bool wrap) {
  const int n = static_cast<int>(xs.size()), m = static_cast<int>(ys.size());
  std::vector<std::vector<int>> waves(n + 2 * m);
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < n; ++c) waves[c + 2 * r].push_back(r * n + c);
  for (const std::vector<int>& wave : waves)
    for (size_t i = 0; i < wave.size(); ++i)
      for (size_t j = i + 1; j < wave.size(); ++j) {
        const int a = wave[i], b = wave[j];
        if (touches(xs[a % n], xs[b % n], side, canvas.width, wrap) &&
            touches(ys[a / n], ys[b / n], side, canvas.height, wrap)) {
          std::vector<std::vector<int>> serial(n * m);
          for (int k = 0; k < n * m; ++k) serial[k] = {k};
          return serial;
        }
      }
  return waves;
}

Status SwatchSynthesizer::placeWave(const std::vector<int>& wave, const std::vector<int>& xs,
                                    const std::vector<int>& ys, QuiltCanvas& canvas) {
  const int n = static_cast<int>(xs.size());
  const int count = static_cast<int>(wave.size());
  const int parts = std::min(count, static_cast<int>(placers_.size()));
  std::vector<Status> status(parts);
  // Part g places its share of the wave with placers_[g]; parts touch no common pixel.
  const auto body = [&](const cv::Range& range) {
    for (int g = range.start; g < range.end; ++g) {
      try {
        for (int i = g * count / parts; i < (g + 1) * count / parts && status[g]; ++i) {
          const int id = wave[i];
          cv::RNG rng(patchSeed(options_.seed, id));
          status[g] =
              placers_[g]->place({xs[id % n], ys[id / n]}, id, rng, canvas, placements_[id]);
        }
      } catch (const cv::Exception& e) {
        status[g] =
            Status::error(std::string("swatch synthesis: ") + e.what(), StatusCode::Internal);
      } catch (const std::bad_alloc&) {
        status[g] = Status::error("swatch synthesis: out of memory", StatusCode::Internal);
      }
    }
  };
  if (parts == 1)
    body(cv::Range(0, 1));
  else
    cv::parallel_for_(cv::Range(0, parts), body);
  for (const Status& st : status)
    if (!st) return st;
  return Status::success();
}

Status SwatchOptions::check() const {
  if (patchSize != 0 && (patchSize < 8 || patchSize > SwatchSynthesizer::kMaxSwatchSide))
    return Status::error("swatch patch size is " + std::to_string(patchSize) +
                         "; it must be 0 (automatic) or between 8 and " +
                         std::to_string(SwatchSynthesizer::kMaxSwatchSide));
  if (!(overlap >= 0.1 && overlap <= 0.5))
    return Status::error("swatch patch overlap is " + std::to_string(overlap) +
                         "; it must be between 0.1 and 0.5 of the patch side");
  if (!(reconcile >= 0.0 && reconcile <= 16.0))
    return Status::error("swatch seam reconcile sigma is " + std::to_string(reconcile) +
                         " px; it must be between 0 (off) and 16");
  if (!(tolerance >= 0.0 && tolerance <= 10.0))
    return Status::error("swatch match tolerance is " + std::to_string(tolerance) +
                         "; it must be between 0 and 10");
  return Status::success();
}

Status SwatchSynthesizer::checkSwatch(const cv::Mat3b& swatch) {
  if (swatch.empty()) return Status::error("the texture swatch is empty");
  const int shorter = std::min(swatch.cols, swatch.rows);
  const int longer = std::max(swatch.cols, swatch.rows);
  if (shorter < kMinSwatchSide)
    return Status::error("the texture swatch is " + sizeText(swatch.size()) +
                         " pixels: it needs at least " + std::to_string(kMinSwatchSide) +
                         " on a side to take patches from");
  if (longer > kMaxSwatchSide)
    return Status::error("the texture swatch is " + sizeText(swatch.size()) + " pixels: at most " +
                         std::to_string(kMaxSwatchSide) +
                         " on a side; crop it, or use an image that large as the texture itself");
  return Status::success();
}

Status SwatchSynthesizer::load(const std::string& path, cv::Mat3b& swatch) {
  if (!std::ifstream(path, std::ios::binary))
    return Status::error("cannot read texture swatch '" + path + "'", StatusCode::NotFound);
  cv::Mat image;
  try {
    image = cv::imread(path, cv::IMREAD_COLOR);
  } catch (const cv::Exception&) {
    image.release();
  }
  if (image.empty() || image.type() != CV_8UC3)
    return Status::error("cannot read texture swatch '" + path + "'");
  Status st = checkSwatch(image);
  if (!st) return Status::error("'" + path + "': " + st.message());
  swatch = image;
  return Status::success();
}

int SwatchSynthesizer::patchSide(cv::Size swatch) const {
  const int shorter = std::min(swatch.width, swatch.height);
  if (options_.patchSize > 0) return std::min(options_.patchSize, shorter);
  return std::clamp(shorter / 2, 8, 64);
}

Status SwatchSynthesizer::synthesize(const cv::Mat3b& swatch, cv::Size size, cv::Mat3b& out,
                                     cv::Mat1i* patches) {
  Status st = options_.check();
  if (st) st = checkSwatch(swatch);
  if (!st) return st;
  const int side = patchSide(swatch.size());
  const int least = options_.tileable ? 2 * side : 1;
  if (std::min(size.width, size.height) < least ||
      std::max(size.width, size.height) > kMaxOutputSide)
    return Status::error("a texture synthesized from a swatch is " + sizeText(size) +
                         " pixels: each side must be between " + std::to_string(least) + " and " +
                         std::to_string(kMaxOutputSide));
  const int overlap = std::max(2, static_cast<int>(std::lround(side * options_.overlap)));
  const int step = side - overlap;
  const bool wrap = options_.tileable;
  const std::vector<int> xs = origins(size.width, side, step, wrap);
  const std::vector<int> ys = origins(size.height, side, step, wrap);
  QuiltCanvas canvas(wrap ? size : cv::Size(xs.back() + side, ys.back() + side), wrap);
  placements_.assign(xs.size() * ys.size(), PatchPlacement{});
  try {
    for (auto& p : placers_) p->setSwatch(swatch, side);
    for (const std::vector<int>& wave : wavePlan(xs, ys, side, canvas.colour().size(), wrap)) {
      st = placeWave(wave, xs, ys, canvas);
      if (!st) return st;
    }
    if (options_.blend) {
      st = blender_.blend(swatch, side, placements_, canvas.label(), wrap, canvas.colour());
      if (!st) return st;
    }
  } catch (const cv::Exception& e) {
    return Status::error(std::string("swatch synthesis: ") + e.what(), StatusCode::Internal);
  }
  const cv::Rect box(0, 0, size.width, size.height);
  out = canvas.colour()(box).clone();
  if (patches) *patches = canvas.label()(box).clone();
  return Status::success();
}

}  // namespace retexture
