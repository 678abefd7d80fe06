#pragma once
// Progress line on stderr every output.progress_seconds of wall time (0: none), checked at the
// progress stops: soft stops every t_end / 10 after the last stop (progress_chunk, clock.hpp).
// The stops are taken whether or not a line is printed, so printing does not change the steps.
#include <string>

#include "core/timer.hpp"
#include "observers/steady_state.hpp"

namespace mlsale {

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
  Real chunk_ = 0, last_t_ = 0;
  Timer wall_;
  double last_line_ = 0;
};

}  // namespace mlsale
