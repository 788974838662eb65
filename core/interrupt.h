#pragma once
// Cooperative interruption (Ctrl-C, SIGTERM). main's signal handlers call request_stop(); long
// loops call throw_if_stopped() at the start of every block of work (well under a second apart),
// which throws stray::Interrupted; main catches it, the atomic writers and `stray run` remove their
// temporaries on the way out, and the process exits 128 + signal (130 for SIGINT, 143 for SIGTERM).
// Throwing from inside a tbb::parallel_for body cancels the group and rethrows in the caller.
#include <stdexcept>

namespace stray {

// Not an InputError: the input was fine, the user stopped the run.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

// Async-signal-safe (lock-free atomics only). `signal_number` is remembered for the exit status.
void request_stop(int signal_number) noexcept;
void request_stop() noexcept;  // as SIGINT
bool stop_requested() noexcept;
int stop_signal() noexcept;  // the signal of the first request, 0 when none
void throw_if_stopped();
// Forget a request (tests only).
void clear_stop_request() noexcept;

}  // namespace stray
