// Status and StatusOr: the result of an operation that can fail for reasons
// outside the program's control (I/O, decoding, a malformed file, a locked
// index). Violated preconditions are bugs and use VIDX_CHECK (core/check.h).
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "core/check.h"

namespace vidx {

class Status {
 public:
  enum class Code {
    kOk = 0,
    kInvalidArgument,  // The caller (usually the user) gave a bad value.
    kNotFound,         // A path, id or label does not exist.
    kIoError,          // Reading or writing a file failed.
    kCorrupt,          // A file exists but its content does not parse.
    kUnsupported,      // A valid input this build cannot handle.
    kAborted,          // Interrupted or cancelled.
    kInternal,         // Unexpected failure of a library (e.g. SQLite).
  };

  Status() = default;
  static Status Ok() { return Status(); }
  static Status InvalidArgument(std::string m) { return {Code::kInvalidArgument, std::move(m)}; }
  static Status NotFound(std::string m) { return {Code::kNotFound, std::move(m)}; }
  static Status IoError(std::string m) { return {Code::kIoError, std::move(m)}; }
  static Status Corrupt(std::string m) { return {Code::kCorrupt, std::move(m)}; }
  static Status Unsupported(std::string m) { return {Code::kUnsupported, std::move(m)}; }
  static Status Aborted(std::string m) { return {Code::kAborted, std::move(m)}; }
  static Status Internal(std::string m) { return {Code::kInternal, std::move(m)}; }

  bool ok() const { return code_ == Code::kOk; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }
  // "invalid argument: <message>" or "ok".
  std::string ToString() const;

  // Returns a copy whose message is prefixed with `context + ": "`.
  Status WithContext(const std::string& context) const;

 private:
  Status(Code code, std::string message) : code_(code), message_(std::move(message)) {}
  Code code_ = Code::kOk;
  std::string message_;
};

const char* StatusCodeName(Status::Code code);

// Holds either a value or a non-ok Status.
template <typename T>
class StatusOr {
 public:
  StatusOr(const Status& status) : status_(status) {  // NOLINT: implicit by design.
    VIDX_CHECK(!status.ok()) << "StatusOr constructed from an ok Status without a value";
  }
  StatusOr(T value) : value_(std::move(value)) {}  // NOLINT: implicit by design.

  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }
  const T& value() const& {
    VIDX_CHECK(ok()) << status_.ToString();
    return *value_;
  }
  T& value() & {
    VIDX_CHECK(ok()) << status_.ToString();
    return *value_;
  }
  T&& value() && {
    VIDX_CHECK(ok()) << status_.ToString();
    return std::move(*value_);
  }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  Status status_;
  std::optional<T> value_;
};

}  // namespace vidx

#define VIDX_CONCAT_INNER(a, b) a##b
#define VIDX_CONCAT(a, b) VIDX_CONCAT_INNER(a, b)

// Returns from the enclosing function if `expr` yields a non-ok Status.
#define VIDX_RETURN_IF_ERROR(expr)               \
  do {                                           \
    ::vidx::Status vidx_status_ = (expr);        \
    if (!vidx_status_.ok()) return vidx_status_; \
  } while (0)

// `VIDX_ASSIGN_OR_RETURN(auto x, F());` declares x from a StatusOr or returns its error.
#define VIDX_ASSIGN_OR_RETURN(lhs, expr) VIDX_ASSIGN_OR_RETURN_IMPL(VIDX_CONCAT(vidx_statusor_, __LINE__), lhs, expr)
#define VIDX_ASSIGN_OR_RETURN_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                               \
  if (!tmp.ok()) return tmp.status();              \
  lhs = std::move(tmp).value()
