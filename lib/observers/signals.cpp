#include "observers/signals.hpp"

#include <signal.h>

namespace mlsale {

namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_interrupt(int sig) {
  if (g_signal == 0) g_signal = sig;
  // Only async-signal-safe calls here: a second signal gets the default action (terminate);
  // completed snapshots survive that (docs/output.md).
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  sigaction(sig, &dfl, nullptr);
}

}  // namespace

struct InterruptHandlers::Saved {
  struct sigaction old_int {
  }, old_term{};
  bool have_int = false, have_term = false;
};

InterruptHandlers::InterruptHandlers() : saved_(new Saved) {
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // HDF5 and stdio calls resume instead of failing with EINTR
  struct sigaction cur {};
  if (sigaction(SIGINT, nullptr, &cur) == 0 && cur.sa_handler != SIG_IGN)
    saved_->have_int = sigaction(SIGINT, &sa, &saved_->old_int) == 0;
  saved_->have_term = sigaction(SIGTERM, &sa, &saved_->old_term) == 0;
}

InterruptHandlers::~InterruptHandlers() {
  if (saved_->have_int) sigaction(SIGINT, &saved_->old_int, nullptr);
  if (saved_->have_term) sigaction(SIGTERM, &saved_->old_term, nullptr);
  delete saved_;
}

const volatile std::sig_atomic_t* interrupt_flag() { return &g_signal; }
int interrupt_signal() { return static_cast<int>(g_signal); }
void clear_interrupt() { g_signal = 0; }

std::string signal_name(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "signal " + std::to_string(sig);
  }
}

}  // namespace mlsale
