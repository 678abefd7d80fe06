#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "time/integrator.hpp"

using namespace mlsale;

namespace {

// What a default IntegratorSettings was before its defaults became the declared keys' (method
// auto, order 0 = 3, cfl 0.5): these tests were written against explicit, order 4, cfl 1.
IntegratorSettings base_settings() {
  IntegratorSettings s;
  s.method = IntegratorMethod::explicit_;
  s.order = 4;
  s.cfl_safety = 1;
  return s;
}

const Real kPi = 3.14159265358979323846;

// y' = lambda y, explicit only, with an optional explicit step cap.
class ScalarDecay : public OdeSystem {
 public:
  explicit ScalarDecay(Real lambda, Real cap = std::numeric_limits<Real>::infinity())
      : lambda_(lambda), cap_(cap) {}
  Index size() const override { return 1; }
  void rhs_explicit(Real, const Real* y, Real* f) override { f[0] = lambda_ * y[0]; }
  Real explicit_stable_dt(Real, const Real*) const override { return cap_; }

 private:
  Real lambda_, cap_;
};

// u_t = nu u_xx - a u on a periodic grid of n points in [0, 1): diffusion implicit (exact
// tridiagonal CSR Jacobian), linear decay explicit. A single Fourier mode is an eigenvector of
// the semi-discrete operator, so the semi-discrete solution is known exactly.
class Heat : public OdeSystem {
 public:
  Heat(Index n, Real nu, Real a, int mode = 1) : n_(n), nu_(nu), a_(a), mode_(mode) {
    dx_ = 1.0 / n_;
    build_pattern(false);
  }
  Index size() const override { return n_; }
  void rhs_explicit(Real, const Real* u, Real* f) override {
    for (Index i = 0; i < n_; ++i) f[i] = -a_ * u[i];
  }
  bool has_implicit() const override { return true; }
  void rhs_implicit(Real, const Real* u, Real* f) override {
    const Real c = nu_ / (dx_ * dx_);
    for (Index i = 0; i < n_; ++i) {
      Index l = (i + n_ - 1) % n_, r = (i + 1) % n_;
      f[i] = c * (u[l] - 2 * u[i] + u[r]);
    }
    ++implicit_calls;
  }
  const CsrMatrix& jacobian_pattern() const override { return pattern_; }
  std::uint64_t pattern_version() const override { return version_; }
  void jacobian_implicit(Real, const Real*, CsrMatrix& J) override {
    const Real c = nu_ / (dx_ * dx_);
    for (Index i = 0; i < n_; ++i) {
      Index l = (i + n_ - 1) % n_, r = (i + 1) % n_;
      for (Index k = J.row_ptr[i]; k < J.row_ptr[i + 1]; ++k) {
        Index j = J.col[k];
        Real v = 0;  // entries outside the stencil are explicit zeros
        if (j == i) v += -2 * c;
        if (j == l) v += c;
        if (j == r) v += c;
        J.val[k] = v;
      }
    }
  }
  Real explicit_stable_dt(Real, const Real*) const override {
    // Only when the diffusion runs explicitly does its limit belong to the explicit part.
    if (!viscous_explicit) return std::numeric_limits<Real>::infinity();
    return 2.0 / (4 * nu_ / (dx_ * dx_) + a_);
  }
  bool after_step(Real t, Real*) override {
    if (switch_pattern_at > 0 && t >= switch_pattern_at && !switched_) {
      build_pattern(true);
      ++version_;
      switched_ = true;
    }
    return false;
  }

  std::vector<Real> initial() const {
    std::vector<Real> u(n_);
    for (Index i = 0; i < n_; ++i) u[i] = std::sin(2 * kPi * mode_ * i * dx_);
    return u;
  }
  std::vector<Real> exact(Real t) const {
    Real k = 2 * kPi * mode_;
    Real s = std::sin(k * dx_ / 2);
    Real lam = -4 * nu_ / (dx_ * dx_) * s * s - a_;
    std::vector<Real> u = initial();
    for (Real& v : u) v *= std::exp(lam * t);
    return u;
  }
  Index nnz() const { return pattern_.nnz(); }

