// SPDX-License-Identifier: GPL-3.0-or-later
// TempDir: a private temporary directory, removed with everything in it on destruction.
#pragma once

#include <string>

namespace retexture::metrics {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string file(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

}  // namespace retexture::metrics
