// The progress line (observers/progress.hpp, issue 22 item 4): simulated time, percent of t_end,
// steps per wall second, and the wall time left at the average rate of simulated time so far.
#include <catch2/catch.hpp>

#include <string>

#include "observers/progress.hpp"

using namespace mlsale;

namespace {

// A run restarted at t = 0.5 after 10 steps, now at t = 1 after 50, 8 wall seconds later.
ProgressSample sample() {
  ProgressSample s;
  s.t0 = 0.5;
  s.t = 1.0;
  s.t_end = 3.0;
  s.steps0 = 10;
  s.steps = 50;
  s.dt = 0.0125;
  s.wall = 8.0;
  return s;
}

bool contains(const std::string& line, const std::string& part) {
  return line.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("progress: steps per second count the steps of this run only", "[observers]") {
  CHECK(progress_steps_per_second(sample()) == 40.0 / 8.0);
  ProgressSample s = sample();
  s.wall = 0;
  CHECK(progress_steps_per_second(s) == 0.0);
}

TEST_CASE("progress: time left at the average rate of simulated time", "[observers]") {
  // 0.5 of simulated time in 8 s; 2 more to go: 32 s.
  CHECK(progress_seconds_left(sample()) == Approx(32.0).epsilon(1e-14));
  ProgressSample s = sample();
  s.t = s.t0;  // no rate yet
  CHECK(progress_seconds_left(s) < 0);
  s = sample();
  s.t = s.t_end;
  CHECK(progress_seconds_left(s) == 0.0);
}

TEST_CASE("progress: the line shows time, percent, rate and estimate", "[observers]") {
  const std::string line = progress_line("drv", sample());
  CAPTURE(line);
  CHECK(contains(line, "drv: t = 1 / 3 ( 33%)"));
  CHECK(contains(line, "steps 50 (5 /s)"));
  CHECK(contains(line, "dt 1.250e-02"));
  CHECK(contains(line, "wall 8.0 s"));
  CHECK(contains(line, ", 32 s left"));
  ProgressSample s = sample();
  s.wall = 1;  // 4 s left
  CHECK(contains(progress_line("drv", s), ", 4.0 s left"));
  s.wall = 300;  // 1200 s left
  CHECK(contains(progress_line("drv", s), ", 20.0 min left"));
  s.wall = 3 * 3600;  // 12 h left
  CHECK(contains(progress_line("drv", s), ", 12.0 h left"));
  s.t = s.t0;
  CHECK_FALSE(contains(progress_line("drv", s), "left"));
}
