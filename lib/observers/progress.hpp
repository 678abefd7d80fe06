#pragma once
// Progress line on stderr every output.progress_seconds of wall time (0: none), checked at the
// progress stops: soft stops every t_end / 10 after the last stop (progress_chunk, clock.hpp).
// The stops are taken whether or not a line is printed, so printing does not change the steps.
// The line: simulated time, percent of t_end, accepted steps and steps per wall second, dt,
// wall time, and an estimate of the wall time left at the rate of simulated time so far (for
// steady-state runs the time limit t_end bounds it, and the residual is shown beside it).
#include <string>

#include "core/timer.hpp"
#include "observers/steady_state.hpp"

namespace mlsale {

// Where a run stands, as the progress line reports it.
struct ProgressSample {
  Real t0 = 0, t = 0, t_end = 0;  // simulated time when the run (or its restart) began, now, end
  long steps0 = 0, steps = 0;     // accepted steps then and now
  Real dt = 0;                    // last step
  double wall = 0;                // wall seconds since the run began
};
// (steps - steps0) / wall; 0 before any wall time has passed.
double progress_steps_per_second(const ProgressSample& s);
// wall (t_end - t) / (t - t0): the time left if simulated time keeps its average rate; negative
// when there is no rate yet (t == t0).
double progress_seconds_left(const ProgressSample& s);
// "<driver>: t = 0.25 / 1 ( 25%), steps 40 (4 /s), dt 6.250e-03, wall 10.0 s, 30 s left".
std::string progress_line(const std::string& driver, const ProgressSample& s);

template <int Dim>
class Progress : public Observer<Dim> {
 public:
  // steady (may be null): its last residual joins the line.
  Progress(std::string driver, Real seconds, Real fixed_dt, const SteadyState<Dim>* steady)
      : driver_(std::move(driver)), seconds_(seconds), fixed_dt_(fixed_dt), steady_(steady) {}
  Real next_time() const override { return last_t_ + chunk_; }
  void start(const RunView<Dim>& v) override;
  void observe(const RunView<Dim>& v) override;

 private:
  std::string driver_;
  Real seconds_, fixed_dt_;
  const SteadyState<Dim>* steady_;
  Real chunk_ = 0, last_t_ = 0, t0_ = 0;
  long steps0_ = 0;
  Timer wall_;
  double last_line_ = 0;
};

}  // namespace mlsale
