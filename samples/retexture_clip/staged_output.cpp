// SPDX-License-Identifier: GPL-3.0-or-later
// StagedOutput: mkstemp/mkdtemp beside the output, rename(2) into place at the end.
#include "staged_output.hpp"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace retexture_clip {
namespace {

using retexture::Status;

// The one integer conversion of a pattern: where it starts, its length and its zero-padded width.
struct Conversion {
  size_t at = std::string::npos;
  size_t length = 0;
  int width = 0;
  bool zero = false;
};

// False unless `pattern` holds exactly one %d/%i/%u (with an optional 0 flag and width).
bool findConversion(const std::string& pattern, Conversion& out) {
  int found = 0;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
      ++i;
      continue;
    }
    size_t j = i + 1;
    const bool zero = j < pattern.size() && pattern[j] == '0';
    if (zero) ++j;
    int width = 0;
    while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j])) &&
           width < 100)
      width = width * 10 + (pattern[j++] - '0');
    if (j >= pattern.size() || std::strchr("diu", pattern[j]) == nullptr || width >= 100)
      return false;
    out = {i, j + 1 - i, width, zero};
    ++found;
    i = j;
  }
  return found == 1;
}

std::string unescapePercent(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '%' && i + 1 < text.size() && text[i + 1] == '%') ++i;
  }
  return out;
}

std::string directoryOf(const std::string& path) {
  const size_t slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string baseOf(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string extensionOf(const std::string& path) {
  const std::string base = baseOf(path);
  const size_t dot = base.rfind('.');
  return dot == std::string::npos ? std::string() : base.substr(dot);
}

Status systemError(const std::string& what) {
  return Status::error(what + ": " + std::strerror(errno), retexture::StatusCode::NotFound);
}

}  // namespace

bool StagedOutput::isSequence(const std::string& path) {
  Conversion c;
  return findConversion(baseOf(path), c);
}

std::string StagedOutput::sequenceName(const std::string& pattern, uint64_t index) {
  const std::string dir = pattern.find('/') == std::string::npos ? "" : directoryOf(pattern) + "/";
  const std::string base = baseOf(pattern);
  Conversion c;
  if (!findConversion(base, c)) return pattern;
  char number[128];
  std::snprintf(number, sizeof number, c.zero ? "%0*llu" : "%*llu", c.width,
                static_cast<unsigned long long>(index));
  return dir + unescapePercent(base.substr(0, c.at)) + number +
         unescapePercent(base.substr(c.at + c.length));
}

StagedOutput::~StagedOutput() {
  if (!committed_) discard();
}

Status StagedOutput::open(const std::string& path) {
  discard();
  final_ = path;
  committed_ = false;
  sequence_ = isSequence(path);
  const std::string dir = directoryOf(path);
  if (access(dir.c_str(), W_OK) != 0) return systemError("cannot write to the directory " + dir);
  if (sequence_) {
    std::string name = dir + "/.retexture-clip-XXXXXX";
    if (!mkdtemp(name.data())) return systemError("cannot create a temporary directory in " + dir);
    stagingDir_ = name;
    staging_ = name + "/%06d" + extensionOf(path);
    return Status::success();
  }
  std::string name = dir + "/." + baseOf(path) + ".part-XXXXXX";
  const int fd = mkstemp(name.data());
  if (fd < 0) return systemError("cannot create a temporary file in " + dir);
  // mkstemp's 0600 would survive the rename: give the file the mode a new file gets.
  const mode_t mask = umask(0);
  umask(mask);
  fchmod(fd, 0666 & ~mask);
  close(fd);
  staging_ = name;
  return Status::success();
}

Status StagedOutput::commit(uint64_t frames) {
  if (staging_.empty()) return Status::error("nothing was written to " + final_);
  if (!sequence_) {
    if (std::rename(staging_.c_str(), final_.c_str()) != 0)
      return systemError("cannot rename " + staging_ + " to " + final_);
  } else {
    char from[4096];
    for (uint64_t i = 0; i < frames; ++i) {
      std::snprintf(from, sizeof from, "%s/%06llu%s", stagingDir_.c_str(),
                    static_cast<unsigned long long>(i), extensionOf(final_).c_str());
      const std::string to = sequenceName(final_, i);
      if (std::rename(from, to.c_str()) != 0)
        return systemError("cannot rename " + std::string(from) + " to " + to);
    }
  }
  committed_ = true;
  discard();
  return Status::success();
}

void StagedOutput::discard() {
  if (!stagingDir_.empty()) {
    if (DIR* d = opendir(stagingDir_.c_str())) {
      while (const dirent* e = readdir(d))
        if (std::strcmp(e->d_name, ".") != 0 && std::strcmp(e->d_name, ".."))
          unlink((stagingDir_ + "/" + e->d_name).c_str());
      closedir(d);
    }
    rmdir(stagingDir_.c_str());
  } else if (!staging_.empty() && !committed_) {
    unlink(staging_.c_str());
  }
  stagingDir_.clear();
  staging_.clear();
}

}  // namespace retexture_clip
