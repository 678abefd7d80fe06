// The observers' clocks (observers/clock.hpp) and the stops they ask for (next_stop): output
// times hard, checks and progress soft, resumption after a restart on the uninterrupted run's
// sequence, progress stops that are whole multiples of a fixed step; and a simulated run whose
// stops are compared with the formula the run loop has always used.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include "observers/clock.hpp"
#include "observers/observer.hpp"
#include "observers/progress.hpp"
#include "observers/snapshots.hpp"
#include "observers/steady_state.hpp"

using namespace mlsale;

namespace {

constexpr Real inf = std::numeric_limits<Real>::infinity();

// Two particles of unit volume at rest or moving with velocity (u, 0).
ParticleSet<2> flow(Real u) {
  ParticleSet<2> p(2);
  for (Index i = 0; i < 2; ++i) {
    p.x.col(i) = Vec<2>(0.25 + 0.5 * static_cast<Real>(i), 0.5);
    p.volume[i] = 1;
    p.h[i] = 1;
    p.U.col(i) << 1.0, u, 0.0, 2.5;
  }
  return p;
}

struct Counter : SampledObserver<2> {
  using SampledObserver<2>::SampledObserver;
  std::vector<Real> times;
  void sample(const RunView<2>& v) override { times.push_back(v.t); }
};

// An integrator with a fixed step dt from 0: a soft stop is the first step end at or past the
// target, a hard one ends a (shortened) step on it.
Real advance(Real t, Real dt, Stop s) {
  const Real soft = t + std::ceil((s.target - t) / dt - 1e-9) * dt;
  return std::min(s.hard, std::max(soft, t + dt * 1e-6));
}

// The next output time after t0 as an uninterrupted run accumulates it.
Real resume_output_clock_reference(Real t0, Real interval) {
  Real next = interval;
  while (t0 >= next * (1 - 1e-12)) next += interval;
  return next;
}

}  // namespace

TEST_CASE("output clock: accumulated hard times, none without an interval", "[observers]") {
  OutputClock c(0, 0.1, 1);
  CHECK(c.next() == 0.1);
  CHECK_FALSE(c.at_output(0.05));
  c.advance(0.05);
  CHECK(c.next() == 0.1);
  CHECK(c.at_output(0.1 * (1 - 1e-13)));  // landed on it up to rounding
  c.advance(0.1 * (1 - 1e-13));
  CHECK(c.next() == 0.1 + 0.1);
  c.advance(0.2);
  CHECK(c.next() == 0.1 + 0.1 + 0.1);  // accumulated

  OutputClock none(0, 0, 2);  // interval 0: t_end is the only stop, and not an output time
  CHECK(none.next() == 2);
  CHECK_FALSE(none.at_output(2));
  none.advance(2);
  CHECK(none.next() == 4);
}

TEST_CASE("output clock resumes after a restart on the uninterrupted sequence", "[observers]") {
  OutputClock run(0, 0.1, 1);
  for (Real t : {0.1, 0.2, 0.30000000000000004, 0.4}) run.advance(t);
  // A restart from the snapshot at the fourth output time continues with the fifth.
  const OutputClock resumed(0.1 + 0.1 + 0.1 + 0.1, 0.1, 1);
  CHECK(resumed.next() == run.next());
  // A checkpoint between output times (a signal) resumes on the next one.
  const OutputClock between(0.43, 0.1, 1);
  CHECK(between.next() == run.next());
  // Past t_end with no interval: nothing left.
  CHECK(OutputClock(2, 0, 2).next() == 4);
}

TEST_CASE("check clock counts from the stop that made the last check", "[observers]") {
  CheckClock c(1, 0.5);
  CHECK(c.next() == 1.5);
  CHECK_FALSE(c.due(1.4));
  CHECK(c.due(1.5 * (1 - 1e-13)));
  c.fired(1.62);  // soft: the step ended past 1.5
  CHECK(c.next() == 1.62 + 0.5);
}

TEST_CASE("sample clock: grid times, t_end, never twice", "[observers]") {
  SampleClock c(0, 0.1);
  CHECK(c.next() == 0.1);
  CHECK_FALSE(c.due(0.05, 1));
  CHECK(c.due(0.1, 1));
  c.fired(0.33);  // a stop past several grid times takes one sample, the grid stays
  CHECK(c.next() == Approx(0.4).epsilon(1e-15));
  CHECK_FALSE(c.due(0.35, 1));
  CHECK(c.due(0.35, 0.35));  // t_end
  c.fired(0.35);
  CHECK_FALSE(c.due(0.35, 0.35));  // never twice at one time
  CHECK_FALSE(c.due_at_end(0.35));
  CHECK(c.due_at_end(0.36));

  const SampleClock start_and_end(2, 0);
  CHECK(start_and_end.next() == inf);
  CHECK(start_and_end.due(3, 3));
  CHECK_FALSE(start_and_end.due(2.5, 3));
}

TEST_CASE("progress stops are whole multiples of a fixed step", "[observers]") {
  CHECK(progress_chunk(1, 0) == 1.0 / 10);
  CHECK(progress_chunk(1, 0.03) == 0.03 * 3);  // round(3.33) steps
  CHECK(progress_chunk(1, 0.5) == 0.5);        // at least one step
  CHECK(progress_chunk(2, 0.07) == 0.07 * 3);  // round(2.86)
  const Real fixed = 0.013;
  const Real chunk = progress_chunk(5, fixed);
  CHECK(std::abs(chunk / fixed - std::round(chunk / fixed)) < 1e-12);
}

