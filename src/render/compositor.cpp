// SPDX-License-Identifier: GPL-3.0-or-later
// Compositor: samples the texture at each pixel's UV and blends it in YCbCr (eq. 10-12).
#include "render/compositor.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

namespace retexture {

namespace {

constexpr int kShift = 15;  // blend weights are in 1/2^15
constexpr int kHalf = 1 << (kShift - 1);
constexpr int kStripRows = 8;           // rows folded and sampled at a time (stays in cache)
constexpr int kParallelPixels = 32768;  // below this, threads cost more than they save

// weight[c] = alpha * scale in 1/2^15, alpha = c / 255.
struct WeightLut {
  int w[256];
  explicit WeightLut(double scale) {
    for (int c = 0; c < 256; ++c)
      w[c] = static_cast<int>(std::lround(c / 255.0 * scale * (1 << kShift)));
  }
};

inline uint8_t blend(int base, int target, int weight) {
  return static_cast<uint8_t>(base + (((target - base) * weight + kHalf) >> kShift));
}

inline uint8_t clampByte(int v) {
  return static_cast<uint8_t>(std::min(std::max(v, 0), 255));
}

inline float noNan(float x) {
  return x == x ? x : 0.f;
}

// x folded into [0, period) (up to float rounding, which the periodic border absorbs).
inline float foldPeriodic(float x, float period, float inverse) {
  float q = noNan(x) * inverse;
  q = q > -1e9f ? (q < 1e9f ? q : 1e9f) : -1e9f;  // keeps the int conversion defined
  int qi = static_cast<int>(q);
  qi -= static_cast<float>(qi) > q;
  return noNan(x) - static_cast<float>(qi) * period;
}

// remap's fixed-point maps saturate beyond +-32767, so bring every uv into one period first.
void foldRow(const cv::Vec2f* src, cv::Vec2f* dst, int n, TextureWrap wrap, cv::Size tex) {
  const float w = static_cast<float>(tex.width), h = static_cast<float>(tex.height);
  if (wrap == TextureWrap::Clamp) {
    for (int i = 0; i < n; ++i) {
      const float u = noNan(src[i][0]), v = noNan(src[i][1]);
      dst[i] = cv::Vec2f(std::min(std::max(u, -1.f), w), std::min(std::max(v, -1.f), h));
    }
    return;
  }
  const float pu = wrap == TextureWrap::Mirror ? 2.f * w : w;
  const float pv = wrap == TextureWrap::Mirror ? 2.f * h : h;
  const float iu = 1.f / pu, iv = 1.f / pv;
  for (int i = 0; i < n; ++i)
    dst[i] = cv::Vec2f(foldPeriodic(src[i][0], pu, iu), foldPeriodic(src[i][1], pv, iv));
}

int borderFor(TextureWrap wrap) {
  switch (wrap) {
    case TextureWrap::Repeat:
      return cv::BORDER_WRAP;
    case TextureWrap::Mirror:
      return cv::BORDER_REFLECT;
    default:
      return cv::BORDER_REPLICATE;
  }
}

// Folds uv rows [r0, r1) into `fold` and samples the texture there into sampled rows [r0, r1).
void sampleRows(const cv::Mat& tex, const cv::Mat2f& uv, int r0, int r1, TextureWrap wrap,
                cv::Mat2f& fold, cv::Mat& sampled) {
  fold.create(r1 - r0, uv.cols);
  for (int r = r0; r < r1; ++r) foldRow(uv[r], fold[r - r0], uv.cols, wrap, tex.size());
  cv::Mat dst = sampled.rowRange(r0, r1);
  cv::remap(tex, dst, fold, cv::noArray(), cv::INTER_LINEAR, borderFor(wrap));
}

// Runs f(r0, r1) over strips of rows, on several threads when the area pays for them.
template <typename F>
void forStrips(int rows, int cols, F&& f) {
  const int strips = (rows + kStripRows - 1) / kStripRows;
  auto body = [&](const cv::Range& range) {
    try {
      for (int s = range.start; s < range.end; ++s)
        f(s * kStripRows, std::min(rows, (s + 1) * kStripRows));
    } catch (const cv::Exception&) {
      // Leaves this strip as it was: the frame path must not throw.
    }
  };
  if (static_cast<long>(rows) * cols < kParallelPixels)
    body(cv::Range(0, strips));
  else
    cv::parallel_for_(cv::Range(0, strips), body);
}

struct ChromaLayout {
  int sx = 2, sy = 2;  // subsampling
  uint8_t* cb = nullptr;
  uint8_t* cr = nullptr;
  int stride = 0, step = 1;  // bytes between chroma rows / between samples of one row
};

ChromaLayout chromaLayout(const FrameView& f) {
  ChromaLayout c;
  switch (f.format) {
    case PixelFormat::I420:
      c.cb = f.data[1], c.cr = f.data[2], c.stride = f.stride[1];  // V's stride: stride[2]
      break;
    case PixelFormat::NV12:
      c.cb = f.data[1], c.cr = f.data[1] + 1, c.stride = f.stride[1], c.step = 2;
      break;
    default:
      c.sx = 2, c.sy = 1, c.cb = f.data[0] + 1, c.cr = f.data[0] + 3, c.stride = f.stride[0],
      c.step = 4;
  }
  return c;
}

}  // namespace

void Compositor::composite(const UvMap& map, Texture& texture, TextureWrap wrap,
                           double shadingWeight, FrameView& frame) {
  if (map.empty() || texture.empty() || !frame.valid()) return;
  if (map.uv.size() != map.box.size() || map.coverage.size() != map.box.size()) return;
  const cv::Rect roi = map.box & cv::Rect(0, 0, frame.width, frame.height);
  if (roi.empty()) return;
  try {
    const cv::Rect local = roi - map.box.tl();
    const cv::Mat2f uv = map.uv(local);
    const cv::Mat1b coverage = map.coverage(local);
    const double m = std::min(std::max(shadingWeight, 0.0), 1.0);
    const WeightLut lumaWeight(m), alphaWeight(1.0);
    const int cols = roi.width;

    if (isYuv(frame.format) || frame.format == PixelFormat::GRAY8) {
      // Luma: Y = Yi + alpha * m * (Yt - Yi), eq. 12 blended by coverage.
      const bool gray = frame.format == PixelFormat::GRAY8;
      const cv::Mat tex =
          gray ? cv::Mat(texture.bgry()) : cv::Mat(texture.yuv(frame.matrix, frame.limitedRange));
      const int channel = gray ? 3 : 0, cn = tex.channels();
      const int step = frame.format == PixelFormat::YUY2 ? 2 : 1;
      sampled_.create(roi.size(), tex.type());
      forStrips(roi.height, cols, [&](int r0, int r1) {
        cv::Mat2f fold;
        sampleRows(tex, uv, r0, r1, wrap, fold, sampled_);
        for (int r = r0; r < r1; ++r) {
          uint8_t* y =
              frame.data[0] + static_cast<size_t>(roi.y + r) * frame.stride[0] + roi.x * step;
          const uint8_t* cov = coverage[r];
          const uint8_t* t = sampled_.ptr<uint8_t>(r) + channel;
          for (int x = 0; x < cols; ++x) {
            const int c = cov[x];
            if (c) y[x * step] = blend(y[x * step], t[x * cn], lumaWeight.w[c]);
          }
        }
      });
      if (gray) return;

      // Chroma at its own resolution: mean uv and mean coverage of each block (eq. 10-11).
      const ChromaLayout cl = chromaLayout(frame);
      const int crStride = frame.format == PixelFormat::I420 ? frame.stride[2] : cl.stride;
      const int cx0 = roi.x / cl.sx, cx1 = (roi.x + roi.width - 1) / cl.sx + 1;
      const int cy0 = roi.y / cl.sy, cy1 = (roi.y + roi.height - 1) / cl.sy + 1;
      const int cw = cx1 - cx0, ch = cy1 - cy0;
      chromaUv_.create(ch, cw);
      chromaCoverage_.create(ch, cw);
      chromaSampled_.create(ch, cw);
      forStrips(ch, cw * cl.sx, [&](int r0, int r1) {
        for (int r = r0; r < r1; ++r) {
          const int fy0 = (cy0 + r) * cl.sy, fy1 = std::min(fy0 + cl.sy, frame.height);
          const int ly0 = std::max(fy0, roi.y) - roi.y,
                    ly1 = std::min(fy1, roi.y + roi.height) - roi.y;
          cv::Vec2f* cuv = chromaUv_[r];
          uint8_t* ccov = chromaCoverage_[r];
          for (int x = 0; x < cw; ++x) {
            const int fx0 = (cx0 + x) * cl.sx, fx1 = std::min(fx0 + cl.sx, frame.width);
            const int lx0 = std::max(fx0, roi.x) - roi.x,
                      lx1 = std::min(fx1, roi.x + roi.width) - roi.x;
            cv::Vec2f sum(0.f, 0.f);
            int covSum = 0;
            for (int ly = ly0; ly < ly1; ++ly)
              for (int lx = lx0; lx < lx1; ++lx) sum += uv(ly, lx), covSum += coverage(ly, lx);
            const int inBox = (ly1 - ly0) * (lx1 - lx0), inFrame = (fy1 - fy0) * (fx1 - fx0);
            cuv[x] = sum * (1.f / inBox);
            ccov[x] = static_cast<uint8_t>((covSum + inFrame / 2) / inFrame);
          }
        }
        cv::Mat2f fold;
        sampleRows(tex, chromaUv_, r0, r1, wrap, fold, chromaSampled_);
        for (int r = r0; r < r1; ++r) {
          uint8_t* cb = cl.cb + static_cast<size_t>(cy0 + r) * cl.stride + cx0 * cl.step;
          uint8_t* cr = cl.cr + static_cast<size_t>(cy0 + r) * crStride + cx0 * cl.step;
          const uint8_t* ccov = chromaCoverage_[r];
          const cv::Vec3b* t = chromaSampled_[r];
          for (int x = 0; x < cw; ++x) {
            const int c = ccov[x];
            if (!c) continue;
            cb[x * cl.step] = blend(cb[x * cl.step], t[x][1], alphaWeight.w[c]);
            cr[x * cl.step] = blend(cr[x * cl.step], t[x][2], alphaWeight.w[c]);
          }
        }
      });
      return;
    }

    // RGB family: RGB_t + (1 - m) * (Yi - Yt), clamped, then blended by coverage (BT.601).
    const int bpp = bytesPerPixel(frame.format);
    const bool rgbOrder = frame.format == PixelFormat::RGB || frame.format == PixelFormat::RGBx ||
                          frame.format == PixelFormat::RGBA;
    const int offB = rgbOrder ? 2 : 0, offR = rgbOrder ? 0 : 2;
    int shift[511];  // (1 - m) * (Yi - Yt) for Yi - Yt in -255..255
    for (int d = -255; d <= 255; ++d) shift[d + 255] = static_cast<int>(std::lround((1.0 - m) * d));
    const cv::Mat tex(texture.bgry());
    sampled_.create(roi.size(), tex.type());
    forStrips(roi.height, cols, [&](int r0, int r1) {
      cv::Mat2f fold;
      sampleRows(tex, uv, r0, r1, wrap, fold, sampled_);
      for (int r = r0; r < r1; ++r) {
        uint8_t* p = frame.data[0] + static_cast<size_t>(roi.y + r) * frame.stride[0] + roi.x * bpp;
        const uint8_t* cov = coverage[r];
        const cv::Vec4b* t = sampled_.ptr<cv::Vec4b>(r);
        for (int x = 0; x < cols; ++x, p += bpp) {
          const int c = cov[x];
          if (!c) continue;
          const int b = p[offB], g = p[1], rr = p[offR];
          const int yi = (19595 * rr + 38470 * g + 7471 * b + 32768) >> 16;
          const int d = shift[yi - t[x][3] + 255], w = alphaWeight.w[c];
          p[offB] = blend(b, clampByte(t[x][0] + d), w);
          p[1] = blend(g, clampByte(t[x][1] + d), w);
          p[offR] = blend(rr, clampByte(t[x][2] + d), w);
        }
      }
    });
  } catch (const cv::Exception&) {
    // The frame path must not throw; a failed composite leaves the frame (partly) unchanged.
  }
}

}  // namespace retexture
