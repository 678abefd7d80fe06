#include "observers/clock.hpp"

#include <algorithm>
#include <cmath>

#include "observers/checkpoint.hpp"

namespace mlsale {

OutputClock::OutputClock(Real t0, Real interval, Real t_end)
    : interval_(interval),
      step_(interval > 0 ? interval : t_end),
      next_(resume_output_clock(t0, step_, step_)) {}

Real progress_chunk(Real t_end, Real fixed_dt) {
  constexpr int chunks = 10;
  Real chunk = t_end / chunks;
  if (fixed_dt > 0) chunk = fixed_dt * std::max(1.0, std::round(chunk / fixed_dt));
  return chunk;
}

}  // namespace mlsale
