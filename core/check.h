// VIDX_CHECK: a violated precondition is a bug. It throws vidx::CheckError
// with the file, line and a streamed message; library code never aborts.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace vidx {

class CheckError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace internal {

// Collects the streamed message and throws when destroyed.
class CheckFailure {
 public:
  CheckFailure(const char* file, int line, const char* condition) {
    stream_ << file << ":" << line << ": check failed: " << condition << " ";
  }
  [[noreturn]] ~CheckFailure() noexcept(false) { throw CheckError(stream_.str()); }
  std::ostream& stream() { return stream_; }

 private:
  std::ostringstream stream_;
};

}  // namespace internal
}  // namespace vidx

#define VIDX_CHECK(condition) \
  if (condition) {            \
  } else                      \
    ::vidx::internal::CheckFailure(__FILE__, __LINE__, #condition).stream()
