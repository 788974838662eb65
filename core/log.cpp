#include "core/log.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

namespace stray {
namespace {
std::atomic<int> g_level{static_cast<int>(LogLevel::info)};
std::mutex g_mutex;
double now_s() {
  using clock = std::chrono::steady_clock;
  static const auto start = clock::now();
  return std::chrono::duration<double>(clock::now() - start).count();
}
}  // namespace

void set_log_level(LogLevel level) { g_level = static_cast<int>(level); }
LogLevel log_level() { return static_cast<LogLevel>(g_level.load()); }
bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

void log_line(LogLevel level, std::string_view message) {
  static constexpr const char* kNames[] = {"debug", "info", "warning", "error"};
  std::lock_guard lock(g_mutex);
  if (level == LogLevel::info)
    fmt::print(stderr, "stray: {}\n", message);
  else
    fmt::print(stderr, "stray: {}: {}\n", kNames[static_cast<int>(level)], message);
}

Progress::Progress(std::string_view label, double total)
    : label_(label), total_(total), enabled_(stderr_is_terminal() && log_level() <= LogLevel::info) {}

Progress::~Progress() { finish(); }

void Progress::update(double done) {
  if (!enabled_ || finished_) return;
  std::lock_guard lock(g_mutex);
  const double t = now_s();
  if (t - last_time_s_ < 0.1) return;
  last_time_s_ = t;
  const double pct = total_ > 0 ? 100.0 * done / total_ : 0.0;
  fmt::print(stderr, "\r{}: {:5.1f} %", label_, pct);
  std::fflush(stderr);
}

void Progress::finish() {
  if (!enabled_ || finished_) return;
  finished_ = true;
  std::lock_guard lock(g_mutex);
  fmt::print(stderr, "\r{}: done   \n", label_);
}

}  // namespace stray
