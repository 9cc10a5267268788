// SPDX-License-Identifier: GPL-3.0-or-later
// retexture-swatch-bench: seam energy and time of swatch synthesis per swatch kind and size.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "keep_freed_memory.hpp"
#include "render/seam_energy.hpp"
#include "render/swatch_synthesizer.hpp"
#include "swatch_kinds.hpp"

namespace {

using retexture::SwatchSynthesizer;

constexpr const char* kUsage =
    "Usage: retexture-swatch-bench [--size N] [--runs R] [--out DIR] [--sheet FILE]\n"
    "                              [--patch P] [--overlap F] [--tolerance T] [--reconcile S]\n"
    "                              [--no-blend] [PHOTO...]\n"
    "Synthesizes an N x N (default 1024) tileable texture from generated swatches (bricks,\n"
    "fine-noise, noise, coarse-noise, pebbles, grain at 64 and 128 px) and from a 64 and a\n"
    "128 px crop of each PHOTO (FILE, or FILE@X,Y to crop at X,Y rather than the centre), and\n"
    "prints per swatch the seam energy ratio (gradient energy across patch seams / the swatch's\n"
    "mean gradient energy, wrap-around seams included), the median wall-clock and CPU time of\n"
    "R runs (default 5) and whether the runs agreed bit for bit. DIR (default\n"
    "/tmp/retexture-swatch): a PNG of each result and a band (swatch | part of the result).\n"
    "--sheet: the 128 px bands of bricks, pebbles, grain and the photos, stacked, for docs/.\n"
    "--patch, --overlap, --tolerance, --reconcile: SwatchOptions (defaults: automatic, 0.25,\n"
    "0.1, 0 = off). --no-blend: without the gradient-domain seam blend.\n";

struct Case {
  std::string name;
  cv::Mat3b swatch;
};

struct Outcome {
  cv::Mat3b texture;
  cv::Mat1i patches;
  double ms = 0.0, cpuMs = 0.0;  // medians: wall clock, and the process's CPU time (threads)
  bool same = true;
};

// On a shared machine the wall clock also counts other processes' time slices; the CPU time of
// every thread of this process does not (the synthesis runs on two).
double processCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

Outcome run(const cv::Mat3b& swatch, int size, int runs, const retexture::SwatchOptions& options) {
  Outcome o;
  std::vector<double> ms, cpu;
  for (int r = 0; r < runs; ++r) {
    SwatchSynthesizer synth(options);
    cv::Mat3b texture;
    cv::Mat1i patches;
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = processCpuMs();
    const retexture::Status st = synth.synthesize(swatch, cv::Size(size, size), texture, &patches);
    cpu.push_back(processCpuMs() - c0);
    ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    if (!st) {
      std::fprintf(stderr, "synthesis failed: %s\n", st.message().c_str());
      std::exit(1);
    }
    if (r == 0)
      o.texture = texture, o.patches = patches;
    else
      o.same = o.same && cv::norm(texture, o.texture, cv::NORM_INF) == 0.0;
  }
  std::sort(ms.begin(), ms.end());
  std::sort(cpu.begin(), cpu.end());
  o.ms = ms[ms.size() / 2];
  o.cpuMs = cpu[cpu.size() / 2];
  return o;
}

std::vector<Case> cases(const std::vector<std::string>& photos) {
  std::vector<Case> all;
  for (int side : {64, 128})
    for (const char* kind : {"bricks", "fine-noise", "noise", "coarse-noise", "pebbles", "grain"})
      all.push_back({std::string(kind) + "-" + std::to_string(side),
                     retexture::SwatchKinds::byName(kind, side, 7)});
  for (const std::string& spec : photos) {
    // FILE or FILE@X,Y: crops at (X, Y), else at the centre.
    const size_t at = spec.find('@');
    const std::string path = spec.substr(0, at);
    const cv::Mat3b photo = cv::imread(path, cv::IMREAD_COLOR);
    if (photo.empty()) {
      std::fprintf(stderr, "cannot read %s\n", path.c_str());
      continue;
    }
    int x = -1, y = -1;
    if (at != std::string::npos) std::sscanf(spec.c_str() + at + 1, "%d,%d", &x, &y);
    const std::string base = path.substr(path.find_last_of('/') + 1);
    for (int side : {64, 128}) {
      const cv::Rect crop(x >= 0 ? x : (photo.cols - side) / 2,
                          y >= 0 ? y : (photo.rows - side) / 2, side, side);
      if ((crop & cv::Rect(0, 0, photo.cols, photo.rows)) != crop) continue;
      all.push_back({"photo:" + base + "-" + std::to_string(side), photo(crop).clone()});
    }
  }
  return all;
}

// One band of the before/after picture: the swatch, then a 1:1 part of the result.
cv::Mat3b band(const cv::Mat3b& swatch, const cv::Mat3b& texture, int height, int width) {
  cv::Mat3b out(height, width, cv::Vec3b(255, 255, 255));
  const cv::Mat3b s =
      swatch(cv::Rect(0, 0, std::min(swatch.cols, height), std::min(swatch.rows, height)));
  s.copyTo(out(cv::Rect(0, 0, s.cols, s.rows)));
  const int x0 = height + 8;
  texture(cv::Rect(0, 0, width - x0, height)).copyTo(out(cv::Rect(x0, 0, width - x0, height)));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  retexture::keepFreedMemoryInHeap();
  int size = 1024, runs = 5;
  retexture::SwatchOptions options;
  std::string outDir = "/tmp/retexture-swatch", sheet;
  std::vector<std::string> photos;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool hasValue = i + 1 < argc;
    if (arg == "--help" || arg == "-h") return std::fputs(kUsage, stdout), 0;
    if (arg == "--size" && hasValue)
      size = std::atoi(argv[++i]);
    else if (arg == "--runs" && hasValue)
      runs = std::max(1, std::atoi(argv[++i]));
    else if (arg == "--out" && hasValue)
      outDir = argv[++i];
    else if (arg == "--sheet" && hasValue)
      sheet = argv[++i];
    else if (arg == "--patch" && hasValue)
      options.patchSize = std::atoi(argv[++i]);
    else if (arg == "--overlap" && hasValue)
      options.overlap = std::atof(argv[++i]);
    else if (arg == "--tolerance" && hasValue)
      options.tolerance = std::atof(argv[++i]);
    else if (arg == "--reconcile" && hasValue)
      options.reconcile = std::atof(argv[++i]);
    else if (arg == "--no-blend")
      options.blend = false;
    else if (arg.rfind("--", 0) == 0)
      return std::fputs(kUsage, stderr), 2;
    else
      photos.push_back(arg);
  }
  std::system(("mkdir -p '" + outDir + "'").c_str());
  std::printf("%-24s %5s %5s %7s %9s %9s %7s %7s %7s %7s\n", "swatch", "side", "patch", "patches",
              "seam", "swatch", "ratio", "band2", "ms", "cpu-ms");
  std::vector<cv::Mat3b> bands;
  for (const Case& c : cases(photos)) {
    const Outcome o = run(c.swatch, size, runs, options);
    const retexture::SeamEnergyReport e =
        retexture::SeamEnergy::measure(o.texture, o.patches, c.swatch, true);
    double maxId = 0.0;
    cv::minMaxLoc(o.patches, nullptr, &maxId);
    std::printf("%-24s %5d %5d %7d %9.1f %9.1f %7.3f %7.3f %7.1f %7.1f%s\n", c.name.c_str(),
                c.swatch.cols, SwatchSynthesizer(options).patchSide(c.swatch.size()),
                int(maxId) + 1, e.seam, e.swatch, e.ratio, e.bandRatio, o.ms, o.cpuMs,
                o.same ? "" : "  NOT DETERMINISTIC");
    std::string file = c.name;
    std::replace(file.begin(), file.end(), ':', '_');
    cv::imwrite(outDir + "/" + file + ".png", o.texture);
    cv::imwrite(outDir + "/" + file + "-band.png", band(c.swatch, o.texture, c.swatch.rows, 520));
    if (c.swatch.cols == 128 && c.name.find("noise") == std::string::npos &&
        c.name.rfind("photo", 0) != 0)
      bands.push_back(band(c.swatch, o.texture, 128, 520));
  }
  if (!sheet.empty() && !bands.empty()) {
    cv::Mat3b picture;
    cv::vconcat(bands, picture);
    cv::imwrite(sheet, picture, {cv::IMWRITE_PNG_COMPRESSION, 9});
  }
  return 0;
}