  bool viscous_explicit = false;
  Real switch_pattern_at = 0;
  long implicit_calls = 0;

 private:
  // Periodic tridiagonal pattern; `wide` adds explicit zeros at distance 2 (a "neighbour
  // rebuild" that changes the pattern but not the operator).
  void build_pattern(bool wide) {
    pattern_.rows = pattern_.cols = n_;
    pattern_.row_ptr.assign(1, 0);
    pattern_.col.clear();
    for (Index i = 0; i < n_; ++i) {
      std::vector<Index> cols = {i, (i + 1) % n_, (i + n_ - 1) % n_};
      if (wide) {
        cols.push_back((i + 2) % n_);
        cols.push_back((i + n_ - 2) % n_);
      }
      std::sort(cols.begin(), cols.end());
      cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
      pattern_.col.insert(pattern_.col.end(), cols.begin(), cols.end());
      pattern_.row_ptr.push_back(static_cast<Index>(pattern_.col.size()));
    }
    pattern_.val.assign(pattern_.col.size(), 0.0);
  }

  Index n_;
  Real nu_, a_, dx_;
  int mode_;
  CsrMatrix pattern_;
  std::uint64_t version_ = 0;
  bool switched_ = false;
};

Real max_error(const std::vector<Real>& a, const std::vector<Real>& b) {
  Real e = 0;
  for (std::size_t i = 0; i < a.size(); ++i) e = std::max(e, std::abs(a[i] - b[i]));
  return e;
}

// Observed orders log2(e(h)/e(h/2)) from errors at h, h/2, h/4.
std::vector<Real> observed_orders(const std::vector<Real>& e) {
  std::vector<Real> p;
  for (std::size_t i = 1; i < e.size(); ++i) p.push_back(std::log2(e[i - 1] / e[i]));
  return p;
}

Real heat_error(Heat& sys, IntegratorSettings s, Real T, IntegratorStats* st = nullptr) {
  Integrator integ(sys, 0.0, sys.initial(), s);
  integ.advance_to(T);
  REQUIRE(integ.time() == T);
  if (st) *st = integ.stats();
  return max_error(integ.state(), sys.exact(T));
}

}  // namespace

TEST_CASE("explicit: scalar decay meets the tolerance", "[integrator]") {
  for (int order : {2, 3, 4, 5}) {
    ScalarDecay sys(-1.0);
    IntegratorSettings s = base_settings();
    s.method = IntegratorMethod::explicit_;
    s.order = order;
    s.rtol = 1e-8;
    s.atol = 1e-12;
    Integrator integ(sys, 0.0, {1.0}, s);
    Real t = integ.advance_to(1.0);
    CHECK(t == 1.0);
    Real err = std::abs(integ.state()[0] - std::exp(-1.0));
    INFO("order " << order << " error " << err << " steps " << integ.stats().steps);
    CHECK(err < 50 * (s.rtol * std::exp(-1.0) + s.atol));
    CHECK(integ.stats().steps > 0);
    CHECK(integ.stats().jac_evals == 0);
  }
}

TEST_CASE("explicit: fixed steps show the temporal order of each ERK table", "[integrator]") {
  for (int order : {2, 3, 4, 5}) {
    std::vector<Real> errors;
    for (int nsteps : {8, 16, 32}) {
      ScalarDecay sys(-1.0);
      IntegratorSettings s = base_settings();
      s.order = order;
      s.fixed_dt = 1.0 / nsteps;
      Integrator integ(sys, 0.0, {1.0}, s);
      integ.advance_to(1.0);
      CHECK(integ.stats().steps == nsteps);
      errors.push_back(std::abs(integ.state()[0] - std::exp(-1.0)));
    }
    for (Real p : observed_orders(errors)) {
      INFO("order " << order << " observed " << p);
      CHECK(p >= order - 0.2);
    }
  }
}

