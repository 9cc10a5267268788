// SPDX-License-Identifier: GPL-3.0-or-later
// SwatchSynthesizer: raster-order patch placement on a (wrapping) canvas, seams by SeamCut.
#include "render/swatch_synthesizer.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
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

}  // namespace

// Texture placed so far, its state per pixel (SeamCut's kEmpty / kFilled) and patch index.
struct SwatchSynthesizer::Canvas {
  cv::Mat3b colour;
  cv::Mat1b state;
  cv::Mat1i label;
  bool wrap = false;
  std::vector<int> xs, ys;  // window column / row -> canvas column / row, or -1 beyond it

  Canvas(cv::Size size, bool wraps)
      : colour(size, cv::Vec3b(0, 0, 0)),
        state(size, SeamCut::kEmpty),
        label(size, -1),
        wrap(wraps) {}

  void index(int from, int count, int length, std::vector<int>& out) const {
    out.resize(count);
    for (int i = 0; i < count; ++i) {
      const int c = from + i;
      out[i] = wrap ? (c % length + length) % length : (c >= 0 && c < length ? c : -1);
    }
  }
  // The (side + 2)^2 window around the patch at `at`, ring included.
  void gather(cv::Point at, int side, cv::Mat3b& old, cv::Mat1b& st) {
    index(at.x - 1, side + 2, colour.cols, xs);
    index(at.y - 1, side + 2, colour.rows, ys);
    old.create(side + 2, side + 2);
    st.create(side + 2, side + 2);
    for (int y = 0; y < side + 2; ++y) {
      for (int x = 0; x < side + 2; ++x) {
        const bool in = xs[x] >= 0 && ys[y] >= 0;
        old(y, x) = in ? colour(ys[y], xs[x]) : cv::Vec3b(0, 0, 0);
        st(y, x) = in ? state(ys[y], xs[x]) : SeamCut::kOutside;
      }
    }
  }
  // The patch's taken pixels onto the canvas (indices of the last gather).
  void scatter(const cv::Mat3b& patch, const cv::Mat1b& take, int id) {
    for (int y = 0; y < patch.rows; ++y) {
      for (int x = 0; x < patch.cols; ++x) {
        const int cx = xs[x + 1], cy = ys[y + 1];
        if (!take(y, x) || cx < 0 || cy < 0) continue;
        colour(cy, cx) = patch(y, x);
        state(cy, cx) = SeamCut::kFilled;
        label(cy, cx) = id;
      }
    }
  }
};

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
  Canvas canvas(wrap ? size : cv::Size(xs.back() + side, ys.back() + side), wrap);
  matcher_.setSwatch(swatch, side);
  cv::RNG rng(options_.seed);
  int id = 0;
  try {
    for (int y : ys) {
      for (int x : xs) {
        st = place(swatch, cv::Point(x, y), side, id++, rng, canvas);
        if (!st) return st;
      }
    }
  } catch (const cv::Exception& e) {
    return Status::error(std::string("swatch synthesis: ") + e.what(), StatusCode::Internal);
  }
  const cv::Rect box(0, 0, size.width, size.height);
  out = canvas.colour(box).clone();
  if (patches) *patches = canvas.label(box).clone();
  return Status::success();
}

Status SwatchSynthesizer::place(const cv::Mat3b& swatch, cv::Point at, int side, int id,
                                cv::RNG& rng, Canvas& canvas) {
  canvas.gather(at, side, old_, state_);
  const cv::Rect inner(1, 1, side, side);
  cv::compare(state_(inner), SeamCut::kFilled, overlap_, cv::CMP_EQ);
  cv::Point from;
  if (cv::countNonZero(overlap_) == 0) {
    from =
        cv::Point(rng.uniform(0, swatch.cols - side + 1), rng.uniform(0, swatch.rows - side + 1));
  } else {
    from = choose(old_(inner), overlap_, rng);
  }
  const cv::Mat3b patch = swatch(cv::Rect(from, cv::Size(side, side)));
  Status st = cut_.cut(old_, state_, patch, take_);
  if (!st) return st;
  if (options_.reconcile > 0.0) {
    reconcile(patch, take_, corrected_);
    canvas.scatter(corrected_, take_, id);
  } else {
    canvas.scatter(patch, take_, id);
  }
  return Status::success();
}

void SwatchSynthesizer::reconcile(const cv::Mat3b& patch, const cv::Mat1b& take, cv::Mat3b& out) {
  // Where the patch meets kept texture (overlap cells within 1 px of the seam, either side),
  // the colour mismatch old - new; spread smoothly over the patch by normalised convolution.
  const int side = patch.rows;
  cv::Mat1b kept;
  cv::compare(state_(cv::Rect(1, 1, side, side)), SeamCut::kFilled, kept, cv::CMP_EQ);
  cv::Mat1b away = kept & ~take, seam;
  cv::dilate(away, seam, cv::Mat());
  cv::Mat1b near;
  cv::dilate(take, near, cv::Mat());
  seam &= near & kept;
  cv::Mat3f mismatch;
  cv::subtract(old_(cv::Rect(1, 1, side, side)), patch, mismatch, seam, CV_32F);
  mismatch.setTo(cv::Scalar::all(0), ~seam);
  cv::Mat1f weight;
  seam.convertTo(weight, CV_32F, 1.0 / 255.0);
  const double sigma = options_.reconcile;
  cv::GaussianBlur(mismatch, mismatch, cv::Size(), sigma, sigma, cv::BORDER_CONSTANT);
  cv::GaussianBlur(weight, weight, cv::Size(), sigma, sigma, cv::BORDER_CONSTANT);
  out.create(patch.size());
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      const float w = weight(y, x);
      const cv::Vec3f c = w > 1e-4f ? mismatch(y, x) / w : cv::Vec3f();
      const cv::Vec3b p = patch(y, x);
      out(y, x) = cv::Vec3b(cv::saturate_cast<uint8_t>(p[0] + c[0]),
                            cv::saturate_cast<uint8_t>(p[1] + c[1]),
                            cv::saturate_cast<uint8_t>(p[2] + c[2]));
    }
  }
}

cv::Point SwatchSynthesizer::choose(const cv::Mat3b& templ, const cv::Mat1b& overlap,
                                    cv::RNG& rng) {
  matcher_.match(templ, overlap, cost_);
  double best = 0.0;
  cv::minMaxLoc(cost_, &best);
  // Near-exact matches (a regular pattern's periods) all qualify: one level per channel and
  // pixel of slack, which also absorbs the FFT's rounding.
  const double slack = 3.0 * cv::countNonZero(overlap);
  const float limit = static_cast<float>(std::max(best, 0.0) * (1.0 + options_.tolerance) + slack);
  candidates_.clear();
  for (int y = 0; y < cost_.rows; ++y) {
    const float* row = cost_[y];
    for (int x = 0; x < cost_.cols; ++x)
      if (row[x] <= limit) candidates_.emplace_back(x, y);
  }
  if (candidates_.empty()) {  // cannot happen (the best is within); keep the best anyway
    cv::Point at;
    cv::minMaxLoc(cost_, nullptr, nullptr, &at);
    return at;
  }
  return candidates_[rng.uniform(0, static_cast<int>(candidates_.size()))];
}

}  // namespace retexture
