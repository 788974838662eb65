#pragma once
// Errors of the whole project.
//  - stray::InputError: anything the user can cause (a file, an option, a scenario key). The
//    message names the file/line/key/flag and the reason; `main` catches it once and exits 2.
//  - STRAY_CHECK(cond): an internal invariant; aborts with the source location when it fails.
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace stray {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throw an InputError with a fmt-formatted message.
template <typename... Args>
[[noreturn]] void throw_input_error(fmt::format_string<Args...> format, Args&&... args) {
  throw InputError(fmt::format(format, std::forward<Args>(args)...));
}

[[noreturn]] inline void check_failed(const char* expr, const char* file, int line) {
  std::fprintf(stderr, "stray: internal error: CHECK(%s) failed at %s:%d\n", expr, file, line);
  std::abort();
}

}  // namespace stray

#define STRAY_CHECK(cond) \
  ((cond) ? static_cast<void>(0) : ::stray::check_failed(#cond, __FILE__, __LINE__))