TEST_CASE("imex: fixed steps show the temporal order of each ARK pair", "[integrator]") {
  for (int order : {2, 3, 4, 5}) {  // 2: the GKC21 tables built in butcher_tables.cpp
    std::vector<Real> errors;
    for (int nsteps : {10, 20, 40}) {
      Heat sys(100, 1.0, 1.0);
      IntegratorSettings s = base_settings();
      s.method = IntegratorMethod::imex;
      s.order = order;
      s.fixed_dt = 0.1 / nsteps;
      s.rtol = 1e-10;
      s.atol = 1e-14;
      errors.push_back(heat_error(sys, s, 0.1));
    }
    for (Real p : observed_orders(errors)) {
      INFO("order " << order << " observed " << p << " errors " << errors[0] << " " << errors[1]
                    << " " << errors[2]);
      CHECK(p >= order - 0.3);
    }
  }
}

TEST_CASE("imex: adaptive steps meet the tolerance and beat explicit on a stiff problem",
          "[integrator]") {
  const Real T = 0.1;
  Heat imex_sys(100, 1.0, 1.0);
  IntegratorSettings s = base_settings();
  s.method = IntegratorMethod::imex;
  s.order = 4;
  s.rtol = 1e-6;
  s.atol = 1e-9;
  IntegratorStats imex_stats;
  Real imex_err = heat_error(imex_sys, s, T, &imex_stats);
  CHECK(imex_err < 1e-5);
  for (int order : {3, 5}) {
    Heat other(100, 1.0, 1.0);
    IntegratorSettings o = s;
    o.order = order;
    IntegratorStats os;
    Real err = heat_error(other, o, T, &os);
    INFO("order " << order << " err " << err << " steps " << os.steps << " setups "
                  << os.linear_setups);
    CHECK(err < 1e-5);
  }

  Heat expl_sys(100, 1.0, 1.0);
  expl_sys.viscous_explicit = true;
  IntegratorSettings e = s;
  e.method = IntegratorMethod::explicit_;
  IntegratorStats expl_stats;
  Real expl_err = heat_error(expl_sys, e, T, &expl_stats);
  CHECK(expl_err < 1e-5);
  INFO("stiff heat N=100 nu=1 T=0.1: imex steps "
       << imex_stats.steps << " (setups " << imex_stats.linear_setups << ", jac "
       << imex_stats.jac_evals << ", newton " << imex_stats.newton_iters << "), explicit steps "
       << expl_stats.steps << " (f evals " << expl_stats.rhs_explicit_evals << ")");
  CHECK(imex_stats.steps * 10 < expl_stats.steps);
  CHECK(expl_stats.rhs_implicit_evals == expl_stats.rhs_explicit_evals);
  CHECK(expl_stats.max_dt <= expl_sys.explicit_stable_dt(0, nullptr) * (1 + 1e-12));
}