TEST_CASE("next_stop: earliest wish, earliest hard one, never past t_end", "[observers]") {
  Snapshots<2> out(nullptr, IdealGas(1.4), 0.25, {});  // hard, every 0.25
  SteadyState<2> steady(1e-3, 0.1);                    // soft, every 0.1 from the last check
  Progress<2> progress("test", 0, 0, &steady);         // soft, t_end / 10 after the last stop
  std::vector<Observer<2>*> obs{&steady, &out, &progress};
  const RunView<2> v0(0, 3, flow(1));
  for (auto* o : obs) o->start(v0);
  CHECK(out.hard_stop());
  CHECK_FALSE(steady.hard_stop());
  CHECK_FALSE(progress.hard_stop());
  Stop s = next_stop(obs, 3);
  CHECK(s.target == 0.1);  // the steady check
  CHECK(s.hard == 0.25);   // the output time
  // After a stop at 0.12 (a soft stop is a step end past its time):
  const RunView<2> v1(0.12, 3, flow(1));
  for (auto* o : obs) o->observe(v1);
  CHECK(steady.checked());
  s = next_stop(obs, 3);
  CHECK(s.target == 0.12 + 0.1);
  CHECK(s.hard == 0.25);
  CHECK(next_stop(obs, 0.2).target == 0.2);  // t_end caps both
  CHECK(next_stop(obs, 0.2).hard == 0.2);
  CHECK(next_stop(std::vector<Observer<2>*>{}, 5.0).target == 5.0);
}

TEST_CASE("steady state: stops the run when the velocity change falls below tolerance",
          "[observers]") {
  SteadyState<2> steady(1e-3, 0.5);
  steady.start(RunView<2>(0, 10, flow(1)));
  steady.observe(RunView<2>(0.3, 10, flow(1.5)));  // before its time: no check
  CHECK_FALSE(steady.checked());
  steady.observe(RunView<2>(0.5, 10, flow(1.5)));
  CHECK(steady.checked());
  // ||u - u_prev|| / (dt ||u||) = 0.5 / (0.5 * 1.5)
  CHECK(steady.last_residual() == Approx(0.5 / (0.5 * 1.5)));
  CHECK_FALSE(steady.stop_run());
  steady.observe(RunView<2>(1.0, 10, flow(1.5)));
  CHECK(steady.last_residual() == 0);
  CHECK(steady.stop_run());
}

TEST_CASE("simulated run: the observers' stops are the run loop's formula", "[observers]") {
  // Reference: the loop as it has always been written (flow_case.cpp before the observers):
  // target = min(t_end, next_output, t + chunk, next_steady, next_observe), hard = min(t_end,
  // next_output), with its clocks inline.
  const Real t_end = 2.0, interval = 0.3, steady_dt = 0.17, observe_dt = 0.05, dt = 0.0123;
  for (const Real t0 : {0.0, 0.9}) {  // from the start, and resumed after a restart at 0.9
    std::vector<Real> expected;
    {
      Real t = t0, next_output = resume_output_clock_reference(t0, interval);
      Real next_steady = t0 + steady_dt, next_observe = t0 + observe_dt, last_observed = t0;
      const Real chunk = t_end / 10;
      while (t < t_end) {
        const Stop s{std::min({t_end, next_output, t + chunk, next_steady, next_observe}),
                     std::min(t_end, next_output)};
        t = advance(t, dt, s);
        expected.push_back(t);
        if (t > last_observed && (t >= next_observe * (1 - 1e-12) || t >= t_end)) {
          last_observed = t;
          while (next_observe <= t * (1 + 1e-12)) next_observe += observe_dt;
        }
        if (t >= next_steady * (1 - 1e-12)) next_steady = t + steady_dt;
        if (t >= next_output * (1 - 1e-12)) next_output += interval;
      }
    }
    SteadyState<2> steady(1e-30, steady_dt);  // never steady
    Counter samples(observe_dt);
    Snapshots<2> out(nullptr, IdealGas(1.4), interval, {});
    Progress<2> progress("test", 0, 0, &steady);
    std::vector<Observer<2>*> obs{&steady, &samples, &out, &progress};
    std::vector<Real> got;
    Real t = t0;
    for (auto* o : obs) o->start(RunView<2>(t, t_end, flow(1)));
    while (t < t_end) {
      t = advance(t, dt, next_stop(obs, t_end));
      got.push_back(t);
      const RunView<2> v(t, t_end, flow(1 + t));
      for (auto* o : obs) o->observe(v);
    }
    REQUIRE(got.size() == expected.size());
    for (std::size_t k = 0; k < got.size(); ++k) CHECK(got[k] == expected[k]);
    // The sampler took t0, one sample per grid time reached, and t_end.
    CHECK(samples.times.front() == t0);
    CHECK(samples.times.back() == t_end);
    CHECK(std::adjacent_find(samples.times.begin(), samples.times.end()) == samples.times.end());
  }
}
