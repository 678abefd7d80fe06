#pragma once
// The clocks of the observers: when each wants the integrator to stop and whether a stop is
// one of its times. Relative slack 1e-12: a stop the integrator landed on up to rounding counts
// as the time it was asked for. Each clock's arithmetic (accumulating the interval, or counting
// from the actual stop) is part of the step sequence a run takes: changing it moves stops and
// changes the results' bits.
#include <limits>

#include "core/types.hpp"

namespace mlsale {

// Output times: first, first + step, ... (accumulated), hard stops. interval <= 0 means no
// output times but t_end, whose step then is t_end (so a restart past t_end sees none left).
// After a restart at t0 the clock resumes on the sequence an uninterrupted run has reached.
class OutputClock {
 public:
  OutputClock(Real t0, Real interval, Real t_end);
  Real next() const { return next_; }
  // Whether t is an output time (never with interval <= 0).
  bool at_output(Real t) const { return interval_ > 0 && reached(t); }
  // Moves past t once t reached the current output time.
  void advance(Real t) {
    if (reached(t)) next_ += step_;
  }

 private:
  bool reached(Real t) const { return t >= next_ * (1 - 1e-12); }
  Real interval_, step_, next_;
};

// Checks every `interval` counted from the stop that made the last one (soft: the first step
// end past t_last + interval), as the steady-state criterion takes them.
class CheckClock {
 public:
  CheckClock(Real t0, Real interval) : interval_(interval), next_(t0 + interval) {}
  Real next() const { return next_; }
  bool due(Real t) const { return t >= next_ * (1 - 1e-12); }
  void fired(Real t) { next_ = t + interval_; }

 private:
  Real interval_, next_;
};

// Samples at t0, every `interval` on the grid t0 + k interval (soft; a stop past several grid
// times takes one sample), at t_end, and at the end of a run that stopped early; never twice at
// one time. interval <= 0: at t0 and at the end only.
class SampleClock {
 public:
  SampleClock(Real t0, Real interval)
      : interval_(interval),
        next_(interval > 0 ? t0 + interval : std::numeric_limits<Real>::infinity()),
        last_(t0) {}
  Real next() const { return next_; }
  bool due(Real t, Real t_end) const {
    return t > last_ && (t >= next_ * (1 - 1e-12) || t >= t_end);
  }
  bool due_at_end(Real t) const { return t > last_; }
  void fired(Real t) {
    last_ = t;
    while (next_ <= t * (1 + 1e-12)) next_ += interval_;
  }

 private:
  Real interval_, next_, last_;
};

// Progress stops: a stop every t_end / 10 counted from the last stop (soft), so long runs report
// on stderr. Few of them: each one ends a step on it, which would cap adaptive implicit steps.
// With fixed steps the chunk is a whole multiple of fixed_dt, so it never shortens a step.
Real progress_chunk(Real t_end, Real fixed_dt);

}  // namespace mlsale