TEST_CASE("imex: direct and gmres agree; setups are rare", "[integrator]") {
  const Real T = 0.1;
  IntegratorSettings s = base_settings();
  s.method = IntegratorMethod::imex;
  s.order = 3;
  s.rtol = 1e-6;
  s.atol = 1e-9;

  Heat sd(100, 1.0, 1.0);
  Integrator direct(sd, 0.0, sd.initial(), s);
  direct.advance_to(T);
  IntegratorStats ds = direct.stats();
  CHECK(ds.linear_setups < ds.steps);
  CHECK(ds.jac_evals >= 1);
  CHECK(ds.jac_evals < ds.steps);
  CHECK(ds.jacobian_nnz == sd.nnz());
  CHECK(ds.analysed_nnz == sd.nnz());
  CHECK(ds.factor_seconds > 0);
  CHECK(ds.linear_iters == 0);

  for (JacobianTimes jt : {JacobianTimes::dq, JacobianTimes::assembled}) {
    Heat sg(100, 1.0, 1.0);
    IntegratorSettings g = s;
    g.linear_solver = LinearSolverKind::gmres;
    g.jtimes = jt;
    Integrator gm(sg, 0.0, sg.initial(), g);
    gm.advance_to(T);
    IntegratorStats gs = gm.stats();
    INFO("jtimes " << to_string(jt) << ": gmres steps " << gs.steps << " lin iters "
                   << gs.linear_iters << " prec evals " << gs.prec_evals << " prec solves "
                   << gs.prec_solves);
    CHECK(max_error(gm.state(), direct.state()) < 1e-5);
    CHECK(max_error(gm.state(), sg.exact(T)) < 1e-5);
    CHECK(gs.linear_iters > 0);
    CHECK(gs.prec_solves > 0);
    CHECK(gs.prec_evals >= 1);
    CHECK(gs.jac_evals >= 1);
    CHECK(gs.linear_setups < gs.steps);
    CHECK(gs.factor_seconds > 0);
  }
  CHECK_THAT(direct.describe(), Catch::Contains("ARKODE_ARK324L2SA_DIRK_4_2_3"));
  CHECK_THAT(direct.describe(), Catch::Contains("direct"));
}

TEST_CASE("explicit-only system: no Jacobian, no linear solver; imex refused", "[integrator]") {
  ScalarDecay sys(-2.0);
  IntegratorSettings s = base_settings();
  Integrator integ(sys, 0.0, {1.0}, s);
  integ.advance_to(0.5);
  IntegratorStats st = integ.stats();
  CHECK(st.jac_evals == 0);
  CHECK(st.linear_setups == 0);
  CHECK(st.newton_iters == 0);
  CHECK(st.jacobian_nnz == 0);
  CHECK(st.rhs_implicit_evals == 0);
  CHECK(st.rhs_explicit_evals > 0);

  IntegratorSettings bad = s;
  bad.method = IntegratorMethod::imex;
  CHECK_THROWS_AS(Integrator(sys, 0.0, {1.0}, bad), ConfigError);
  bad = s;
  bad.table = "ARKODE_NO_SUCH_TABLE";
  CHECK_THROWS_AS(Integrator(sys, 0.0, {1.0}, bad), ConfigError);
  bad = s;
  bad.order = 7;
  CHECK_THROWS_AS(Integrator(sys, 0.0, {1.0}, bad), ConfigError);
  bad = s;
  bad.method = IntegratorMethod::automatic;  // the driver's to resolve
  CHECK_THROWS_WITH(Integrator(sys, 0.0, {1.0}, bad),
                    Catch::Contains("integrator.method = 'auto'"));

  IntegratorSettings named = s;
  named.table = "ARKODE_BOGACKI_SHAMPINE_4_2_3";
  Integrator integ2(sys, 0.0, {1.0}, named);
  integ2.advance_to(0.5);
  CHECK(std::abs(integ2.state()[0] - std::exp(-1.0)) < 1e-4);
  CHECK_THAT(integ2.describe(), Catch::Contains("ARKODE_BOGACKI_SHAMPINE_4_2_3"));

  Heat heat(20, 1.0, 0.0);
  IntegratorSettings imex_bad = base_settings();
  imex_bad.method = IntegratorMethod::imex;
  imex_bad.preconditioner = PreconditionerKind::diffusion;  // needs gmres
  CHECK_THROWS_WITH(Integrator(heat, 0.0, heat.initial(), imex_bad),
                    Catch::Contains("needs integrator.linear_solver = gmres"));
  imex_bad.preconditioner = PreconditionerKind::automatic;
  imex_bad.linear_solver = LinearSolverKind::direct;
  imex_bad.table = "ARKODE_ZONNEVELD_5_3_4";
  CHECK_THROWS_AS(Integrator(heat, 0.0, heat.initial(), imex_bad), ConfigError);
}

