#include "core/interrupt.h"

#include <atomic>
#include <csignal>

namespace stray {
namespace {
std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "request_stop must be async-signal-safe");
}  // namespace

void request_stop(int signal_number) noexcept {
  int none = 0;
  g_signal.compare_exchange_strong(none, signal_number > 0 ? signal_number : SIGINT);
}
void request_stop() noexcept { request_stop(SIGINT); }
bool stop_requested() noexcept { return g_signal.load(std::memory_order_relaxed) != 0; }
int stop_signal() noexcept { return g_signal.load(); }
void throw_if_stopped() {
  if (stop_requested()) throw Interrupted();
}
void clear_stop_request() noexcept { g_signal.store(0); }

}  // namespace stray
