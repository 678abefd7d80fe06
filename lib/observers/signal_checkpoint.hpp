#pragma once
// Checkpoint on SIGINT/SIGTERM (docs/exit-codes.md): the handlers installed at start() only
// record the signal, the integrator finishes its step and returns, and at that stop this
// observer writes a snapshot with restart data (or reuses the one just written there) and
// throws Interrupted (exit code 6) with the command that continues the run. The handlers stay
// installed while the observer lives (to the end of the run, summary included).
#include <optional>
#include <string>

#include "observers/signals.hpp"
#include "observers/snapshots.hpp"

namespace mlsale {

template <int Dim>
class SignalCheckpoint : public Observer<Dim> {
 public:
  // `driver` names the executable in the message; snapshots writes the checkpoint.
  SignalCheckpoint(std::string driver, Snapshots<Dim>& snapshots)
      : driver_(std::move(driver)), snapshots_(snapshots) {}
  void start(const RunView<Dim>&) override { handlers_.emplace(); }
  void observe(const RunView<Dim>& v) override;

 private:
  std::string driver_;
  Snapshots<Dim>& snapshots_;
  std::optional<InterruptHandlers> handlers_;
};

}  // namespace mlsale