TEST_CASE("imex: a pattern change mid-run re-analyses KLU and still integrates correctly",
          "[integrator]") {
  const Real T = 0.1;
  for (LinearSolverKind solver : {LinearSolverKind::direct, LinearSolverKind::gmres}) {
    Heat sys(100, 1.0, 1.0);
    sys.switch_pattern_at = 0.04;
    const Index nnz_before = sys.nnz();
    IntegratorSettings s = base_settings();
    s.method = IntegratorMethod::imex;
    s.order = 4;
    s.rtol = 1e-6;
    s.atol = 1e-9;
    s.linear_solver = solver;
    Integrator integ(sys, 0.0, sys.initial(), s);
    integ.advance_to(T);
    IntegratorStats st = integ.stats();
    INFO(to_string(solver) << ": steps " << st.steps << " jac " << st.jac_evals);
    CHECK(st.pattern_resets == 1);
    CHECK(st.resets == 1);
    CHECK(sys.nnz() == 5 * 100);
    CHECK(nnz_before == 3 * 100);
    CHECK(st.jacobian_nnz == sys.nnz());
    CHECK(st.analysed_nnz == sys.nnz());  // KLU re-analysed the new pattern
    CHECK(st.jac_evals >= 2);             // the reset forces a fresh Jacobian on the new pattern
    CHECK(max_error(integ.state(), sys.exact(T)) < 1e-5);
  }
}

TEST_CASE("stability function caps the explicit step", "[integrator]") {
  const Real cap = 1e-3;
  for (Real safety : {1.0, 0.5}) {
    ScalarDecay sys(-1.0, cap);
    IntegratorSettings s = base_settings();
    s.rtol = 1e-4;
    s.atol = 1e-8;
    s.cfl_safety = safety;
    Integrator integ(sys, 0.0, {1.0}, s);
    integ.advance_to(0.2);
    IntegratorStats st = integ.stats();
    INFO("safety " << safety << " steps " << st.steps << " max dt " << st.max_dt);
    CHECK(st.max_dt <= safety * cap * (1 + 1e-12));
    CHECK(st.max_dt >= 0.9 * safety * cap);  // the cap, not accuracy, limited the step
    CHECK(st.steps >= static_cast<long>(0.2 / (safety * cap)) - 1);
  }
}

namespace {

// Throws from the right-hand side once y crosses a threshold, like a negative density.
class Crossing : public OdeSystem {
 public:
  explicit Crossing(bool numerical, bool implicit = false)
      : numerical_(numerical), implicit_(implicit) {}
  Index size() const override { return 1; }
  void rhs_explicit(Real t, const Real* y, Real* f) override {
    if (!implicit_) check(t, y);
    f[0] = 1.0;
  }
  bool has_implicit() const override { return implicit_; }
  void rhs_implicit(Real t, const Real* y, Real* f) override {
    check(t, y);
    f[0] = -0.1 * y[0];
  }
  const CsrMatrix& jacobian_pattern() const override { return pattern_; }
  void jacobian_implicit(Real, const Real*, CsrMatrix& J) override { J.val[0] = -0.1; }

 private:
  void check(Real t, const Real* y) const {
    if (y[0] > 0.5) {
      if (numerical_) throw NumericalError("negative density at particle 7");
      throw std::logic_error("bug in the right-hand side");
    }
  }
  bool numerical_, implicit_;
  CsrMatrix pattern_{1, 1, {0, 1}, {0}, {0.0}};
};

}  // namespace

