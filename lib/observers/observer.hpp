#pragma once
// Observers (design §2 and §9): what a run does at its output times, besides integrating. The run
// loop (driver/flow_case.cpp) asks every observer for the next time it wants, stops the
// integrator at the earliest of them, and then calls every observer with the state there:
//   target = min(t_end, next_time() of all observers)   the integrator's stop
//   hard   = min(t_end, next_time() of the hard ones)   a time it must land on exactly
// A hard stop (an output time) ends a step exactly on it; a soft one takes the first step end
// past it, so it never shortens a step (which would refactor IMEX Jacobians and change the step
// sequence). observe() is called at every stop, not only at the observer's own times (a stop
// asked for by another observer may be past its time too); each observer keeps its own clock
// (clock.hpp) and decides whether the stop is one of its times.
#include <algorithm>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "io/json.hpp"
#include "observers/clock.hpp"
#include "semidiscrete/operator.hpp"
#include "time/integrator.hpp"

namespace mlsale {

class SnapshotWriter;

// The run at one integrator stop: the time, the ODE state and, computed on first use, the
// particles it describes. Valid only during the call it is passed to.
template <int Dim>
class RunView {
 public:
  RunView(Real t, Real t_end, const SemiDiscreteOperator<Dim>& op, const Integrator& integ,
          long steps_before)
      : t(t), t_end(t_end), op_(&op), integ_(&integ), steps_before_(steps_before) {}
  // An MPI run (lib/parallel): the integrator's state is this rank's part only; `global` is the
  // whole state (gathered, in the serial order), which state() and particles() then return.
  RunView(Real t, Real t_end, const SemiDiscreteOperator<Dim>& op, const Integrator& integ,
          long steps_before, const std::vector<Real>& global)
      : t(t),
        t_end(t_end),
        op_(&op),
        integ_(&integ),
        steps_before_(steps_before),
        global_(&global) {}
  // Particles only, without an operator or integrator (unit tests of observers).
  RunView(Real t, Real t_end, ParticleSet<Dim> particles)
      : t(t), t_end(t_end), particles_(std::move(particles)) {}

  Real t, t_end;
  const ParticleSet<Dim>& particles() const {
    if (!particles_) particles_ = op_->particles_of(state().data());
    return *particles_;
  }
  bool has_integrator() const { return integ_ != nullptr; }
  const SemiDiscreteOperator<Dim>& op() const { return *op_; }
  const std::vector<Real>& state() const { return global_ ? *global_ : integ_->state(); }
  IntegratorStats stats() const { return integ_ ? integ_->stats() : IntegratorStats{}; }
  // method = steady: where the solve stands (nullptr otherwise).
  const SteadyReport* steady_report() const { return integ_ ? integ_->steady_report() : nullptr; }
  long steps_before() const { return steps_before_; }  // accepted before a restart
  long steps() const { return steps_before_ + stats().steps; }

 private:
  const SemiDiscreteOperator<Dim>* op_ = nullptr;
  const Integrator* integ_ = nullptr;
  long steps_before_ = 0;
  const std::vector<Real>* global_ = nullptr;
  mutable std::optional<ParticleSet<Dim>> particles_;
};

// Where observers put their results after the run: the human-readable report, the summary
// (JSON line, --summary-json), the --ladder metrics, and the HDF5 file (null without --out).
struct RunOutputs {
  std::ostream& report;
  JsonValue& summary;
  std::vector<std::pair<std::string, double>>& metrics;
  SnapshotWriter* writer = nullptr;
};

template <int Dim>
class Observer {
 public:
  static constexpr Real never = std::numeric_limits<Real>::infinity();
  virtual ~Observer() = default;
  // The next time this observer wants the integrator to stop at (never: no wish).
  virtual Real next_time() const { return never; }
  // Whether next_time() must be landed on exactly (an output time) or is a soft stop.
  virtual bool hard_stop() const { return false; }
  // At the initial (or restart) time, before the first step.
  virtual void start(const RunView<Dim>&) {}
  // After every integrator stop.
  virtual void observe(const RunView<Dim>& v) = 0;
  // Whether the run should end at this stop (a steady state was reached).
  virtual bool stop_run() const { return false; }
  // Once at the end of the integration, with the final state, before the run summary.
  virtual void finish(const RunView<Dim>&) {}
  // After the run summary, with the final state: series, summary keys and report lines.
  virtual void write_results(const RunView<Dim>& /*end*/, RunOutputs& /*out*/) {}
};

// The next integrator stop: the earliest time any observer wants (target, taken as the first
// step end past it unless it is also hard) and the earliest hard one, neither past t_end.
struct Stop {
  Real target, hard;
};
template <int Dim>
Stop next_stop(const std::vector<Observer<Dim>*>& observers, Real t_end) {
  Stop s{t_end, t_end};
  for (const Observer<Dim>* o : observers) {
    const Real next = o->next_time();
    s.target = std::min(s.target, next);
    if (o->hard_stop()) s.hard = std::min(s.hard, next);
  }
  return s;
}

// Observers that sample the run on a SampleClock (clock.hpp): at the start, every `interval`,
// at t_end and at the final state of a run that stopped early. Force histories, probes.
template <int Dim>
class SampledObserver : public Observer<Dim> {
 public:
  explicit SampledObserver(Real interval) : interval_(interval) {}
  Real next_time() const override { return clock_.next(); }
  void start(const RunView<Dim>& v) override {
    clock_ = SampleClock(v.t, interval_);
    sample(v);
  }
  void observe(const RunView<Dim>& v) override {
    if (!clock_.due(v.t, v.t_end)) return;
    sample(v);
    clock_.fired(v.t);
  }
  void finish(const RunView<Dim>& v) override {
    if (clock_.due_at_end(v.t)) sample(v);
  }

 protected:
  virtual void sample(const RunView<Dim>& v) = 0;

 private:
  Real interval_;
  SampleClock clock_{0, 0};
};

}  // namespace mlsale
