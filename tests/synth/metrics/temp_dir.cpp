// SPDX-License-Identifier: GPL-3.0-or-later
// TempDir: unique per process and instance.
#include "metrics/temp_dir.hpp"

#include <unistd.h>

#include <atomic>
#include <filesystem>

namespace retexture::metrics {

namespace fs = std::filesystem;

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  std::error_code ec;
  const fs::path p = fs::temp_directory_path(ec) / ("retexture-bench-" + std::to_string(getpid()) +
                                                    "-" + std::to_string(counter++));
  fs::create_directories(p, ec);
  path_ = p.string();
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

}  // namespace retexture::metrics
