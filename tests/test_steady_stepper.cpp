// The steady-state stepper (method = steady, lib/time/steady_stepper.cpp) on small systems with
// known steady states: convergence to the tolerance, the CFL law, the projection of updates,
// rejected iterations, failure and stall reports, configuration errors.
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>

#include "core/errors.hpp"
#include "time/integrator.hpp"

using namespace mlsale;

namespace {

// R(y) = b - A y - c y^3 with A = tridiag(-1, 2 + d, -1) on m points, two interleaved
// components per point (residual_components() = 2), the second with its own b. P = -A only
// (the cubic term is left to GMRES's difference quotients), local steps 1 / diag(A).
// With d = 0 and c = 0 and periodic ends, A is singular and sum(y) is what project_update holds.
class CubicChain : public OdeSystem {
 public:
  CubicChain(Index m, Real d, Real c, bool periodic) : m_(m), d_(d), c_(c), periodic_(periodic) {
    const Index n = size();
    pattern_ = csr_pattern(n, n, [&](Index r, std::vector<Index>& out) {
      const Index i = r / 2, v = r % 2;
      for (Index j : {i - 1, i, i + 1}) {
        Index jj = j;
        if (periodic_) jj = (j + m_) % m_;
        if (jj < 0 || jj >= m_) continue;
        out.push_back(2 * jj + v);
      }
    });
  }
  Index size() const override { return 2 * m_; }
  Real b(Index i, int v) const {
    if (periodic_) return (v ? 0.5 : 1.0) * std::sin(2 * M_PI * (i + 0.5) / m_);  // sum 0
    return v ? 2.0 : 1.0;
  }
  void rhs_explicit(Real, const Real* y, Real* r) override {
    ++rhs_calls;
    for (Index i = 0; i < m_; ++i)
      for (int v = 0; v < 2; ++v) {
        const Real yi = y[2 * i + v];
        Real s = (2 + d_) * yi;
        for (Index j : {i - 1, i + 1}) {
          Index jj = periodic_ ? (j + m_) % m_ : j;
          if (jj >= 0 && jj < m_) s -= y[2 * jj + v];
        }
        r[2 * i + v] = b(i, v) - s - c_ * yi * yi * yi;
      }
  }
  bool has_steady_jacobian() const override { return true; }
  const CsrMatrix& steady_jacobian_pattern() const override { return pattern_; }
  void steady_jacobian(const Real*, CsrMatrix& J) override {
    J = pattern_;
    for (Index r = 0; r < J.rows; ++r)
      for (Index k = J.row_ptr[r]; k < J.row_ptr[r + 1]; ++k)
        J.val[k] = J.col[k] == r ? -(2 + d_) : 1.0;
  }
  void local_time_steps(const Real*, Real* dtau) const override {
    for (Index k = 0; k < size(); ++k) dtau[k] = 1 / (2 + d_);
  }
  void project_update(const Real*, Real* dy) const override {
    if (!periodic_) return;
    for (int v = 0; v < 2; ++v) {
      Real s = 0;
      for (Index i = 0; i < m_; ++i) s += dy[2 * i + v];
      for (Index i = 0; i < m_; ++i) dy[2 * i + v] -= s / m_;
    }
  }
  int residual_components() const override { return 2; }
  void check_state(Real, const Real* y) const override {
    if (reject_next > 0) {
      --reject_next;
      throw NumericalError("test: rejected state");
    }
    for (Index k = 0; k < size(); ++k)
      if (!std::isfinite(y[k])) throw NumericalError("test: non-finite state");
  }
  std::vector<Real> residual_of(const std::vector<Real>& y) {
    std::vector<Real> r(y.size());
    rhs_explicit(0, y.data(), r.data());
    return r;
  }

  mutable int reject_next = 0;
  long rhs_calls = 0;

 private:
  Index m_;
  Real d_, c_;
  bool periodic_;
  CsrMatrix pattern_;
};

// Undamped: these systems start at y = 0, where the damping's scales (the RMS of the unknowns)
// are zero; its own test starts elsewhere.
IntegratorSettings steady_settings() {
  IntegratorSettings s;
  s.method = IntegratorMethod::steady;
  s.steady.max_update = 0;
  return s;
}

// Runs to done() and returns the report.
SteadyReport solve(Integrator& integ) {
  while (!integ.steady_report()->done()) integ.advance_until(0, 0);
  return *integ.steady_report();
}

}  // namespace

TEST_CASE("steady stepper: converges a nonlinear system to the tolerance", "[steady]") {
  CubicChain sys(40, 0.1, 2.0, false);
  IntegratorSettings set = steady_settings();
  set.steady.residual_tolerance = 1e-10;
  Integrator integ(sys, 0.0, std::vector<Real>(80, 0.0), set);
  const SteadyReport rep = solve(integ);
  REQUIRE(rep.outcome == SteadyReport::Outcome::converged);
  CHECK(rep.residual <= 1e-10);
  CHECK(rep.iterations < 40);
  CHECK(integ.time() == 0.0);  // pseudo-time is not time
  // Each equation has its own history, relative to its own largest value; recomputed here.
  REQUIRE(rep.residuals.size() == 2);
  const std::vector<Real> r = sys.residual_of(integ.state());
  for (int v = 0; v < 2; ++v) {
    Real l2 = 0;
    for (std::size_t k = v; k < r.size(); k += 2) l2 += r[k] * r[k];
    CHECK(std::sqrt(l2) <= 1e-10 * rep.max_residuals[v]);
    CHECK(rep.max_residuals[v] > 0);
  }
  REQUIRE(rep.history.size() == static_cast<std::size_t>(rep.iterations + 1));
  CHECK(rep.history.front().size() == 4 + 2 + 1);
  // The CFL grows from cfl_initial as the residual falls (switched evolution relaxation).
  CHECK(rep.history.front()[2] == Approx(set.steady.cfl_initial));
  CHECK(rep.history.back()[2] > 1e3 * set.steady.cfl_initial);
  const IntegratorStats st = integ.stats();
  CHECK(st.steps == rep.iterations);
  CHECK(st.linear_iters > 0);
  CHECK(st.linear_setups >= 1);
  CHECK(st.linear_setups < rep.iterations);  // refactored only when the CFL moved enough
  CHECK_THAT(integ.describe(), Catch::Contains("method=steady"));
}