TEST_CASE("failures: NumericalError in the rhs becomes a NumericalError with context",
          "[integrator]") {
  for (bool implicit : {false, true}) {
    Crossing sys(true, implicit);
    IntegratorSettings s = base_settings();
    s.method = implicit ? IntegratorMethod::imex : IntegratorMethod::explicit_;
    s.order = implicit ? 3 : 4;
    Integrator integ(sys, 0.0, {0.0}, s);
    std::string what;
    try {
      integ.advance_to(2.0);
    } catch (const NumericalError& e) {
      what = e.what();
    }
    INFO(what);
    char when[64];
    std::snprintf(when, sizeof when, "from t = %.9g", integ.time());
    CHECK_THAT(what, Catch::Contains("particle 7"));
    CHECK_THAT(what, Catch::Contains(when));
    CHECK_THAT(what, Catch::Contains("ARK_"));
    CHECK(integ.time() < 0.6);
  }
  // Anything else crosses the C boundary as a stored exception and keeps its type.
  Crossing bug(false);
  Integrator integ(bug, 0.0, {0.0}, base_settings());
  CHECK_THROWS_AS(integ.advance_to(2.0), std::logic_error);
}

namespace {

class ResettingDecay : public ScalarDecay {
 public:
  ResettingDecay() : ScalarDecay(-1.0) {}
  bool after_step(Real t, Real*) override { return ++calls % 5 == 0; }
  void check_state(Real t, const Real* y) const override {
    if (y[0] < 0.5) throw NumericalError("state below 0.5 at t = " + std::to_string(t));
  }
  long calls = 0;
};

}  // namespace

TEST_CASE("after_step and check_state run after every step; resets keep accuracy", "[integrator]") {
  ResettingDecay sys;
  IntegratorSettings s = base_settings();
  s.rtol = 1e-8;
  s.atol = 1e-12;
  Integrator integ(sys, 0.0, {1.0}, s);
  integ.advance_to(0.25);
  integ.advance_to(0.5);
  IntegratorStats st = integ.stats();
  CHECK(sys.calls == st.steps);
  CHECK(st.resets == st.steps / 5);
  CHECK(std::abs(integ.state()[0] - std::exp(-0.5)) < 1e-6);
  CHECK_THROWS_WITH(integ.advance_to(1.0), Catch::Contains("state below 0.5"));

  // reset() restarts from a given state.
  ScalarDecay plain(-1.0);
  Integrator again(plain, 0.0, {1.0}, s);
  again.advance_to(0.5);
  Real y1 = 2.0;
  again.reset(1.0, &y1);
  again.advance_to(2.0);
  CHECK(again.time() == 2.0);
  CHECK(std::abs(again.state()[0] - 2.0 * std::exp(-1.0)) < 1e-6);
}

TEST_CASE("both steppers: soft stops do not cut steps, hard stops land exactly; reset()",
          "[integrator]") {
  // The stop-time logic lives once in the shared ARKODE stepper base; run it through both.
  for (IntegratorMethod method : {IntegratorMethod::explicit_, IntegratorMethod::imex}) {
    Heat sys(50, 0.1, 1.0);
    sys.viscous_explicit = method == IntegratorMethod::explicit_;
    IntegratorSettings s = base_settings();
    s.method = method;
    s.order = 3;
    s.rtol = 1e-6;
    s.atol = 1e-9;
    Integrator integ(sys, 0.0, sys.initial(), s);
    INFO(to_string(method) << ": " << integ.describe());
    const Real soft = 0.0123, hard = 0.05;
    const Real t1 = integ.advance_until(soft, hard);
    CHECK(t1 >= soft);
    CHECK(t1 < hard);
    CHECK(integ.time() == t1);
    // The step that passed soft was not shortened to land on it.
    CHECK(t1 > soft);
    CHECK(integ.advance_until(hard, hard) == hard);
    CHECK(integ.time() == hard);
    CHECK(max_error(integ.state(), sys.exact(hard)) < 1e-5);
    CHECK(integ.stats().resets == 0);

    // reset() counts once for either stepper and restarts from the given state.
    std::vector<Real> y0 = sys.initial();
    integ.reset(0.0, y0.data());
    CHECK(integ.stats().resets == 1);
    CHECK(integ.time() == 0.0);
    CHECK(integ.advance_to(hard) == hard);
    CHECK(max_error(integ.state(), sys.exact(hard)) < 1e-5);
    CHECK_THROWS_AS(integ.advance_until(0.01, 0.01), Error);  // before the current time
  }
}

