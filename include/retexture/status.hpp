// SPDX-License-Identifier: GPL-3.0-or-later
// Status: success or a message a user can act on; used instead of exceptions.
#pragma once

#include <string>
#include <utility>

namespace retexture {

class Status {
 public:
  Status() = default;
  static Status success() { return Status(); }
  static Status error(std::string message) { return Status(std::move(message)); }

  bool ok() const { return !failed_; }
  explicit operator bool() const { return ok(); }
  const std::string& message() const { return message_; }

 private:
  explicit Status(std::string message) : failed_(true), message_(std::move(message)) {}
  bool failed_ = false;
  std::string message_;
};

}  // namespace retexture
