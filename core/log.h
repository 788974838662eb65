#pragma once
// Logging to stderr with levels; `--quiet` keeps only warnings and errors. stdout is reserved for
// results (the one JSON object of `--json`, or tables).
#include <cstdio>
#include <string_view>

#include <fmt/format.h>

namespace stray {

enum class LogLevel { debug = 0, info = 1, warn = 2, error = 3 };

void set_log_level(LogLevel level);
LogLevel log_level();
bool stderr_is_terminal();
void log_line(LogLevel level, std::string_view message);

template <typename... Args>
void log_info(fmt::format_string<Args...> f, Args&&... args) {
  if (log_level() <= LogLevel::info) log_line(LogLevel::info, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void log_warn(fmt::format_string<Args...> f, Args&&... args) {
  if (log_level() <= LogLevel::warn) log_line(LogLevel::warn, fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void log_debug(fmt::format_string<Args...> f, Args&&... args) {
  if (log_level() <= LogLevel::debug) log_line(LogLevel::debug, fmt::format(f, std::forward<Args>(args)...));
}

// A progress line on stderr, redrawn in place, shown only when stderr is a terminal and the log
// level is info or lower. Thread-safe; `update` is cheap and rate-limited to ~10 Hz.
class Progress {
 public:
  Progress(std::string_view label, double total);
  ~Progress();
  void update(double done);
  void finish();

 private:
  std::string label_;
  double total_;
  bool enabled_;
  bool finished_ = false;
  double last_time_s_ = -1.0;
};

}  // namespace stray