namespace {

// Heat with a Jacobi preconditioner of its own: diag(I - gamma J) = 1 + 2 gamma nu / dx^2.
class HeatOwnPrec : public Heat {
 public:
  HeatOwnPrec(Index n, Real nu, Real a) : Heat(n, nu, a), c_(nu * n * n) {}
  bool has_preconditioner() const override { return true; }
  void preconditioner_setup(Real, const Real*, Real gamma) override {
    diag_ = 1 + 2 * gamma * c_;
    ++setups;
  }
  void preconditioner_solve(const Real* r, Real* z) override {
    for (Index i = 0; i < size(); ++i) z[i] = r[i] / diag_;
  }
  long setups = 0;

 private:
  Real c_, diag_ = 1;
};

}  // namespace

TEST_CASE("imex: the setup policy's defaults and given values reach ARKODE", "[integrator]") {
  const Real T = 0.05;
  IntegratorSettings s = base_settings();
  s.method = IntegratorMethod::imex;
  s.order = 3;
  s.rtol = 1e-6;
  s.atol = 1e-9;

  Heat d(60, 1.0, 1.0);
  Integrator direct(d, 0.0, d.initial(), s);
  const std::string dd = direct.describe();
  CHECK_THAT(dd, Catch::Contains("lsetup_frequency=20 max_steps_between_jac=50"));
  CHECK_THAT(dd, Catch::Contains("delta_gamma_max=0.2 "));
  direct.advance_to(T);
  const IntegratorStats ds = direct.stats();
  CHECK(ds.linear_setups < ds.steps);

  // A setup every step: as many setups as steps (or more, after Newton failures).
  IntegratorSettings every = s;
  every.lsetup_frequency = 1;
  every.max_steps_between_jac = 3;
  every.delta_gamma_max = 0.3;
  Heat e(60, 1.0, 1.0);
  Integrator each(e, 0.0, e.initial(), every);
  const std::string de = each.describe();
  CHECK_THAT(de, Catch::Contains("lsetup_frequency=1 max_steps_between_jac=3"));
  CHECK_THAT(de, Catch::Contains("delta_gamma_max=0.3 "));
  each.advance_to(T);
  const IntegratorStats es = each.stats();
  CHECK(es.linear_setups >= es.steps);
  CHECK(es.jac_evals >= es.steps / 3);
  CHECK(max_error(each.state(), e.exact(T)) < 1e-5);

  // The system's own preconditioner: auto picks gmres with it, assembles no Jacobian, keeps a
  // gamma off by a factor 2 (delta_gamma_max 1) and adapts the setup frequency.
  HeatOwnPrec p(60, 1.0, 1.0);
  IntegratorSettings g = s;
  g.linear_solver = LinearSolverKind::gmres;
  Integrator own(p, 0.0, p.initial(), g);
  const std::string dp = own.describe();
  CHECK_THAT(dp, Catch::Contains("prec=diffusion"));
  CHECK_THAT(dp, Catch::Contains("lsetup_frequency=auto(20 now"));
  CHECK_THAT(dp, Catch::Contains("delta_gamma_max=1 "));
  own.advance_to(T);
  const IntegratorStats ps = own.stats();
  CHECK(ps.jac_evals == 0);
  CHECK(ps.jacobian_nnz == 0);
  CHECK(ps.prec_solves > 0);
  CHECK(p.setups >= 1);
  CHECK(ps.linear_setups == p.setups);
  CHECK(max_error(own.state(), p.exact(T)) < 1e-5);
}
