// SteadyStepper (steady_stepper.hpp): pseudo-transient Newton-Krylov to R(y) = 0.
#include "time/steady_stepper.hpp"

#include <sunlinsol/sunlinsol_spgmr.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <sstream>
#include <utility>

#include "core/errors.hpp"
#include "core/timer.hpp"
#include "time/arkode_stepper.hpp"  // check_flag

namespace mlsale::stepping {

namespace {

// A rejected iteration: a residual grew past this factor times its largest value so far.
constexpr Real kBlowUp = 1e3;
// Consecutive rejected iterations before the solve is declared failed.
constexpr int kMaxFailures = 12;
// A solve whose residual has not halved in this many iterations has stalled (a limit cycle, or
// a residual the update cannot remove).
constexpr long kStallIterations = 200;
// GMRES's default subspace when integrator.krylov_dim keeps the IMEX default (20): the
// Newton systems of large CFL are harder than IMEX stage systems.
constexpr int kSteadyKrylovDim = 30;

std::string fmt_g(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}

// No C++ exception crosses the SUNDIALS callbacks: it is kept and rethrown after the solve.
int atimes_cb(void* data, N_Vector v, N_Vector z) {
  auto* st = static_cast<SteadyStepper*>(data);
  try {
    st->apply_operator(N_VGetArrayPointer(v), N_VGetArrayPointer(z));
    return 0;
  } catch (...) {
    st->store_failure(std::current_exception());
    return -1;
  }
}

int psolve_cb(void* data, N_Vector r, N_Vector z, realtype, int) {
  auto* st = static_cast<SteadyStepper*>(data);
  try {
    st->apply_preconditioner(N_VGetArrayPointer(r), N_VGetArrayPointer(z));
    return 0;
  } catch (...) {
    st->store_failure(std::current_exception());
    return -1;
  }
}

Real weighted_norm(const Real* v, const Real* w, Index n) {
  Real s = 0;
  for (Index k = 0; k < n; ++k) s += (v[k] * w[k]) * (v[k] * w[k]);
  return std::sqrt(s);
}

Real weighted_norm(const std::vector<Real>& v, const std::vector<Real>& w) {
  return weighted_norm(v.data(), w.data(), static_cast<Index>(v.size()));
}

}  // namespace

SteadyStepper::SteadyStepper(OdeSystem& sys, Real t0, std::vector<Real> y0,
                             const IntegratorSettings& set)
    : sys_(sys), set_(set), t_(t0), n_(sys.size()), y_(std::move(y0)) {
  const PseudoTransientSettings& s = set_.steady;
  if (!sys_.has_steady_jacobian())
    throw ConfigError(
        "integrator.method = steady needs a fixed cloud (scheme.transport = eulerian): the "
        "system has no steady Jacobian");
  if (sys_.implicit_unknowns() != n_)
    throw ConfigError("integrator.method = steady: the system has unknowns without a residual");
  if (!(s.cfl_initial > 0) || !(s.cfl_max >= s.cfl_initial) || !(s.cfl_growth >= 1) ||
      !(s.cfl_cut > 0 && s.cfl_cut < 1) || !(s.residual_tolerance > 0) ||
      !(s.linear_tolerance > 0 && s.linear_tolerance < 1) || s.max_iterations <= 0)
    throw ConfigError(
        "steady: need 0 < cfl_initial <= cfl_max, cfl_growth >= 1, 0 < cfl_cut < 1, "
        "residual_tolerance > 0, 0 < linear_tolerance < 1, max_iterations > 0");
  ncomp_ = std::max(1, sys_.residual_components());
  if (n_ % ncomp_ != 0)
    throw ConfigError(
        "integrator.method = steady: state size is not a multiple of the system's "
        "residual components");
  const std::size_t n = static_cast<std::size_t>(n_);
  r_.assign(n, 0);
  dy_.assign(n, 0);
  trial_.assign(n, 0);
  r_trial_.assign(n, 0);
  work_y_.assign(n, 0);
  work_r_.assign(n, 0);
  dtau_unit_.assign(n, 0);
  inv_dtau_.assign(n, 0);
  weight_.assign(n, 1);
  cfl_ = s.cfl_initial;
  report_.cfl = cfl_;

  P_ = sys_.steady_jacobian_pattern();
  for (Index r = 0; r < n_; ++r)
    if (P_.find(r, r) < 0)
      throw Error("steady: the steady Jacobian pattern lacks the diagonal of row " +
                  std::to_string(r));

  x_nv_.reset(N_VNew_Serial(n_, context_.ctx));
  b_nv_.reset(N_VNew_Serial(n_, context_.ctx));
  w_nv_.reset(N_VMake_Serial(n_, weight_.data(), context_.ctx));
  if (!x_nv_ || !b_nv_ || !w_nv_) throw NumericalError("steady: N_Vector allocation failed");
  const int maxl = set_.krylov_dim == 20 ? kSteadyKrylovDim : set_.krylov_dim;
  gmres_.reset(SUNLinSol_SPGMR(x_nv_.get(), SUN_PREC_RIGHT, maxl, context_.ctx));
  if (!gmres_) throw NumericalError("steady: SUNLinSol_SPGMR failed");
  check_flag(SUNLinSol_SPGMRSetMaxRestarts(gmres_.get(), s.max_restarts),
             "SUNLinSol_SPGMRSetMaxRestarts");
  check_flag(SUNLinSolSetATimes(gmres_.get(), this, atimes_cb), "SUNLinSolSetATimes");
  check_flag(SUNLinSolSetPreconditioner(gmres_.get(), this, nullptr, psolve_cb),
             "SUNLinSolSetPreconditioner");
  check_flag(SUNLinSolSetScalingVectors(gmres_.get(), w_nv_.get(), w_nv_.get()),
             "SUNLinSolSetScalingVectors");
  check_flag(SUNLinSolInitialize(gmres_.get()), "SUNLinSolInitialize");
}

SteadyStepper::~SteadyStepper() = default;

void SteadyStepper::residual(const Real* y, Real* r) {
  sys_.rhs_explicit(t_, y, r);
  if (sys_.has_implicit()) {
    sys_.rhs_implicit(t_, y, work_r_.data());
    for (Index k = 0; k < n_; ++k) r[k] += work_r_[static_cast<std::size_t>(k)];
  }
  ++rhs_evals_;
}

std::vector<Real> SteadyStepper::norms(const std::vector<Real>& r) const {
  std::vector<Real> s(static_cast<std::size_t>(ncomp_), 0.0);
  for (Index k = 0; k < n_; ++k) s[static_cast<std::size_t>(k % ncomp_)] += r[k] * r[k];
  for (Real& x : s) x = std::sqrt(x);
  return s;
}

// Scales of the unknowns for GMRES's norms and the difference quotient: the RMS of each
// equation's unknowns over particles, floored at 1e-2 of the largest (a momentum at rest).
void SteadyStepper::update_scales() {
  std::vector<Real> rms(static_cast<std::size_t>(ncomp_), 0.0);
  for (Index k = 0; k < n_; ++k) rms[static_cast<std::size_t>(k % ncomp_)] += y_[k] * y_[k];
  Real top = 0;
  for (Real& x : rms) top = std::max(top, x = std::sqrt(x / (n_ / ncomp_)));
  if (!(top > 0)) top = 1;
  for (Index k = 0; k < n_; ++k)
    weight_[k] = 1 / std::max(rms[static_cast<std::size_t>(k % ncomp_)], 1e-2 * top);
  dq_scale_ = std::max<Real>(1, weighted_norm(y_, weight_));
}

void SteadyStepper::apply_operator(const Real* v, Real* z) {
  const Real vn = weighted_norm(v, weight_.data(), n_);
  if (!(vn > 0)) {
    std::fill(z, z + n_, 0.0);
    return;
  }
  // Forward difference with the step of KINSOL's and ARKODE's dq: sqrt(eps) relative.
  const Real sigma = 1.4901161193847656e-8 * dq_scale_ / vn;
  for (Index k = 0; k < n_; ++k) work_y_[k] = y_[k] + sigma * v[k];
  residual(work_y_.data(), z);
  for (Index k = 0; k < n_; ++k) z[k] = inv_dtau_[k] * v[k] - (z[k] - r_[k]) / sigma;
}

void SteadyStepper::apply_preconditioner(const Real* r, Real* z) {
  const Timer clock;
  std::copy(r, r + n_, z);
  lu_.solve(z);
  ++prec_solves_;
  prec_seconds_ += clock.seconds();
}

// The factored matrix keeps only P's strong couplings: the particle blocks (i, j) whose norm,
// in the scaled unknowns, is at least drop_tolerance times the largest block of row i. On MLS
// clouds P couples every pair within the kernel support and, through the viscous gradients,
// their neighbours (~80 particle blocks per row in 2D); KLU's fill on that pattern makes a 64^2
// cavity factorisation take seconds, while the near pairs carry most of the operator (measured,
// docs/steady.md). The pattern is chosen once, from the first P, so KLU's symbolic analysis
// is reused; the diagonal blocks always stay.
void SteadyStepper::build_compact_pattern() {
  const Index np = n_ / ncomp_;
  std::vector<Real> block(static_cast<std::size_t>(np), 0.0);
  std::vector<Index> touched;
  std::vector<std::vector<Index>> kept(static_cast<std::size_t>(np));
  for (Index i = 0; i < np; ++i) {
    touched.clear();
    for (Index r = i * ncomp_; r < (i + 1) * ncomp_; ++r)
      for (Index k = P_.row_ptr[r]; k < P_.row_ptr[r + 1]; ++k) {
        const Index c = P_.col[k], j = c / ncomp_;
        const Real a = P_.val[k] * weight_[r] / weight_[c];
        if (block[j] == 0) touched.push_back(j);
        block[j] += a * a + 1e-300;  // touched blocks stay nonzero
      }
    Real top = 0;
    for (Index j : touched) top = std::max(top, block[j]);
    const Real tol2 = set_.steady.drop_tolerance * set_.steady.drop_tolerance * top;
    for (Index j : touched) {
      if (j == i || block[j] >= tol2) kept[i].push_back(j);
      block[j] = 0;
    }
    std::sort(kept[i].begin(), kept[i].end());
  }
  M_ = csr_pattern(n_, n_, [&](Index r, std::vector<Index>& out) {
    for (Index j : kept[r / ncomp_])
      for (Index v = 0; v < ncomp_; ++v) out.push_back(j * ncomp_ + v);
  });
  // Where each kept entry sits in P (P's rows hold every column M's rows hold, or explicit 0).
  from_p_.assign(M_.col.size(), -1);
  for (Index r = 0; r < n_; ++r)
    for (Index k = M_.row_ptr[r]; k < M_.row_ptr[r + 1]; ++k) from_p_[k] = P_.find(r, M_.col[k]);
  diag_.assign(static_cast<std::size_t>(n_), -1);
  for (Index r = 0; r < n_; ++r) diag_[r] = M_.find(r, r);
}

void SteadyStepper::refactor() {
  const Timer clock;
  sys_.steady_jacobian(y_.data(), P_);
  ++jac_evals_;
  jac_seconds_ += clock.seconds();
  const Timer factor_clock;
  if (M_.rows == 0) build_compact_pattern();
  for (std::size_t k = 0; k < M_.val.size(); ++k)
    M_.val[k] = from_p_[k] >= 0 ? -P_.val[from_p_[k]] : 0.0;
  for (Index r = 0; r < n_; ++r) M_.val[diag_[r]] += inv_dtau_[r];
  lu_.factor(M_);
  ++factorisations_;
  factor_seconds_ += factor_clock.seconds();
  factored_cfl_ = cfl_;
  need_factor_ = false;
}

int SteadyStepper::solve_newton() {
  N_Vector x = x_nv_.get(), b = b_nv_.get();
  std::copy(r_.begin(), r_.end(), N_VGetArrayPointer(b));
  N_VConst(0.0, x);
  check_flag(SUNLinSolSetZeroGuess(gmres_.get(), SUNTRUE), "SUNLinSolSetZeroGuess");
  const Real tol = set_.steady.linear_tolerance * weighted_norm(r_, weight_);
  pending_ = nullptr;
  const int flag = SUNLinSolSolve(gmres_.get(), nullptr, x, b, tol);
  if (pending_) std::rethrow_exception(std::exchange(pending_, nullptr));
  linear_iters_ += SUNLinSolNumIters(gmres_.get());
  last_gmres_ = SUNLinSolNumIters(gmres_.get());
  const Real* xs = N_VGetArrayPointer(x);
  std::copy(xs, xs + n_, dy_.begin());
  return flag;
}

void SteadyStepper::record(double gmres_iterations, double seconds) {
  std::vector<double> row{static_cast<double>(report_.iterations), seconds, cfl_, report_.residual};
  row.insert(row.end(), report_.residuals.begin(), report_.residuals.end());
  row.push_back(gmres_iterations);
  report_.history.push_back(std::move(row));
}

// Relative residuals: each equation's L2 norm in units of its unknowns' scale (eq_weight_, fixed
// at the initial state), over the largest scaled norm of any equation so far (reference_,
// updated here). An equation that stays at round-off (the mass of a parallel channel flow) stays
// small instead of being measured against its own noise. Returns the largest.
Real SteadyStepper::update_residuals(const std::vector<Real>& r) {
  const std::vector<Real> nr = norms(r);
  Real top = 0;
  for (std::size_t c = 0; c < nr.size(); ++c) top = std::max(top, nr[c] * eq_weight_[c]);
  reference_ = std::max(reference_, top);
  report_.residuals.resize(nr.size());
  report_.max_residuals.resize(nr.size());
  for (std::size_t c = 0; c < nr.size(); ++c) {
    report_.residuals[c] = reference_ > 0 ? nr[c] * eq_weight_[c] / reference_ : 0;
    report_.max_residuals[c] = reference_ / eq_weight_[c];
  }
  Real net = 0, gross = 0;
  for (Index k = 0; k < n_; k += ncomp_) net += r[k], gross += std::abs(r[k]);
  report_.first_equation_imbalance = gross > 0 ? std::abs(net) / gross : 0;
  return report_.residual = reference_ > 0 ? top / reference_ : 0;
}

void SteadyStepper::start(double seconds) {
  sys_.check_state(t_, y_.data());
  update_scales();
  eq_weight_.assign(static_cast<std::size_t>(ncomp_), 1.0);
  for (int c = 0; c < ncomp_ && c < n_; ++c) eq_weight_[c] = weight_[c];
  reference_ = 0;
  residual(y_.data(), r_.data());
  last_r_ = update_residuals(r_);
  record(0, seconds);
  if (!(reference_ > 0)) report_.outcome = SteadyReport::Outcome::converged;  // R = 0 already
}

// One trial: the Newton update at the current CFL, projected and damped, into trial_ and its
// residual into r_trial_. Returns GMRES's flag; a NumericalError means the trial is rejected.
int SteadyStepper::trial() {
  const PseudoTransientSettings& s = set_.steady;
  const int flag = solve_newton();
  if (flag < 0) throw NumericalError("GMRES failed (SUNDIALS flag " + std::to_string(flag) + ")");
  sys_.project_update(y_.data(), dy_.data());
  // Damping: no unknown moves by more than max_update of its equation's scale in one iteration.
  // Far from the steady state (the impulsive start) a full step at a large CFL can land in the
  // basin of another root of R, a discrete solution the march never reaches.
  Real worst = 0;
  for (Index k = 0; k < n_; ++k) worst = std::max(worst, std::abs(dy_[k]) * weight_[k]);
  if (s.max_update > 0 && worst > s.max_update)
    for (Real& d : dy_) d *= s.max_update / worst;
  for (Index k = 0; k < n_; ++k) trial_[k] = y_[k] + dy_[k];
  sys_.check_state(t_, trial_.data());
  residual(trial_.data(), r_trial_.data());
  const std::vector<Real> nr = norms(r_trial_);
  for (std::size_t c = 0; c < nr.size(); ++c)
    if (!std::isfinite(nr[c]) || nr[c] * eq_weight_[c] > kBlowUp * reference_)
      throw NumericalError("residual of equation " + std::to_string(c) + " grew to " +
                           fmt_g(nr[c] * eq_weight_[c] / reference_) + " times the largest so far");
  return flag;
}

// After an accepted iteration at the residual r_now: the next CFL and whether the solve is done.
void SteadyStepper::after_accepted(Real r_now, bool gmres_converged) {
  const PseudoTransientSettings& s = set_.steady;
  // Switched evolution relaxation on the largest relative residual.
  const Real cfl_before = cfl_;
  const Real ratio = r_now > 0 ? last_r_ / r_now : s.cfl_growth;
  cfl_ = std::min(s.cfl_max,
                  cfl_ * std::clamp(std::pow(ratio, s.cfl_exponent), s.cfl_cut, s.cfl_growth));
  // GMRES missed its tolerance: the first-order P no longer approximates the Newton matrix well
  // at this CFL (the pseudo-time term is what keeps them close), so the CFL does not grow and
  // is halved instead.
  if (!gmres_converged) cfl_ = std::min(cfl_, 0.5 * cfl_before);
  last_r_ = r_now;
  report_.cfl = cfl_;
  if (r_now < 0.5 * best_residual_) {
    best_residual_ = r_now;
    best_iteration_ = report_.iterations;
  }
  if (r_now <= s.residual_tolerance) {
    report_.outcome = SteadyReport::Outcome::converged;
  } else if (report_.iterations - best_iteration_ >= kStallIterations) {
    report_.outcome = SteadyReport::Outcome::stalled;
    report_.reason = "residual plateau: not halved in the " + std::to_string(kStallIterations) +
                     " iterations since iteration " + std::to_string(best_iteration_) +
                     " (residual then " + fmt_g(best_residual_) + ", now " + fmt_g(r_now) +
                     ", CFL " + fmt_g(cfl_) + ")";
  } else if (report_.iterations >= s.max_iterations) {
    report_.outcome = SteadyReport::Outcome::stalled;
    report_.reason = "no convergence in " + std::to_string(report_.iterations) +
                     " iterations (steady.max_iterations): residual " + fmt_g(r_now) +
                     " > steady.residual_tolerance " + fmt_g(s.residual_tolerance);
  }
}

Real SteadyStepper::advance_until(Real, Real) {
  if (report_.done()) return t_;
  const Timer wall;
  const double before = wall_seconds_;
  // Every return adds this call's wall time (exceptions too: a failed solve reports it).
  struct WallAdd {
    const Timer& w;
    double& total;
    double base;
    ~WallAdd() { total = base + w.seconds(); }
  } add{wall, wall_seconds_, before};
  const PseudoTransientSettings& s = set_.steady;
  if (report_.history.empty()) {
    start(before + wall.seconds());
    if (report_.done()) return t_;
  }
  for (;;) {
    if (stop_flag_ && *stop_flag_) return t_;
    sys_.local_time_steps(y_.data(), dtau_unit_.data());
    for (Index k = 0; k < n_; ++k) inv_dtau_[k] = 1 / (cfl_ * dtau_unit_[k]);
    update_scales();
    if (need_factor_ || std::max(cfl_ / factored_cfl_, factored_cfl_ / cfl_) > s.refactor_ratio)
      refactor();
    int flag = 0;
    try {
      flag = trial();
    } catch (const NumericalError& e) {
      // Rejected: a smaller pseudo-time step stays closer to the last accepted state.
      ++rejected_;
      if (++consecutive_failures_ > kMaxFailures || cfl_ * s.cfl_cut < 1e-6 * s.cfl_initial) {
        report_.outcome = SteadyReport::Outcome::failed;
        report_.reason = "no acceptable iteration after " + std::to_string(consecutive_failures_) +
                         " CFL cuts (CFL " + fmt_g(cfl_) + "): " + e.what();
        throw NumericalError("steady: " + report_.reason + " (iteration " +
                             std::to_string(report_.iterations + 1) + ")");
      }
      cfl_ *= s.cfl_cut;
      need_factor_ = true;
      continue;
    }
    consecutive_failures_ = 0;
    if (flag != SUNLS_SUCCESS) need_factor_ = true;  // GMRES hit its limit: a fresher P helps
    y_.swap(trial_);
    r_.swap(r_trial_);
    ++report_.iterations;
    after_accepted(update_residuals(r_), flag == SUNLS_SUCCESS);
    record(last_gmres_, before + wall.seconds());
    return t_;
  }
}

IntegratorStats SteadyStepper::stats() const {
  IntegratorStats st;
  st.steps = report_.iterations;
  st.step_attempts = report_.iterations + rejected_;
  st.error_test_fails = rejected_;
  st.rhs_explicit_evals = rhs_evals_;
  st.rhs_implicit_evals = sys_.has_implicit() ? rhs_evals_ : 0;
  st.newton_iters = report_.iterations;
  st.linear_iters = linear_iters_;
  st.linear_setups = factorisations_;
  st.jac_evals = jac_evals_;
  st.prec_solves = prec_solves_;
  st.wall_seconds = wall_seconds_;
  st.jacobian_nnz = P_.nnz();
  st.analysed_nnz = M_.nnz();
  st.factor_seconds = factor_seconds_ + jac_seconds_;
  st.prec_solve_seconds = prec_seconds_;
  return st;
}

void SteadyStepper::reset(Real t, const Real* y) {
  t_ = t;
  std::copy(y, y + n_, y_.begin());
  report_ = SteadyReport{};
  best_residual_ = 2;
  best_iteration_ = 0;
  cfl_ = set_.steady.cfl_initial;
  report_.cfl = cfl_;
  need_factor_ = true;
  consecutive_failures_ = 0;
}

std::string SteadyStepper::describe() const {
  const PseudoTransientSettings& s = set_.steady;
  std::ostringstream o;
  o << "method=steady (pseudo-transient Newton-Krylov: local dtau, SER CFL " << fmt_g(s.cfl_initial)
    << " -> " << fmt_g(s.cfl_max) << ", growth <= " << fmt_g(s.cfl_growth)
    << "), residual_tolerance=" << fmt_g(s.residual_tolerance)
    << ", linear=SPGMR(maxl=" << (set_.krylov_dim == 20 ? kSteadyKrylovDim : set_.krylov_dim)
    << ", tol=" << fmt_g(s.linear_tolerance) << ") right-preconditioned by KLU of diag(1/dtau) - P"
    << " (P: first-order advective + boundary + viscous Jacobian, nnz " << P_.nnz()
    << ", blocks below " << fmt_g(s.drop_tolerance) << " of the row's largest dropped"
    << ", refactored when the CFL moves by " << fmt_g(s.refactor_ratio) << "x)";
  return o.str();
}

}  // namespace mlsale::stepping
