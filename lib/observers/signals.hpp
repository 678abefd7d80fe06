#pragma once
// SIGINT / SIGTERM during a run: the handler only records the signal (an async-signal-safe
// std::sig_atomic_t); the integrator finishes its current step and returns, and the run loop
// (flow_case.cpp) writes a checkpoint snapshot and throws Interrupted (exit code 6). A second
// signal of the same kind while the checkpoint is being written gets the default action.
#include <csignal>
#include <string>

#include "core/errors.hpp"

namespace mlsale {

constexpr int exit_interrupted = 6;

// Thrown after the checkpoint is on disk; run_driver maps it to exit code 6.
class Interrupted : public Error {
 public:
  using Error::Error;
  int exit_code() const override { return exit_interrupted; }
};

// Installs the handlers for its lifetime and restores the previous ones on destruction.
// SIGINT is left alone if it was ignored at startup (e.g. `cmd &` in a script without job
// control), as shells expect; SIGTERM is always handled.
class InterruptHandlers {
 public:
  InterruptHandlers();
  ~InterruptHandlers();
  InterruptHandlers(const InterruptHandlers&) = delete;
  InterruptHandlers& operator=(const InterruptHandlers&) = delete;

 private:
  struct Saved;
  Saved* saved_;
};

// The flag the handlers set: 0, or the number of the first signal received.
const volatile std::sig_atomic_t* interrupt_flag();
int interrupt_signal();
void clear_interrupt();
// "SIGINT", "SIGTERM", or "signal N".
std::string signal_name(int sig);

}  // namespace mlsale
