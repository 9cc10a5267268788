// SPDX-License-Identifier: GPL-3.0-or-later
// Status: success or a message a user can act on, with a code saying what kind of failure.
#pragma once

#include <string>
#include <utility>

namespace retexture {

// What failed, so that a client can choose its own error domain without probing for causes.
enum class StatusCode {
  Ok,
  Invalid,   // a setting or an input file's content is wrong (the default for errors)
  NotFound,  // a named file does not exist or cannot be opened
  Empty,     // the input holds nothing to work on (e.g. an empty region)
  Internal,  // a library failure or out of memory
};

class Status {
 public:
  Status() = default;
  static Status success() { return Status(); }
  static Status error(std::string message, StatusCode code = StatusCode::Invalid) {
    return Status(std::move(message), code == StatusCode::Ok ? StatusCode::Invalid : code);
  }

  bool ok() const { return code_ == StatusCode::Ok; }
  explicit operator bool() const { return ok(); }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  Status(std::string message, StatusCode code) : code_(code), message_(std::move(message)) {}
  StatusCode code_ = StatusCode::Ok;
  std::string message_;
};

}  // namespace retexture
