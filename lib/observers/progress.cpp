#include "observers/progress.hpp"

#include <cstdio>

namespace mlsale {

double progress_steps_per_second(const ProgressSample& s) {
  return s.wall > 0 ? static_cast<double>(s.steps - s.steps0) / s.wall : 0.0;
}

double progress_seconds_left(const ProgressSample& s) {
  if (!(s.t > s.t0)) return -1;
  return s.wall * static_cast<double>((s.t_end - s.t) / (s.t - s.t0));
}

namespace {

// 4.2 s, 42 s, 12.5 min, 3.2 h: the estimate is rough, so two or three figures.
std::string duration_text(double seconds) {
  char buf[32];
  if (seconds < 10)
    std::snprintf(buf, sizeof buf, "%.1f s", seconds);
  else if (seconds < 120)
    std::snprintf(buf, sizeof buf, "%.0f s", seconds);
  else if (seconds < 7200)
    std::snprintf(buf, sizeof buf, "%.1f min", seconds / 60);
  else
    std::snprintf(buf, sizeof buf, "%.1f h", seconds / 3600);
  return buf;
}

}  // namespace

std::string progress_line(const std::string& driver, const ProgressSample& s) {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%s: t = %.6g / %.6g (%3.0f%%), steps %ld (%.3g /s), dt %.3e, wall %.1f s",
                driver.c_str(), s.t, s.t_end, 100 * s.t / s.t_end, s.steps,
                progress_steps_per_second(s), s.dt, s.wall);
  std::string line = buf;
  const double left = progress_seconds_left(s);
  if (left >= 0) line += ", " + duration_text(left) + " left";
  return line;
}

template <int Dim>
void Progress<Dim>::start(const RunView<Dim>& v) {
  chunk_ = progress_chunk(v.t_end, fixed_dt_);
  last_t_ = t0_ = v.t;
  steps0_ = v.stats().steps;
  wall_.reset();
  last_line_ = 0;
}

template <int Dim>
void Progress<Dim>::observe(const RunView<Dim>& v) {
  last_t_ = v.t;
  if (!(seconds_ > 0) || wall_.seconds() - last_line_ <= seconds_) return;
  last_line_ = wall_.seconds();
  const auto st = v.stats();
  ProgressSample s;
  s.t0 = t0_;
  s.t = v.t;
  s.t_end = v.t_end;
  s.steps0 = steps0_;
  s.steps = st.steps;
  s.dt = st.last_dt;
  s.wall = last_line_;
  std::fprintf(stderr, "%s", progress_line(driver_, s).c_str());
  if (steady_ && steady_->checked())
    std::fprintf(stderr, ", steady residual %.3e (stop below %.3e)", steady_->last_residual(),
                 steady_->tolerance());
  std::fprintf(stderr, "\n");
}

template class Progress<2>;
template class Progress<3>;

}  // namespace mlsale
