#include "time/linear_solver.hpp"

#include <arkode/arkode_arkstep.h>
#include <klu.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.hpp"
#include "core/timer.hpp"
#include "time/arkode_stepper.hpp"

namespace mlsale {

// linear_solver = auto (docs/viscous.md): KLU on the exact Jacobian while its factors stay
// small, GMRES with the system's diffusion preconditioner otherwise. The measure is AMD's
// estimate of nnz(L + U) per unknown from a symbolic analysis of the Jacobian's pattern;
// above kAutoDirectMaxUnknowns the pattern is not even built.
constexpr Index kAutoDirectMaxUnknowns = 20000;
constexpr double kAutoMaxLuPerRow = 250;

LinearSolverKind auto_linear_solver(const OdeSystem& sys, const IntegratorSettings& set,
                                    double* lu_per_row) {
  using K = LinearSolverKind;
  if (lu_per_row) *lu_per_row = 0;
  if (!sys.has_preconditioner() || set.preconditioner == PreconditionerKind::jacobian)
    return K::direct;
  if (!sys.has_jacobian()) return K::gmres;
  if (sys.size() > kAutoDirectMaxUnknowns) return K::gmres;
  const double per_row = sys.estimated_direct_lu_nnz() / static_cast<double>(sys.size());
  if (lu_per_row) *lu_per_row = per_row;
  return per_row > kAutoMaxLuPerRow ? K::gmres : K::direct;
}

namespace stepping {
namespace {

// Defaults for the setup policy (ARKODE's values). A setup (refactorisation) happens every 20
// steps, when gamma = h a_ii moved by more than 20% since the last one, or after a Newton
// failure; ARKODE's step-size hysteresis (keep h unless it may grow by 1.5x) keeps the gamma
// test rare. A stale-gamma factorisation is still a good Newton matrix (ARKODE rescales the
// correction by 2/(1 + gamma/gamma_old)) provided the Newton test does not trust an old
// convergence rate: see ArkStepper::newton_conv_test. On the heat test, dgmax 0.5 gave the
// same number of setups as 0.2 but more Newton failures.
constexpr int kDefaultLSetupFrequency = 20;
constexpr int kDefaultStepsBetweenJac = 50;
constexpr Real kDefaultDeltaGammaMax = 0.2;
// The system's own preconditioner with the default setup policy: refreshed so that setups
// take about a tenth of the run (at least every kDefaultLSetupFrequency steps), and a gamma
// off by up to a factor 2 is kept: GMRES applies the current gamma exactly, and the
// preconditioned spectrum (1 + gamma lambda)/(1 + gamma_P lambda) stays within [1/2, 2].
constexpr double kOwnPrecSetupShare = 0.1;
constexpr Real kOwnPrecDeltaGammaMax = 1.0;

void use_amd(SUNLinearSolver s) {
  // COLAMD (SUNDIALS' default) gave 2x more fill than AMD on our matrices.
  SUNLinSol_KLUGetCommon(s)->ordering = 0;
}

// ---- KLU wrapper that times setups --------------------------------------------------------
// ARKODE calls the linear solver's setup itself, so timing the numeric factorisation of the
// direct path needs a thin SUNLinearSolver forwarding to the KLU one.

struct TimedKlu {
  SUNLinearSolver inner;
  NewtonLinearSolver* owner;
};

TimedKlu* timed(SUNLinearSolver s) { return static_cast<TimedKlu*>(s->content); }

SUNLinearSolver_Type timed_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID timed_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int timed_initialize(SUNLinearSolver s) { return SUNLinSolInitialize(timed(s)->inner); }
int timed_setup(SUNLinearSolver s, SUNMatrix A) {
  Timer timer;
  int r = SUNLinSolSetup(timed(s)->inner, A);
  timed(s)->owner->record_factorisation(timer.seconds());
  return r;
}
int timed_solve(SUNLinearSolver s, SUNMatrix A, N_Vector x, N_Vector b, realtype tol) {
  return SUNLinSolSolve(timed(s)->inner, A, x, b, tol);
}
sunindextype timed_lastflag(SUNLinearSolver s) { return SUNLinSolLastFlag(timed(s)->inner); }
int timed_free(SUNLinearSolver s) {
  delete timed(s);
  s->content = nullptr;
  SUNLinSolFreeEmpty(s);
  return 0;
}

SUNLinearSolver make_timed_klu(SUNLinearSolver inner, NewtonLinearSolver* owner, SUNContext ctx) {
  SUNLinearSolver s = SUNLinSolNewEmpty(ctx);
  if (!s) return nullptr;
  s->ops->gettype = timed_type;
  s->ops->getid = timed_id;
  s->ops->initialize = timed_initialize;
  s->ops->setup = timed_setup;
  s->ops->solve = timed_solve;
  s->ops->lastflag = timed_lastflag;
  s->ops->free = timed_free;
  s->content = new TimedKlu{inner, owner};
  return s;
}

}  // namespace

// ---- choice and policy --------------------------------------------------------------------

LinearSolverChoice choose_linear_solver(const OdeSystem& sys, IntegratorSettings& set) {
  LinearSolverChoice c;
  // The enums hold only known values (the names are checked where a case file is read).
  // split = acoustic: P (the first-order acoustic + diffusive Jacobian) is only an approximation
  // of d f_I / d y, so by default GMRES (J v by differences of f_I) preconditioned by its KLU
  // factors, not Newton on P alone (docs/all-speed.md).
  if (set.split == SplitKind::acoustic) {
    if (set.linear_solver == LinearSolverKind::automatic)
      set.linear_solver = LinearSolverKind::gmres;
    if (set.preconditioner == PreconditionerKind::automatic)
      set.preconditioner = PreconditionerKind::jacobian;
  }
  if (set.linear_solver == LinearSolverKind::automatic)
    set.linear_solver = auto_linear_solver(sys, set, &c.auto_lu_per_row);
  if (set.preconditioner == PreconditionerKind::automatic)
    set.preconditioner = set.linear_solver == LinearSolverKind::gmres && sys.has_preconditioner()
                             ? PreconditionerKind::diffusion
                             : PreconditionerKind::jacobian;
  c.gmres = set.linear_solver == LinearSolverKind::gmres;
  if (c.gmres && set.krylov_dim <= 0) throw ConfigError("integrator.krylov_dim must be > 0");
  if (set.preconditioner == PreconditionerKind::diffusion) {
    if (!c.gmres)
      throw ConfigError(
          "integrator.preconditioner = diffusion needs integrator.linear_solver = gmres");
    if (!sys.has_preconditioner())
      throw ConfigError(
          "integrator.preconditioner = diffusion: this system has no preconditioner of its "
          "own");
    c.own_prec = true;
  }
  c.need_J = !c.own_prec || set.jtimes == JacobianTimes::assembled;
  if (c.need_J && !sys.has_jacobian())
    throw ConfigError(
        "integrator.method = imex with linear_solver = " + to_string(set.linear_solver) +
        ", preconditioner = " + to_string(set.preconditioner) +
        ", jtimes = " + to_string(set.jtimes) +
        " needs the assembled Jacobian, which this system does not have (a moving cloud: its "
        "pattern would follow the neighbour list); use linear_solver = gmres with the "
        "diffusion preconditioner and jtimes = dq");
  return c;
}

SetupPolicy resolve_setup_policy(const IntegratorSettings& set, const LinearSolverChoice& c) {
  SetupPolicy p;
  p.lsetup_frequency = set.lsetup_frequency > 0 ? set.lsetup_frequency : kDefaultLSetupFrequency;
  p.max_steps_between_jac =
      set.max_steps_between_jac > 0 ? set.max_steps_between_jac : kDefaultStepsBetweenJac;
  p.delta_gamma_max = set.delta_gamma_max > 0 ? set.delta_gamma_max
                      : c.own_prec            ? kOwnPrecDeltaGammaMax
                                              : kDefaultDeltaGammaMax;
  p.newton_conv_coef = set.newton_conv_coef > 0 ? set.newton_conv_coef : 0;
  p.adaptive_frequency = c.own_prec && set.lsetup_frequency == 0;
  return p;
}

// ---- setup --------------------------------------------------------------------------------

NewtonLinearSolver::NewtonLinearSolver(ArkodeStepper& stepper, const LinearSolverChoice& choice)
    : stepper_(stepper),
      sys_(stepper.system()),
      set_(stepper.settings()),
      choice_(choice),
      policy_(resolve_setup_policy(stepper.settings(), choice)),
      n_(stepper.size()) {}

NewtonLinearSolver::~NewtonLinearSolver() = default;

void NewtonLinearSolver::attach(void* mem, N_Vector y, SUNContext ctx) {
  mem_ = mem;
  if (choice_.need_J) load_pattern();
  if (!choice_.own_prec) {
    A_.reset(SUNSparseMatrix(n_, n_, std::max<Index>(J_.nnz(), 1), CSR_MAT, ctx));
    if (!A_) throw NumericalError("SUNSparseMatrix failed");
    write_pattern(A_.get());
    klu_.reset(SUNLinSol_KLU(y, A_.get(), ctx));
    if (!klu_) throw NumericalError("SUNLinSol_KLU failed");
    use_amd(klu_.get());
  }
  if (choice_.gmres)
    attach_gmres(mem, y, ctx);
  else
    attach_direct(mem, ctx);
  apply_setup_policy(mem);
}

void NewtonLinearSolver::attach_gmres(void* mem, N_Vector y, SUNContext ctx) {
  // KLU here only factors a preconditioner; ARKODE sees a matrix-free SPGMR.
  if (klu_ && SUNLinSolInitialize(klu_.get()) != 0)
    throw NumericalError("KLU initialisation failed");
  ls_.reset(SUNLinSol_SPGMR(y, SUN_PREC_LEFT, set_.krylov_dim, ctx));
  if (!ls_) throw NumericalError("SUNLinSol_SPGMR failed");
  check_flag(ARKStepSetLinearSolver(mem, ls_.get(), nullptr), "ARKStepSetLinearSolver");
  if (choice_.own_prec)
    check_flag(ARKStepSetPreconditioner(mem, own_prec_setup_cb, own_prec_solve_cb),
               "ARKStepSetPreconditioner");
  else
    check_flag(ARKStepSetPreconditioner(mem, prec_setup_cb, prec_solve_cb),
               "ARKStepSetPreconditioner");
  if (set_.jtimes == JacobianTimes::assembled)
    check_flag(ARKStepSetJacTimes(mem, nullptr, jtimes_cb), "ARKStepSetJacTimes");
  else if (sys_.implicit_unknowns() < n_)  // perturb those only
    check_flag(ARKStepSetJacTimes(mem, nullptr, jtimes_partial_cb), "ARKStepSetJacTimes");
}

void NewtonLinearSolver::attach_direct(void* mem, SUNContext ctx) {
  ls_.reset(make_timed_klu(klu_.get(), this, ctx));
  if (!ls_) throw NumericalError("SUNLinSolNewEmpty failed");
  check_flag(ARKStepSetLinearSolver(mem, ls_.get(), A_.get()), "ARKStepSetLinearSolver");
  check_flag(ARKStepSetJacFn(mem, jacobian_cb), "ARKStepSetJacFn");
}

void NewtonLinearSolver::apply_setup_policy(void* mem) {
  check_flag(ARKStepSetLSetupFrequency(mem, policy_.lsetup_frequency), "ARKStepSetLSetupFrequency");
  lsetup_frequency_ = policy_.lsetup_frequency;
  check_flag(ARKStepSetJacEvalFrequency(mem, policy_.max_steps_between_jac),
             "ARKStepSetJacEvalFrequency");
  check_flag(ARKStepSetDeltaGammaMax(mem, policy_.delta_gamma_max), "ARKStepSetDeltaGammaMax");
}

// Default policy for the system's own preconditioner: setups every
// max(kDefaultLSetupFrequency, setup time / (kOwnPrecSetupShare * step time)) steps.
void NewtonLinearSolver::adapt_setup_frequency() {
  if (!policy_.adaptive_frequency) return;
  const long steps = stepper_.num_steps();
  if (own_setups_ == 0 || steps == 0) return;
  const double setup = factor_seconds_ / static_cast<double>(own_setups_);
  const double step =
      std::max(stepper_.step_seconds() - factor_seconds_, 1e-9) / static_cast<double>(steps);
  // Each rank measures its own times; all take the largest frequency (a distributed system).
  const double want = stepper_.agreed_max(std::ceil(setup / (kOwnPrecSetupShare * step)));
  const int msbp = static_cast<int>(std::clamp<double>(want, kDefaultLSetupFrequency, 100000));
  if (msbp == lsetup_frequency_) return;
  if (ARKStepSetLSetupFrequency(mem_, msbp) == ARK_SUCCESS) lsetup_frequency_ = msbp;
}

void NewtonLinearSolver::record_factorisation(double seconds) {
  factor_seconds_ += seconds;
  realtype g = 0;
  if (ARKStepGetCurrentGamma(mem_, &g) == ARK_SUCCESS) setup_gamma_ = g;
}

// ---- the Jacobian and its pattern ---------------------------------------------------------

void NewtonLinearSolver::load_pattern() {
  const CsrMatrix& P = sys_.jacobian_pattern();
  const Index n = n_;
  if (P.rows != n || P.cols != n || P.row_ptr.size() != static_cast<std::size_t>(n + 1) ||
      P.col.size() != static_cast<std::size_t>(P.nnz()))
    throw Error("OdeSystem::jacobian_pattern: inconsistent CSR pattern (rows " +
                std::to_string(P.rows) + ", cols " + std::to_string(P.cols) + ", size " +
                std::to_string(n) + ")");
  diag_pos_.assign(n, -1);
  for (Index i = 0; i < n; ++i) {
    for (Index k = P.row_ptr[i]; k < P.row_ptr[i + 1]; ++k) {
      if (P.col[k] < 0 || P.col[k] >= n || (k > P.row_ptr[i] && P.col[k] <= P.col[k - 1]))
        throw Error("OdeSystem::jacobian_pattern: row " + std::to_string(i) +
                    " has unsorted or out-of-range columns");
      if (P.col[k] == i) diag_pos_[i] = k;
    }
    // A missing diagonal would make SUNMatScaleAddI insert it, silently changing the pattern
    // KLU analysed.
    if (diag_pos_[i] < 0)
      throw Error("OdeSystem::jacobian_pattern: row " + std::to_string(i) + " lacks its diagonal");
  }
  J_.rows = P.rows;
  J_.cols = P.cols;
  J_.row_ptr = P.row_ptr;
  J_.col = P.col;
  J_.val.assign(P.nnz(), 0.0);
  have_J_ = false;
  pattern_version_ = sys_.pattern_version();
}

void NewtonLinearSolver::evaluate_jacobian(Real t, const Real* y) {
  sys_.jacobian_implicit(t, y, J_);
  if (J_.val.size() != static_cast<std::size_t>(J_.nnz()))
    throw Error("OdeSystem::jacobian_implicit resized the Jacobian values (" +
                std::to_string(J_.val.size()) + " != nnz " + std::to_string(J_.nnz()) + ")");
  have_J_ = true;
}

// Writes the whole pattern: ARKODE's SUNMatZero clears the index pointers before each
// Jacobian evaluation, and KLU's symbolic analysis depends on it being the same each time.
void NewtonLinearSolver::write_pattern(SUNMatrix M) const {
  const sunindextype nnz = J_.nnz();
  if (SM_NNZ_S(M) < nnz && SUNSparseMatrix_Reallocate(M, nnz) != 0)
    throw NumericalError("SUNSparseMatrix_Reallocate failed for nnz = " + std::to_string(nnz));
  sunindextype* rp = SM_INDEXPTRS_S(M);
  sunindextype* ci = SM_INDEXVALS_S(M);
  for (Index i = 0; i <= n_; ++i) rp[i] = J_.row_ptr[i];
  for (Index k = 0; k < nnz; ++k) ci[k] = J_.col[k];
}

void NewtonLinearSolver::reinit_linear_algebra() {
  if (!klu_) return;  // the system's own preconditioner tracks its pattern itself
  const sunindextype nnz = J_.nnz();
  if (SUNLinSol_KLUReInit(klu_.get(), A_.get(), nnz, SUNKLU_REINIT_FULL) != 0)
    throw NumericalError("SUNLinSol_KLUReInit failed after a Jacobian pattern change");
  use_amd(klu_.get());
  write_pattern(A_.get());
}

bool NewtonLinearSolver::refresh_pattern() {
  if (!choice_.need_J || sys_.pattern_version() == pattern_version_) return false;
  // New neighbours: KLU must redo its symbolic analysis, and ARKODE must forget the saved
  // Jacobian, or the old analysis is silently reused on the new pattern.
  load_pattern();
  reinit_linear_algebra();
  ++pattern_resets_;
  return true;
}

// ---- SUNDIALS callbacks -------------------------------------------------------------------

NewtonLinearSolver& NewtonLinearSolver::from(void* user_data) {
  return *static_cast<ArkodeStepper*>(user_data)->linear_solver();
}

int NewtonLinearSolver::jacobian_cb(realtype t, N_Vector y, N_Vector, SUNMatrix Jac, void* data,
                                    N_Vector, N_Vector, N_Vector) {
  NewtonLinearSolver& d = from(data);
  return d.stepper_.guarded([&] {
    d.evaluate_jacobian(t, N_VGetArrayPointer(y));
    d.write_pattern(Jac);
    std::copy(d.J_.val.begin(), d.J_.val.end(), SM_DATA_S(Jac));
  });
}

// gmres preconditioner: P = I - gamma J, factored by KLU. J is re-evaluated only when ARKODE
// says the saved one is bad (jok false); otherwise a gamma change is a numeric refactorisation.
int NewtonLinearSolver::prec_setup_cb(realtype t, N_Vector y, N_Vector, booleantype jok,
                                      booleantype* jcur, realtype gamma, void* data) {
  NewtonLinearSolver& d = from(data);
  int flag = 0;
  int r = d.stepper_.guarded([&] {
    if (!jok || !d.have_J_) {
      d.evaluate_jacobian(t, N_VGetArrayPointer(y));
      ++d.own_jac_evals_;
      *jcur = SUNTRUE;
    } else {
      *jcur = SUNFALSE;
    }
    SUNMatrix P = d.A_.get();
    d.write_pattern(P);
    Real* pv = SM_DATA_S(P);
    for (Index k = 0; k < d.J_.nnz(); ++k) pv[k] = -gamma * d.J_.val[k];
    for (Index i = 0; i < d.n_; ++i) pv[d.diag_pos_[i]] += 1.0;
    Timer timer;
    flag = SUNLinSolSetup(d.klu_.get(), P);
    d.factor_seconds_ += timer.seconds();
    d.setup_gamma_ = gamma;
  });
  if (r != 0) return r;
  if (flag != 0) {
    d.stepper_.set_arkode_message("KLU factorisation of the preconditioner failed (flag " +
                                  std::to_string(flag) + ")");
    return flag > 0 ? 1 : -1;
  }
  return 0;
}

int NewtonLinearSolver::prec_solve_cb(realtype, N_Vector, N_Vector, N_Vector r, N_Vector z,
                                      realtype, realtype, int, void* data) {
  NewtonLinearSolver& d = from(data);
  Timer timer;
  int flag = SUNLinSolSolve(d.klu_.get(), d.A_.get(), z, r, 0.0);
  d.prec_solve_seconds_ += timer.seconds();
  return flag == 0 ? 0 : (flag > 0 ? 1 : -1);
}

// The system's own preconditioner: rebuilt for the current gamma at every setup (it is cheap);
// no Jacobian is evaluated, so ARKODE is told the "Jacobian" data is current.
int NewtonLinearSolver::own_prec_setup_cb(realtype t, N_Vector y, N_Vector, booleantype,
                                          booleantype* jcur, realtype gamma, void* data) {
  NewtonLinearSolver& d = from(data);
  *jcur = SUNTRUE;
  return d.stepper_.guarded([&] {
    Timer timer;
    d.sys_.preconditioner_setup(t, N_VGetArrayPointer(y), gamma);
    d.factor_seconds_ += timer.seconds();
    ++d.own_setups_;
    d.setup_gamma_ = gamma;
  });
}

int NewtonLinearSolver::own_prec_solve_cb(realtype, N_Vector, N_Vector, N_Vector r, N_Vector z,
                                          realtype, realtype, int, void* data) {
  NewtonLinearSolver& d = from(data);
  return d.stepper_.guarded([&] {
    Timer timer;
    d.sys_.preconditioner_solve(N_VGetArrayPointer(r), N_VGetArrayPointer(z));
    d.prec_solve_seconds_ += timer.seconds();
  });
}

// J v by a difference quotient in the first implicit_unknowns() entries of y only (the others,
// positions and volumes of a moving cloud, have f_I = 0 and stay at their stage values, so the
// geometry of f_I(y + sigma v) is the stage's own). fy = f_I(t, y), from ARKODE.
int NewtonLinearSolver::jtimes_partial_cb(N_Vector v, N_Vector Jv, realtype t, N_Vector y,
                                          N_Vector fy, void* data, N_Vector tmp) {
  NewtonLinearSolver& d = from(data);
  return d.stepper_.guarded([&] {
    const Index n = d.n_, m = d.sys_.implicit_unknowns();
    const Real* vv = N_VGetArrayPointer(v);
    const Real* yy = N_VGetArrayPointer(y);
    const Real* f0 = N_VGetArrayPointer(fy);
    Real* yp = N_VGetArrayPointer(tmp);
    Real* out = N_VGetArrayPointer(Jv);
    double vn = 0, yn = 0;
    for (Index k = 0; k < m; ++k) {
      vn += vv[k] * vv[k];
      yn += yy[k] * yy[k];
    }
    if (!(vn > 0)) {
      std::fill(out, out + n, 0.0);
      return;
    }
    const double sigma = std::sqrt(std::numeric_limits<double>::epsilon()) *
                         std::max(std::sqrt(yn), 1.0) / std::sqrt(vn);
    for (Index k = 0; k < n; ++k) yp[k] = k < m ? yy[k] + sigma * vv[k] : yy[k];
    d.sys_.rhs_implicit(t, yp, out);
    ++d.jtimes_rhs_evals_;
    for (Index k = 0; k < n; ++k) out[k] = k < m ? (out[k] - f0[k]) / sigma : 0.0;
  });
}

// J v with the assembled Jacobian of the last evaluation (exact for f_I linear in y).
int NewtonLinearSolver::jtimes_cb(N_Vector v, N_Vector Jv, realtype t, N_Vector y, N_Vector,
                                  void* data, N_Vector) {
  NewtonLinearSolver& d = from(data);
  return d.stepper_.guarded([&] {
    if (!d.have_J_) {
      d.evaluate_jacobian(t, N_VGetArrayPointer(y));
      ++d.own_jac_evals_;
    }
    const Real* vv = N_VGetArrayPointer(v);
    Real* out = N_VGetArrayPointer(Jv);
    const CsrMatrix& J = d.J_;
    for (Index i = 0; i < d.n_; ++i) {
      Real s = 0;
      for (Index k = J.row_ptr[i]; k < J.row_ptr[i + 1]; ++k) s += J.val[k] * vv[J.col[k]];
      out[i] = s;
    }
  });
}

// ---- output -------------------------------------------------------------------------------

void NewtonLinearSolver::add_stats(IntegratorStats& s) const {
  ARKStepGetNumLinSolvSetups(mem_, &s.linear_setups);
  if (choice_.gmres) {
    ARKStepGetNumLinIters(mem_, &s.linear_iters);
    ARKStepGetNumPrecEvals(mem_, &s.prec_evals);
    ARKStepGetNumPrecSolves(mem_, &s.prec_solves);
    s.jac_evals = own_jac_evals_;
  } else {
    ARKStepGetNumJacEvals(mem_, &s.jac_evals);
  }
  s.rhs_implicit_evals += jtimes_rhs_evals_;
  s.jacobian_nnz = J_.nnz();
  if (klu_)
    if (const sun_klu_symbolic* sym = SUNLinSol_KLUGetSymbolic(klu_.get()))
      s.analysed_nnz = sym->nz;
  s.pattern_resets = pattern_resets_;
  s.factor_seconds = factor_seconds_;
  s.prec_solve_seconds = prec_solve_seconds_;
}

void NewtonLinearSolver::describe(std::ostream& o) const {
  if (choice_.gmres)
    o << " linear_solver=gmres(SPGMR krylov_dim=" << set_.krylov_dim
      << " jtimes=" << to_string(set_.jtimes)
      << (choice_.own_prec ? " prec=diffusion(the system's own)" : " prec=KLU(AMD) of I-gamma*J")
      << ")";
  else
    o << " linear_solver=direct(KLU AMD)";
  if (choice_.auto_lu_per_row > 0)
    o << " (auto: estimated nnz(L+U)/row " << fmt(choice_.auto_lu_per_row) << ", threshold "
      << fmt(kAutoMaxLuPerRow) << ")";
  if (policy_.adaptive_frequency)
    o << " lsetup_frequency=auto(" << lsetup_frequency_ << " now, setups ~"
      << fmt(kOwnPrecSetupShare) << " of the run)";
  else
    o << " lsetup_frequency=" << policy_.lsetup_frequency;
  o << " max_steps_between_jac=" << policy_.max_steps_between_jac
    << " delta_gamma_max=" << fmt(policy_.delta_gamma_max) << " jacobian_nnz=" << J_.nnz();
}

}  // namespace stepping
}  // namespace mlsale