TEST_CASE("steady stepper: project_update holds what R = 0 leaves free", "[steady]") {
  // Periodic, d = 0, c = 0: A is singular; the steady state is fixed only with sum(y).
  CubicChain sys(32, 0.0, 0.0, true);
  std::vector<Real> y0(64);
  for (std::size_t k = 0; k < y0.size(); ++k) y0[k] = 1 + 0.1 * std::cos(0.3 * k);
  const Real sum0 = std::accumulate(y0.begin(), y0.end(), 0.0);
  IntegratorSettings set = steady_settings();
  set.steady.cfl_max = 1e4;  // diag(1/dtau) keeps the Newton matrix regular
  Integrator integ(sys, 0.0, y0, set);
  const SteadyReport rep = solve(integ);
  REQUIRE(rep.outcome == SteadyReport::Outcome::converged);
  const auto& y = integ.state();
  CHECK(std::accumulate(y.begin(), y.end(), 0.0) == Approx(sum0).epsilon(1e-12));
}

TEST_CASE("steady stepper: an unphysical trial state cuts the CFL and retries", "[steady]") {
  CubicChain sys(20, 0.1, 1.0, false);
  IntegratorSettings set = steady_settings();
  Integrator integ(sys, 0.0, std::vector<Real>(40, 0.0), set);
  integ.advance_until(0, 0);  // initial residual and iteration 1
  const Real cfl = integ.steady_report()->cfl;
  sys.reject_next = 3;  // the next three trial states are rejected
  integ.advance_until(0, 0);
  CHECK(integ.stats().error_test_fails == 3);
  CHECK(integ.steady_report()->iterations == 2);
  // Three cuts by cfl_cut, then SER growth of at most cfl_growth.
  CHECK(integ.steady_report()->history.back()[2] <=
        cfl * std::pow(set.steady.cfl_cut, 3) * set.steady.cfl_growth * (1 + 1e-12));
  CHECK(solve(integ).outcome == SteadyReport::Outcome::converged);
}

TEST_CASE("steady stepper: failure and stall are reported with the last good state", "[steady]") {
  SECTION("every trial state rejected: NumericalError, state kept") {
    CubicChain sys(10, 0.1, 1.0, false);
    Integrator integ(sys, 0.0, std::vector<Real>(20, 0.5), steady_settings());
    integ.advance_until(0, 0);
    const std::vector<Real> good = integ.state();
    sys.reject_next = 1000;
    CHECK_THROWS_WITH(integ.advance_until(0, 0), Catch::Contains("steady: no acceptable"));
    CHECK(integ.steady_report()->outcome == SteadyReport::Outcome::failed);
    CHECK(integ.state() == good);
  }
  SECTION("iteration limit: stalled, with the reason") {
    CubicChain sys(10, 0.1, 1.0, false);
    IntegratorSettings set = steady_settings();
    set.steady.max_iterations = 3;
    set.steady.residual_tolerance = 1e-14;
    Integrator integ(sys, 0.0, std::vector<Real>(20, 0.0), set);
    const SteadyReport rep = solve(integ);
    CHECK(rep.outcome == SteadyReport::Outcome::stalled);
    CHECK(rep.iterations == 3);
    CHECK_THAT(rep.reason, Catch::Contains("steady.max_iterations"));
  }
}

TEST_CASE("steady stepper: configuration errors", "[steady]") {
  struct Plain : OdeSystem {
    Index size() const override { return 2; }
    void rhs_explicit(Real, const Real* y, Real* r) override { r[0] = -y[0], r[1] = -y[1]; }
  } plain;
  CHECK_THROWS_AS(Integrator(plain, 0.0, {1.0, 1.0}, steady_settings()), ConfigError);
  CubicChain sys(4, 0.1, 0.0, false);
  IntegratorSettings bad = steady_settings();
  bad.steady.cfl_max = 1;  // below cfl_initial
  CHECK_THROWS_AS(Integrator(sys, 0.0, std::vector<Real>(8, 0.0), bad), ConfigError);
}

TEST_CASE("steady stepper: damped updates take more iterations to the same state", "[steady]") {
  auto run = [](Real max_update, long& iterations) {
    CubicChain sys(30, 0.1, 2.0, false);
    IntegratorSettings set = steady_settings();
    set.steady.max_update = max_update;
    set.steady.residual_tolerance = 1e-10;
    Integrator integ(sys, 0.0, std::vector<Real>(60, 1.0), set);
    const SteadyReport rep = solve(integ);
    REQUIRE(rep.outcome == SteadyReport::Outcome::converged);
    iterations = rep.iterations;
    return integ.state();
  };
  long undamped = 0, damped = 0;
  const std::vector<Real> a = run(0, undamped), b = run(0.05, damped);
  CHECK(damped > undamped);
  for (std::size_t k = 0; k < a.size(); ++k) CHECK(b[k] == Approx(a[k]).epsilon(1e-8));
}
