// Ctrl-C and SIGTERM during a session: the handler only sets a flag, the loops stop at the next
// tick, and the session then closes its recording, prints its summary and writes its report as it
// would at the end, before exiting with 128 + the signal (130 for Ctrl-C).
#pragma once

namespace hysim::engine {

//! While alive, SIGINT and SIGTERM request a stop instead of killing the process; the previous
//! handlers come back when it is destroyed.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;
};

//! A stop was requested (lock-free; safe to poll from any thread, every tick).
bool interrupted();
//! The signal that requested it (0 if none): the exit code is 128 + this.
int interrupt_signal();

}  // namespace hysim::engine
