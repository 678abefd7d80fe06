// The only translation unit that sees SUNDIALS. Every SUNDIALS handle lives in an RAII holder;
// no C++ exception crosses a SUNDIALS callback (they are caught, stored and rethrown after the
// ARKODE call returns).
#include "time/integrator.hpp"

#include <arkode/arkode.h>
#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <klu.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_sparse.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <utility>

#include "core/errors.hpp"
#include "core/timer.hpp"

namespace mlsale {
namespace {

// ---- RAII holders -------------------------------------------------------------------------

struct ContextHolder {
  SUNContext ctx = nullptr;
  ContextHolder() {
    if (SUNContext_Create(nullptr, &ctx) != 0 || !ctx)
      throw NumericalError("SUNContext_Create failed");
  }
  ~ContextHolder() {
    if (ctx) SUNContext_Free(&ctx);
  }
  ContextHolder(const ContextHolder&) = delete;
  ContextHolder& operator=(const ContextHolder&) = delete;
};

struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct SolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct NonlinDeleter {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
using VectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter>;
using MatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using SolverPtr = std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SolverDeleter>;
using NonlinPtr = std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinDeleter>;

// ARKStep and ERKStep memories are both void*, freed by different functions.
class StepperMem {
 public:
  StepperMem() = default;
  StepperMem(void* mem, bool ark) : mem_(mem), ark_(ark) {}
  ~StepperMem() { release(); }
  StepperMem(const StepperMem&) = delete;
  StepperMem& operator=(const StepperMem&) = delete;
  StepperMem& operator=(StepperMem&& o) noexcept {
    release();
    mem_ = o.mem_;
    ark_ = o.ark_;
    o.mem_ = nullptr;
    return *this;
  }
  void* get() const { return mem_; }

 private:
  void release() {
    if (!mem_) return;
    if (ark_)
      ARKStepFree(&mem_);
    else
      ERKStepFree(&mem_);
    mem_ = nullptr;
  }
  void* mem_ = nullptr;
  bool ark_ = false;
};

// ---- Table names --------------------------------------------------------------------------
// Validated here rather than by ARKODE, whose name lookup prints to stderr before failing.

const char* const kErkNames[] = {
    "ARKODE_HEUN_EULER_2_1_2",     "ARKODE_BOGACKI_SHAMPINE_4_2_3", "ARKODE_ARK324L2SA_ERK_4_2_3",
    "ARKODE_ZONNEVELD_5_3_4",      "ARKODE_ARK436L2SA_ERK_6_3_4",   "ARKODE_SAYFY_ABURUB_6_3_4",
    "ARKODE_CASH_KARP_6_4_5",      "ARKODE_FEHLBERG_6_4_5",         "ARKODE_DORMAND_PRINCE_7_4_5",
    "ARKODE_ARK548L2SA_ERK_8_4_5", "ARKODE_VERNER_8_5_6",           "ARKODE_FEHLBERG_13_7_8",
    "ARKODE_KNOTH_WOLKE_3_3",      "ARKODE_ARK437L2SA_ERK_7_3_4",   "ARKODE_ARK548L2SAb_ERK_8_4_5"};

// IMEX families: ERK and DIRK halves must come from the same pair (same abscissae).
struct ImexPair {
  const char* stem;
  const char* erk;
  const char* dirk;
};
// GKC21 is built here (gkc21_tables); the others are ARKODE's own.
constexpr const char* kGkc21Dirk = "GKC21_DIRK_3_1_2";
const ImexPair kImexPairs[] = {
    {"GKC21", "GKC21_ERK_3_1_2", kGkc21Dirk},
    {"ARKODE_ARK324L2SA", "ARKODE_ARK324L2SA_ERK_4_2_3", "ARKODE_ARK324L2SA_DIRK_4_2_3"},
    {"ARKODE_ARK436L2SA", "ARKODE_ARK436L2SA_ERK_6_3_4", "ARKODE_ARK436L2SA_DIRK_6_3_4"},
    {"ARKODE_ARK437L2SA", "ARKODE_ARK437L2SA_ERK_7_3_4", "ARKODE_ARK437L2SA_DIRK_7_3_4"},
    {"ARKODE_ARK548L2SA", "ARKODE_ARK548L2SA_ERK_8_4_5", "ARKODE_ARK548L2SA_DIRK_8_4_5"},
    {"ARKODE_ARK548L2SAb", "ARKODE_ARK548L2SAb_ERK_8_4_5", "ARKODE_ARK548L2SAb_DIRK_8_4_5"}};

std::string explicit_table(const IntegratorSettings& s) {
  if (!s.table.empty()) {
    for (const char* n : kErkNames)
      if (s.table == n) return s.table;
    std::string known;
    for (const char* n : kErkNames) known += std::string(known.empty() ? "" : ", ") + n;
    throw ConfigError("integrator.table: unknown explicit ARKODE table '" + s.table +
                      "' (known: " + known + ")");
  }
  switch (s.order) {
    case 2:
      return "ARKODE_HEUN_EULER_2_1_2";
    case 3:
      return "ARKODE_BOGACKI_SHAMPINE_4_2_3";
    case 4:
      return "ARKODE_ZONNEVELD_5_3_4";
    case 5:
      return "ARKODE_DORMAND_PRINCE_7_4_5";
    default:
      throw ConfigError("integrator.order = " + std::to_string(s.order) +
                        " is not available for method = explicit (use 2, 3, 4 or 5)");
  }
}

ImexPair imex_tables(const IntegratorSettings& s) {
  if (!s.table.empty()) {
    for (const ImexPair& p : kImexPairs) {
      if (s.table == p.stem || s.table == std::string(p.erk) + "+" + p.dirk) return p;
    }
    std::string known;
    for (const ImexPair& p : kImexPairs)
      known +=
          std::string(known.empty() ? "" : ", ") + p.stem + " (= " + p.erk + "+" + p.dirk + ")";
    throw ConfigError("integrator.table: unknown IMEX ARKODE table pair '" + s.table +
                      "' (known: " + known + ")");
  }
  switch (s.order) {
    case 2:
      return kImexPairs[0];
    case 3:
      return kImexPairs[1];
    case 4:
      return kImexPairs[2];
    case 5:
      return kImexPairs[4];
    default:
      throw ConfigError("integrator.order = " + std::to_string(s.order) +
                        " is not available for method = imex (use 2, 3, 4 or 5)");
  }
}

// The second-order IMEX pair of Giraldo, Kelly & Constantinescu (2013, SIAM J. Sci. Comput. 35,
// B1162), "ARK2": three stages, the first explicit, the DIRK half an L-stable ESDIRK, so two
// implicit solves a step against ARK324's three; first-order embedding. SUNDIALS has it from
// 6.6 on (ARKODE_ARK2_*, later GKC21); 6.4 does not, so the tables are built here. With
// g = 1 - 1/sqrt2, d = 1/(2 sqrt2), a = (3 + 2 sqrt2)/6, e = (4 - sqrt2)/8, c = (0, 2g, 1):
//   ERK:  A21 = 2g, A31 = 1 - a, A32 = a;      DIRK: A21 = A22 = g, A31 = A32 = d, A33 = g;
//   both: b = (d, d, g), embedding (e, e, d).
using TablePtr = std::unique_ptr<ARKodeButcherTableMem, decltype(&ARKodeButcherTable_Free)>;
std::pair<TablePtr, TablePtr> gkc21_tables() {
  const realtype r2 = std::sqrt(2.0), g = 1 - 1 / r2, d = 1 / (2 * r2), a = (3 + 2 * r2) / 6,
                 e = (4 - r2) / 8;
  realtype c[3] = {0, 2 * g, 1}, b[3] = {d, d, g}, emb[3] = {e, e, d};
  realtype Ae[9] = {0, 0, 0, 2 * g, 0, 0, 1 - a, a, 0};
  realtype Ai[9] = {0, 0, 0, g, g, 0, d, d, g};
  TablePtr bi(ARKodeButcherTable_Create(3, 2, 1, c, Ai, b, emb), &ARKodeButcherTable_Free);
  TablePtr be(ARKodeButcherTable_Create(3, 2, 1, c, Ae, b, emb), &ARKodeButcherTable_Free);
  if (!bi || !be) throw NumericalError("ARKodeButcherTable_Create failed");
  return {std::move(bi), std::move(be)};
}

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

// ARKODE multiplies the stability function's value by this fraction (it refuses values >= 1),
// so the function returns cap / kCflFraction to make the step cap exactly cfl_safety * dt.
constexpr Real kCflFraction = 0.5;

// Consecutive NumericalErrors from the system that are reported to ARKODE as recoverable
// (step cut) before we report them as unrecoverable and stop.
constexpr int kMaxRecoverableFailures = 8;

// Defaults for the setup policy (ARKODE's values). A setup (refactorisation) happens every 20
// steps, when gamma = h a_ii moved by more than 20% since the last one, or after a Newton
// failure; ARKODE's step-size hysteresis (keep h unless it may grow by 1.5x) keeps the gamma
// test rare. A stale-gamma factorisation is still a good Newton matrix (ARKODE rescales the
// correction by 2/(1 + gamma/gamma_old)) provided the Newton test does not trust an old
// convergence rate: see newton_conv_test_cb. On the heat test, dgmax 0.5 gave the same number
// of setups as 0.2 but more Newton failures.
constexpr int kDefaultLSetupFrequency = 20;
constexpr int kDefaultStepsBetweenJac = 50;
constexpr Real kDefaultDeltaGammaMax = 0.2;
// The system's own preconditioner with the default setup policy: refreshed so that setups
// take about a tenth of the run (at least every kDefaultLSetupFrequency steps), and a gamma
// off by up to a factor 2 is kept: GMRES applies the current gamma exactly, and the
// preconditioned spectrum (1 + gamma lambda)/(1 + gamma_P lambda) stays within [1/2, 2].
constexpr double kOwnPrecSetupShare = 0.1;
constexpr Real kOwnPrecDeltaGammaMax = 1.0;

}  // namespace

// linear_solver = auto (docs/viscous.md): KLU on the exact Jacobian while its factors stay
// small, GMRES with the system's diffusion preconditioner otherwise. The measure is AMD's
// estimate of nnz(L + U) per unknown from a symbolic analysis of the Jacobian's pattern;
// above kAutoDirectMaxUnknowns the pattern is not even built.
constexpr Index kAutoDirectMaxUnknowns = 20000;
constexpr double kAutoMaxLuPerRow = 250;

std::string auto_linear_solver(const OdeSystem& sys, const IntegratorSettings& set,
                               double* lu_per_row) {
  if (lu_per_row) *lu_per_row = 0;
  if (!sys.has_preconditioner() || set.preconditioner == "jacobian") return "direct";
  if (!sys.has_jacobian()) return "gmres";
  if (sys.size() > kAutoDirectMaxUnknowns) return "gmres";
  const double per_row = sys.estimated_direct_lu_nnz() / static_cast<double>(sys.size());
  if (lu_per_row) *lu_per_row = per_row;
  return per_row > kAutoMaxLuPerRow ? "gmres" : "direct";
}

// ---- Implementation -----------------------------------------------------------------------

struct Integrator::Impl {
  OdeSystem& sys;
  IntegratorSettings set;
  Index n = 0;
  bool imex = false;          // ARKStep with implicit f_I
  bool explicit_sum = false;  // ERKStep on f_E + f_I
  bool gmres = false;
  bool own_prec = false;  // gmres with the system's preconditioner
  bool need_J = false;    // the assembled Jacobian is used (direct, jacobian prec, assembled J v)
  long jtimes_rhs_evals = 0;  // f_I evaluations of jtimes_partial_cb
  std::string erk_name, dirk_name;

  Real t = 0;
  std::vector<Real> y;    // the state; y_nv wraps its storage (never resized)
  std::vector<Real> tmp;  // f_I scratch for explicit_sum
  const volatile std::sig_atomic_t* stop_flag = nullptr;  // set_stop_flag

  // Declaration order is destruction order reversed: the stepper memory goes first, the
  // context last.
  ContextHolder context;
  VectorPtr y_nv;
  MatrixPtr A;    // direct: ARKODE's I - gamma J; gmres: our preconditioner P
  SolverPtr klu;  // KLU on A (direct solve or preconditioner)
  SolverPtr ls;   // what ARKODE sees: timed KLU wrapper, or SPGMR
  NonlinPtr nls;  // Newton, with our convergence test
  StepperMem mem;

  // Jacobian of f_I in the system's CSR form, and where each row's diagonal sits.
  CsrMatrix J;
  std::vector<Index> diag_pos;
  bool have_J = false;
  std::uint64_t pattern_version = 0;

  // Callback failure state.
  std::exception_ptr pending;
  std::string system_message;  // last NumericalError text from the system in this step
  std::string ark_message;     // last error text ARKODE reported
  int consecutive_failures = 0;

  // Counters ARKODE does not keep.
  long own_jac_evals = 0;
  long pattern_resets = 0;
  long resets = 0;
  double max_dt = 0;
  double wall_seconds = 0;
  double factor_seconds = 0;
  double prec_solve_seconds = 0;
  double step_seconds = 0;  // inside ARKStepEvolve / ERKStepEvolve
  long own_setups = 0;
  int lsetup_frequency = 0;  // the value ARKODE has now
  bool first_step_capped = false;

  // Newton convergence-rate estimate (see newton_conv_test_cb) and the gamma of the matrix
  // the current factorisation / preconditioner was built with.
  Real crate = 1;
  Real delp = 0;
  Real setup_gamma = 0;
  void record_setup_gamma() {
    realtype g = 0;
    if (ARKStepGetCurrentGamma(mem.get(), &g) == ARK_SUCCESS) setup_gamma = g;
  }

  Impl(OdeSystem& s, Real t0, std::vector<Real> y0, const IntegratorSettings& st)
      : sys(s), set(st), t(t0), y(std::move(y0)) {}

  // ---- callback plumbing ----
  template <class F>
  int guarded(F&& f) {
    try {
      f();
      return 0;
    } catch (const NumericalError& e) {
      // A cut step may avoid the unphysical state; give ARKODE a few tries.
      system_message = e.what();
      ++consecutive_failures;
      return consecutive_failures > kMaxRecoverableFailures ? -1 : 1;
    } catch (...) {
      pending = std::current_exception();
      return -1;
    }
  }

  void check_sizes(const char* what) const {
    if (J.val.size() != static_cast<std::size_t>(J.nnz()))
      throw Error(std::string("OdeSystem::") + what + " resized the Jacobian values (" +
                  std::to_string(J.val.size()) + " != nnz " + std::to_string(J.nnz()) + ")");
  }

  void load_pattern() {
    const CsrMatrix& P = sys.jacobian_pattern();
    if (P.rows != n || P.cols != n || P.row_ptr.size() != static_cast<std::size_t>(n + 1) ||
        P.col.size() != static_cast<std::size_t>(P.nnz()))
      throw Error("OdeSystem::jacobian_pattern: inconsistent CSR pattern (rows " +
                  std::to_string(P.rows) + ", cols " + std::to_string(P.cols) + ", size " +
                  std::to_string(n) + ")");
    diag_pos.assign(n, -1);
    for (Index i = 0; i < n; ++i) {
      for (Index k = P.row_ptr[i]; k < P.row_ptr[i + 1]; ++k) {
        if (P.col[k] < 0 || P.col[k] >= n || (k > P.row_ptr[i] && P.col[k] <= P.col[k - 1]))
          throw Error("OdeSystem::jacobian_pattern: row " + std::to_string(i) +
                      " has unsorted or out-of-range columns");
        if (P.col[k] == i) diag_pos[i] = k;
      }
      // A missing diagonal would make SUNMatScaleAddI insert it, silently changing the pattern
      // KLU analysed.
      if (diag_pos[i] < 0)
        throw Error("OdeSystem::jacobian_pattern: row " + std::to_string(i) +
                    " lacks its diagonal");
    }
    J.rows = P.rows;
    J.cols = P.cols;
    J.row_ptr = P.row_ptr;
    J.col = P.col;
    J.val.assign(P.nnz(), 0.0);
    have_J = false;
    pattern_version = sys.pattern_version();
  }

  void evaluate_jacobian(Real tt, const Real* yy) {
    sys.jacobian_implicit(tt, yy, J);
    check_sizes("jacobian_implicit");
    have_J = true;
  }

  // Writes the whole pattern: ARKODE's SUNMatZero clears the index pointers before each
  // Jacobian evaluation, and KLU's symbolic analysis depends on it being the same each time.
  void write_pattern(SUNMatrix M) {
    const sunindextype nnz = J.nnz();
    if (SM_NNZ_S(M) < nnz && SUNSparseMatrix_Reallocate(M, nnz) != 0)
      throw NumericalError("SUNSparseMatrix_Reallocate failed for nnz = " + std::to_string(nnz));
    sunindextype* rp = SM_INDEXPTRS_S(M);
    sunindextype* ci = SM_INDEXVALS_S(M);
    for (Index i = 0; i <= n; ++i) rp[i] = J.row_ptr[i];
    for (Index k = 0; k < nnz; ++k) ci[k] = J.col[k];
  }

  void use_amd(SUNLinearSolver s) {
    // COLAMD (SUNDIALS' default) gave 2x more fill than AMD on our matrices.
    SUNLinSol_KLUGetCommon(s)->ordering = 0;
  }

  void reinit_linear_algebra() {
    if (!klu) return;  // the system's own preconditioner tracks its pattern itself
    const sunindextype nnz = J.nnz();
    if (SUNLinSol_KLUReInit(klu.get(), A.get(), nnz, SUNKLU_REINIT_FULL) != 0)
      throw NumericalError("SUNLinSol_KLUReInit failed after a Jacobian pattern change");
    use_amd(klu.get());
    write_pattern(A.get());
  }

  double auto_lu_per_row = 0;  // the estimate the linear_solver = auto choice was made on
  void choose_linear_solver() {
    set.linear_solver = auto_linear_solver(sys, set, &auto_lu_per_row);
  }

  // Default policy for the system's own preconditioner: setups every
  // max(kDefaultLSetupFrequency, setup time / (kOwnPrecSetupShare * step time)) steps.
  void adapt_setup_frequency() {
    const long steps = num_steps();
    if (own_setups == 0 || steps == 0) return;
    const double setup = factor_seconds / static_cast<double>(own_setups);
    const double step = std::max(step_seconds - factor_seconds, 1e-9) / static_cast<double>(steps);
    const double want = std::ceil(setup / (kOwnPrecSetupShare * step));
    const int msbp = static_cast<int>(std::clamp<double>(want, kDefaultLSetupFrequency, 100000));
    if (msbp == lsetup_frequency) return;
    if (ARKStepSetLSetupFrequency(mem.get(), msbp) == ARK_SUCCESS) lsetup_frequency = msbp;
  }

  // ---- setup ----
  void create();
  void configure_common(void* m);
  void after_step();
  void do_reset();
  [[noreturn]] void fail(int flag);
  void rethrow_pending() {
    if (pending) {
      std::exception_ptr p = pending;
      pending = nullptr;
      std::rethrow_exception(p);
    }
  }
  void set_stop_time(Real tout) {
    int r = imex ? ARKStepSetStopTime(mem.get(), tout) : ERKStepSetStopTime(mem.get(), tout);
    if (r != ARK_SUCCESS) fail(r);
  }
  long num_steps() const {
    long ns = 0;
    if (imex)
      ARKStepGetNumSteps(mem.get(), &ns);
    else
      ERKStepGetNumSteps(mem.get(), &ns);
    return ns;
  }
};

namespace {

using Impl = Integrator::Impl;

// ---- SUNDIALS callbacks -------------------------------------------------------------------

int rhs_explicit_cb(realtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* d = static_cast<Impl*>(data);
  return d->guarded([&] { d->sys.rhs_explicit(t, NV_DATA_S(y), NV_DATA_S(ydot)); });
}

int rhs_implicit_cb(realtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* d = static_cast<Impl*>(data);
  return d->guarded([&] { d->sys.rhs_implicit(t, NV_DATA_S(y), NV_DATA_S(ydot)); });
}

// method = explicit on a system with an implicit part: one ERK right-hand side f_E + f_I.
int rhs_sum_cb(realtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* d = static_cast<Impl*>(data);
  return d->guarded([&] {
    Real* out = NV_DATA_S(ydot);
    d->sys.rhs_explicit(t, NV_DATA_S(y), out);
    d->sys.rhs_implicit(t, NV_DATA_S(y), d->tmp.data());
    for (Index i = 0; i < d->n; ++i) out[i] += d->tmp[i];
  });
}

int stability_cb(N_Vector y, realtype t, realtype* hstab, void* data) {
  auto* d = static_cast<Impl*>(data);
  return d->guarded([&] {
    Real dt = d->sys.explicit_stable_dt(t, NV_DATA_S(y));
    // A non-positive value tells ARKODE there is no stability limit.
    *hstab = (std::isfinite(dt) && dt > 0) ? d->set.cfl_safety * dt / kCflFraction : -1.0;
  });
}

int jacobian_cb(realtype t, N_Vector y, N_Vector, SUNMatrix Jac, void* data, N_Vector, N_Vector,
                N_Vector) {
  auto* d = static_cast<Impl*>(data);
  return d->guarded([&] {
    d->evaluate_jacobian(t, NV_DATA_S(y));
    d->write_pattern(Jac);
    std::copy(d->J.val.begin(), d->J.val.end(), SM_DATA_S(Jac));
  });
}

// gmres preconditioner: P = I - gamma J, factored by KLU. J is re-evaluated only when ARKODE
// says the saved one is bad (jok false); otherwise a gamma change is a numeric refactorisation.
int prec_setup_cb(realtype t, N_Vector y, N_Vector, booleantype jok, booleantype* jcur,
                  realtype gamma, void* data) {
  auto* d = static_cast<Impl*>(data);
  int flag = 0;
  int r = d->guarded([&] {
    if (!jok || !d->have_J) {
      d->evaluate_jacobian(t, NV_DATA_S(y));
      ++d->own_jac_evals;
      *jcur = SUNTRUE;
    } else {
      *jcur = SUNFALSE;
    }
    SUNMatrix P = d->A.get();
    d->write_pattern(P);
    Real* pv = SM_DATA_S(P);
    for (Index k = 0; k < d->J.nnz(); ++k) pv[k] = -gamma * d->J.val[k];
    for (Index i = 0; i < d->n; ++i) pv[d->diag_pos[i]] += 1.0;
    Timer timer;
    flag = SUNLinSolSetup(d->klu.get(), P);
    d->factor_seconds += timer.seconds();
    d->setup_gamma = gamma;
  });
  if (r != 0) return r;
  if (flag != 0) {
    d->ark_message =
        "KLU factorisation of the preconditioner failed (flag " + std::to_string(flag) + ")";
    return flag > 0 ? 1 : -1;
  }
  return 0;
}

int prec_solve_cb(realtype, N_Vector, N_Vector, N_Vector r, N_Vector z, realtype, realtype, int,
                  void* data) {
  auto* d = static_cast<Impl*>(data);
  Timer timer;
  int flag = SUNLinSolSolve(d->klu.get(), d->A.get(), z, r, 0.0);
  d->prec_solve_seconds += timer.seconds();
  return flag == 0 ? 0 : (flag > 0 ? 1 : -1);
}

// The system's own preconditioner: rebuilt for the current gamma at every setup (it is cheap);
// no Jacobian is evaluated, so ARKODE is told the "Jacobian" data is current.
int own_prec_setup_cb(realtype t, N_Vector y, N_Vector, booleantype, booleantype* jcur,
                      realtype gamma, void* data) {
  auto* d = static_cast<Impl*>(data);
  *jcur = SUNTRUE;
  return d->guarded([&] {
    Timer timer;
    d->sys.preconditioner_setup(t, NV_DATA_S(y), gamma);
    d->factor_seconds += timer.seconds();
    ++d->own_setups;
    d->setup_gamma = gamma;
  });
}

int own_prec_solve_cb(realtype, N_Vector, N_Vector, N_Vector r, N_Vector z, realtype, realtype, int,
                      void* data) {
  auto* d = static_cast<Impl*>(data);
  return d->guarded([&] {
    Timer timer;
    d->sys.preconditioner_solve(NV_DATA_S(r), NV_DATA_S(z));
    d->prec_solve_seconds += timer.seconds();
  });
}

// J v by a difference quotient in the first implicit_unknowns() entries of y only (the others,
// positions and volumes of a moving cloud, have f_I = 0 and stay at their stage values, so the
// geometry of f_I(y + sigma v) is the stage's own). fy = f_I(t, y), from ARKODE.
int jtimes_partial_cb(N_Vector v, N_Vector Jv, realtype t, N_Vector y, N_Vector fy, void* data,
                      N_Vector tmp) {
  auto* d = static_cast<Impl*>(data);
  return d->guarded([&] {
    const Index m = d->sys.implicit_unknowns();
    const Real* vv = NV_DATA_S(v);
    const Real* yy = NV_DATA_S(y);
    const Real* f0 = NV_DATA_S(fy);
    Real* yp = NV_DATA_S(tmp);
    Real* out = NV_DATA_S(Jv);
    double vn = 0, yn = 0;
    for (Index k = 0; k < m; ++k) {
      vn += vv[k] * vv[k];
      yn += yy[k] * yy[k];
    }
    if (!(vn > 0)) {
      std::fill(out, out + d->n, 0.0);
      return;
    }
    const double sigma = std::sqrt(std::numeric_limits<double>::epsilon()) *
                         std::max(std::sqrt(yn), 1.0) / std::sqrt(vn);
    for (Index k = 0; k < d->n; ++k) yp[k] = k < m ? yy[k] + sigma * vv[k] : yy[k];
    d->sys.rhs_implicit(t, yp, out);
    ++d->jtimes_rhs_evals;
    for (Index k = 0; k < d->n; ++k) out[k] = k < m ? (out[k] - f0[k]) / sigma : 0.0;
  });
}

// J v with the assembled Jacobian of the last evaluation (exact for f_I linear in y).
int jtimes_cb(N_Vector v, N_Vector Jv, realtype t, N_Vector y, N_Vector, void* data, N_Vector) {
  auto* d = static_cast<Impl*>(data);
  return d->guarded([&] {
    if (!d->have_J) {
      d->evaluate_jacobian(t, NV_DATA_S(y));
      ++d->own_jac_evals;
    }
    const Real* vv = NV_DATA_S(v);
    Real* out = NV_DATA_S(Jv);
    const CsrMatrix& J = d->J;
    for (Index i = 0; i < d->n; ++i) {
      Real s = 0;
      for (Index k = J.row_ptr[i]; k < J.row_ptr[i + 1]; ++k) s += J.val[k] * vv[J.col[k]];
      out[i] = s;
    }
  });
}

// ARKODE's own test carries the convergence-rate estimate from one stage (and step) into the
// next. After a fast first solve (a linear f_I converges in one iteration) that estimate is
// tiny, and every later stage solved with a stale-gamma factorisation was accepted after a
// single inaccurate iteration: with setups every 20 steps, ARK436 at rtol 1e-6 gave 1e-5
// errors and ARK548 2e-4 on the heat test, against 1e-7 with a setup every step. So the
// estimate is kept only while the matrix is the one it was measured with (same gamma), and
// restarts at 1 otherwise; the cost is an extra, cheap iteration (f_I and a solve, no
// factorisation). Otherwise this is ARKODE's test (crdown 0.3, rdiv 2.3).
int newton_conv_test_cb(SUNNonlinearSolver nls, N_Vector, N_Vector del, realtype tol, N_Vector ewt,
                        void* data) {
  auto* d = static_cast<Impl*>(data);
  const Real delnrm = N_VWrmsNorm(del, ewt);
  int m = 0;
  if (SUNNonlinSolGetCurIter(nls, &m) != 0) return -1;
  if (m == 0) {
    // The first iteration has no previous delta in this solve: keep the carried rate (as
    // ARKODE does), unless a direct solve uses a factorisation made for another gamma. GMRES
    // applies the current gamma exactly; only its preconditioner is stale.
    if (!d->gmres) {
      realtype g = d->setup_gamma;
      ARKStepGetCurrentGamma(d->mem.get(), &g);
      if (std::abs(g - d->setup_gamma) > 1e-12 * std::abs(g)) d->crate = 1;
    }
  } else {
    d->crate = std::max(0.3 * d->crate, delnrm / d->delp);
  }
  const Real dcon = std::min<Real>(d->crate, 1) * delnrm / tol;
  if (dcon <= 1) return SUN_NLS_SUCCESS;
  if (m >= 1 && delnrm > 2.3 * d->delp) return SUN_NLS_CONV_RECVR;
  d->delp = delnrm;
  return SUN_NLS_CONTINUE;
}

void error_handler_cb(int code, const char* module, const char* function, char* msg, void* data) {
  auto* d = static_cast<Impl*>(data);
  std::string text = std::string(module) + "::" + function + ": " + msg;
  // Errors go into the NumericalError we throw; printing them too would duplicate them.
  if (code == ARK_WARNING)
    std::cerr << "mlsale: ARKODE warning: " << text << "\n";
  else
    d->ark_message = text;
}

// ---- KLU wrapper that times setups --------------------------------------------------------
// ARKODE calls the linear solver's setup itself, so timing the numeric factorisation of the
// direct path needs a thin SUNLinearSolver forwarding to the KLU one.

struct TimedKlu {
  SUNLinearSolver inner;
  Impl* owner;
};

TimedKlu* timed(SUNLinearSolver s) { return static_cast<TimedKlu*>(s->content); }

SUNLinearSolver_Type timed_type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID timed_id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int timed_initialize(SUNLinearSolver s) { return SUNLinSolInitialize(timed(s)->inner); }
int timed_setup(SUNLinearSolver s, SUNMatrix A) {
  Timer timer;
  int r = SUNLinSolSetup(timed(s)->inner, A);
  timed(s)->owner->factor_seconds += timer.seconds();
  timed(s)->owner->record_setup_gamma();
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

SUNLinearSolver make_timed_klu(SUNLinearSolver inner, Impl* owner, SUNContext ctx) {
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

void check_flag(int flag, const char* call) {
  if (flag != ARK_SUCCESS)
    throw ConfigError(std::string("ARKODE rejected ") + call + " (flag " + std::to_string(flag) +
                      ")");
}

}  // namespace

void Integrator::Impl::configure_common(void* m) {
  // Both steppers share the option names; ARKStep and ERKStep differ only in prefix.
  if (imex) {
    check_flag(ARKStepSetUserData(m, this), "ARKStepSetUserData");
    check_flag(ARKStepSetErrHandlerFn(m, error_handler_cb, this), "ARKStepSetErrHandlerFn");
    check_flag(ARKStepSStolerances(m, set.rtol, set.atol), "ARKStepSStolerances");
    if (set.fixed_dt > 0) check_flag(ARKStepSetFixedStep(m, set.fixed_dt), "ARKStepSetFixedStep");
    if (set.initial_dt > 0) check_flag(ARKStepSetInitStep(m, set.initial_dt), "ARKStepSetInitStep");
    check_flag(ARKStepSetStabilityFn(m, stability_cb, this), "ARKStepSetStabilityFn");
    check_flag(ARKStepSetCFLFraction(m, kCflFraction), "ARKStepSetCFLFraction");
  } else {
    check_flag(ERKStepSetUserData(m, this), "ERKStepSetUserData");
    check_flag(ERKStepSetErrHandlerFn(m, error_handler_cb, this), "ERKStepSetErrHandlerFn");
    check_flag(ERKStepSStolerances(m, set.rtol, set.atol), "ERKStepSStolerances");
    if (set.fixed_dt > 0) check_flag(ERKStepSetFixedStep(m, set.fixed_dt), "ERKStepSetFixedStep");
    if (set.initial_dt > 0) check_flag(ERKStepSetInitStep(m, set.initial_dt), "ERKStepSetInitStep");
    check_flag(ERKStepSetStabilityFn(m, stability_cb, this), "ERKStepSetStabilityFn");
    check_flag(ERKStepSetCFLFraction(m, kCflFraction), "ERKStepSetCFLFraction");
  }
  // The stability function limits steps after the first; ARKODE's initial-step estimate does
  // not consult it, so the first step is capped through hmax (lifted after that step). Without
  // a given initial_dt an IMEX run starts at that cap: ARKODE's error-based estimate was 6x
  // smaller on Taylor-Green Re 1 at rtol 1e-3 and the run took 7 steps instead of 5 to grow out
  // of it, and no IMEX case measured took more steps from the cap; a first step that is
  // too large fails the error test and is retried shorter. Explicit runs keep ARKODE's estimate:
  // starting them at the cap moved their step counts by -21 % to +25 % through the step
  // controller (docs/time-integration.md).
  if (set.fixed_dt <= 0) {
    Real dt0 = sys.explicit_stable_dt(t, y.data());
    if (std::isfinite(dt0) && dt0 > 0) {
      Real cap = set.cfl_safety * dt0;
      check_flag(imex ? ARKStepSetMaxStep(m, cap) : ERKStepSetMaxStep(m, cap), "SetMaxStep");
      if (set.initial_dt <= 0 && imex) check_flag(ARKStepSetInitStep(m, cap), "SetInitStep");
      first_step_capped = true;
    }
  }
}

void Integrator::Impl::create() {
  n = sys.size();
  if (n <= 0) throw ConfigError("integrator: the ODE system is empty");
  if (static_cast<Index>(y.size()) != n)
    throw ConfigError("integrator: initial state has " + std::to_string(y.size()) +
                      " entries, the system has " + std::to_string(n));
  if (!(set.rtol > 0) || !(set.atol >= 0))
    throw ConfigError("integrator: rtol must be > 0 and atol >= 0 (rtol = " + fmt(set.rtol) +
                      ", atol = " + fmt(set.atol) + ")");
  if (set.fixed_dt < 0 || set.initial_dt < 0 || !(set.cfl_safety > 0) || set.max_steps <= 0)
    throw ConfigError(
        "integrator: fixed_dt and initial_dt must be >= 0, cfl_safety and "
        "max_steps > 0");
  if (set.method == "imex") {
    if (!sys.has_implicit())
      throw ConfigError(
          "integrator.method = imex, but the system has no implicit part "
          "(no viscosity or heat conduction): use method = explicit");
    imex = true;
    ImexPair p = imex_tables(set);
    erk_name = p.erk;
    dirk_name = p.dirk;
    if (set.linear_solver == "auto") choose_linear_solver();
    if (set.preconditioner == "auto")
      set.preconditioner =
          set.linear_solver == "gmres" && sys.has_preconditioner() ? "diffusion" : "jacobian";
    if (set.linear_solver == "gmres")
      gmres = true;
    else if (set.linear_solver != "direct")
      throw ConfigError("integrator.linear_solver = '" + set.linear_solver +
                        "' is unknown (use auto, direct or gmres)");
    if (set.jtimes != "dq" && set.jtimes != "assembled")
      throw ConfigError("integrator.jtimes = '" + set.jtimes +
                        "' is unknown (use dq or assembled)");
    if (gmres && set.krylov_dim <= 0) throw ConfigError("integrator.krylov_dim must be > 0");
    if (set.preconditioner == "diffusion") {
      if (!gmres)
        throw ConfigError(
            "integrator.preconditioner = diffusion needs integrator.linear_solver = gmres");
      if (!sys.has_preconditioner())
        throw ConfigError(
            "integrator.preconditioner = diffusion: this system has no preconditioner of its "
            "own");
      own_prec = true;
    } else if (set.preconditioner != "jacobian") {
      throw ConfigError("integrator.preconditioner = '" + set.preconditioner +
                        "' is unknown (use jacobian or diffusion)");
    }
    need_J = !own_prec || set.jtimes == "assembled";
    if (need_J && !sys.has_jacobian())
      throw ConfigError(
          "integrator.method = imex with linear_solver = " + set.linear_solver +
          ", preconditioner = " + set.preconditioner + ", jtimes = " + set.jtimes +
          " needs the assembled Jacobian, which this system does not have (a moving cloud: its "
          "pattern would follow the neighbour list); use linear_solver = gmres with the "
          "diffusion preconditioner and jtimes = dq");
  } else if (set.method == "explicit") {
    erk_name = explicit_table(set);
    explicit_sum = sys.has_implicit();
    if (explicit_sum) tmp.assign(n, 0.0);
  } else {
    throw ConfigError("integrator.method = '" + set.method + "' is unknown (use explicit or imex)");
  }

  y_nv.reset(N_VMake_Serial(n, y.data(), context.ctx));
  if (!y_nv) throw NumericalError("N_VMake_Serial failed");

  if (imex) {
    mem = StepperMem(ARKStepCreate(rhs_explicit_cb, rhs_implicit_cb, t, y_nv.get(), context.ctx),
                     true);
    if (!mem.get()) throw NumericalError("ARKStepCreate failed");
    void* m = mem.get();
    configure_common(m);
    if (dirk_name == kGkc21Dirk) {
      auto [bi, be] = gkc21_tables();  // ARKODE copies them
      check_flag(ARKStepSetTables(m, 2, 1, bi.get(), be.get()), "ARKStepSetTables");
    } else {
      check_flag(ARKStepSetTableName(m, dirk_name.c_str(), erk_name.c_str()),
                 "ARKStepSetTableName");
    }
    nls.reset(SUNNonlinSol_Newton(y_nv.get(), context.ctx));
    if (!nls) throw NumericalError("SUNNonlinSol_Newton failed");
    check_flag(ARKStepSetNonlinearSolver(m, nls.get()), "ARKStepSetNonlinearSolver");
    // Replaces the test ARKStepSetNonlinearSolver installed; ARKODE does not set it again.
    if (SUNNonlinSolSetConvTestFn(nls.get(), newton_conv_test_cb, this) != 0)
      throw NumericalError("SUNNonlinSolSetConvTestFn failed");

    if (need_J) load_pattern();
    if (!own_prec) {
      A.reset(SUNSparseMatrix(n, n, std::max<Index>(J.nnz(), 1), CSR_MAT, context.ctx));
      if (!A) throw NumericalError("SUNSparseMatrix failed");
      write_pattern(A.get());
      klu.reset(SUNLinSol_KLU(y_nv.get(), A.get(), context.ctx));
      if (!klu) throw NumericalError("SUNLinSol_KLU failed");
      use_amd(klu.get());
    }
    if (gmres) {
      // KLU here only factors a preconditioner; ARKODE sees a matrix-free SPGMR.
      if (klu && SUNLinSolInitialize(klu.get()) != 0)
        throw NumericalError("KLU initialisation failed");
      ls.reset(SUNLinSol_SPGMR(y_nv.get(), SUN_PREC_LEFT, set.krylov_dim, context.ctx));
      if (!ls) throw NumericalError("SUNLinSol_SPGMR failed");
      check_flag(ARKStepSetLinearSolver(m, ls.get(), nullptr), "ARKStepSetLinearSolver");
      if (own_prec)
        check_flag(ARKStepSetPreconditioner(m, own_prec_setup_cb, own_prec_solve_cb),
                   "ARKStepSetPreconditioner");
      else
        check_flag(ARKStepSetPreconditioner(m, prec_setup_cb, prec_solve_cb),
                   "ARKStepSetPreconditioner");
      if (set.jtimes == "assembled")
        check_flag(ARKStepSetJacTimes(m, nullptr, jtimes_cb), "ARKStepSetJacTimes");
      else if (set.jtimes == "dq" && sys.implicit_unknowns() < n)  // perturb those only
        check_flag(ARKStepSetJacTimes(m, nullptr, jtimes_partial_cb), "ARKStepSetJacTimes");
    } else {
      ls.reset(make_timed_klu(klu.get(), this, context.ctx));
      if (!ls) throw NumericalError("SUNLinSolNewEmpty failed");
      check_flag(ARKStepSetLinearSolver(m, ls.get(), A.get()), "ARKStepSetLinearSolver");
      check_flag(ARKStepSetJacFn(m, jacobian_cb), "ARKStepSetJacFn");
    }
    int msbp = set.lsetup_frequency > 0 ? set.lsetup_frequency : kDefaultLSetupFrequency;
    long msbj = set.max_steps_between_jac > 0 ? set.max_steps_between_jac : kDefaultStepsBetweenJac;
    Real dgmax = set.delta_gamma_max > 0 ? set.delta_gamma_max
                 : own_prec              ? kOwnPrecDeltaGammaMax
                                         : kDefaultDeltaGammaMax;
    check_flag(ARKStepSetLSetupFrequency(m, msbp), "ARKStepSetLSetupFrequency");
    lsetup_frequency = msbp;
    check_flag(ARKStepSetJacEvalFrequency(m, msbj), "ARKStepSetJacEvalFrequency");
    check_flag(ARKStepSetDeltaGammaMax(m, dgmax), "ARKStepSetDeltaGammaMax");
    // Stage predictor and stage f_I. Measured on Taylor-Green, Re 1, 64^2, rtol 1e-4, GMRES +
    // (pruned) diffusion preconditioner, 10 steps, A/B on an idle core: the variable-order
    // predictor (2) instead of the trivial one, and f_I(z_i) deduced from the Newton solution
    // instead of evaluated once more (exact to the Newton tolerance), together take f_I
    // evaluations 164 -> 114, Newton iterations 36 -> 34, GMRES iterations 85 -> 67 and CPU
    // 1.00 -> 0.87 s; the velocity error moved 3.7515e-3 -> 3.7528e-3. With jitter 0.3:
    // 1.67 -> 1.51 s.
    check_flag(ARKStepSetPredictorMethod(m, 2), "ARKStepSetPredictorMethod");
    check_flag(ARKStepSetDeduceImplicitRhs(m, SUNTRUE), "ARKStepSetDeduceImplicitRhs");
    if (set.newton_conv_coef > 0)
      check_flag(ARKStepSetNonlinConvCoef(m, set.newton_conv_coef), "ARKStepSetNonlinConvCoef");
  } else {
    mem = StepperMem(
        ERKStepCreate(explicit_sum ? rhs_sum_cb : rhs_explicit_cb, t, y_nv.get(), context.ctx),
        false);
    if (!mem.get()) throw NumericalError("ERKStepCreate failed");
    configure_common(mem.get());
    check_flag(ERKStepSetTableName(mem.get(), erk_name.c_str()), "ERKStepSetTableName");
  }
}

void Integrator::Impl::do_reset() {
  int r = imex ? ARKStepReset(mem.get(), t, y_nv.get()) : ERKStepReset(mem.get(), t, y_nv.get());
  if (r != ARK_SUCCESS) fail(r);
  have_J = false;
  ++resets;
}

void Integrator::Impl::after_step() {
  realtype h = 0;
  if (imex)
    ARKStepGetLastStep(mem.get(), &h);
  else
    ERKStepGetLastStep(mem.get(), &h);
  max_dt = std::max(max_dt, std::abs(static_cast<double>(h)));
  if (first_step_capped) {
    if (imex)
      ARKStepSetMaxStep(mem.get(), 0.0);
    else
      ERKStepSetMaxStep(mem.get(), 0.0);
    first_step_capped = false;
  }
  consecutive_failures = 0;
  system_message.clear();
  if (own_prec && set.lsetup_frequency == 0) adapt_setup_frequency();

  sys.check_state(t, y.data());
  bool must_reset = sys.after_step(t, y.data());
  if (need_J && sys.pattern_version() != pattern_version) {
    // New neighbours: KLU must redo its symbolic analysis, and ARKODE must forget the saved
    // Jacobian, or the old analysis is silently reused on the new pattern.
    load_pattern();
    reinit_linear_algebra();
    ++pattern_resets;
    must_reset = true;
  }
  if (must_reset) do_reset();
}

void Integrator::Impl::fail(int flag) {
  char* name = imex ? ARKStepGetReturnFlagName(flag) : ERKStepGetReturnFlagName(flag);
  std::string flag_name = name ? name : std::to_string(flag);
  std::free(name);
  realtype tcur = t, h = 0;
  if (imex) {
    ARKStepGetCurrentTime(mem.get(), &tcur);
    ARKStepGetCurrentStep(mem.get(), &h);
  } else {
    ERKStepGetCurrentTime(mem.get(), &tcur);
    ERKStepGetCurrentStep(mem.get(), &h);
  }
  std::string cause;
  switch (flag) {
    case ARK_TOO_CLOSE:
      cause = "output time too close to the current time";
      break;
    case ARK_TOO_MUCH_WORK:
      cause = "too many internal steps";
      break;
    case ARK_TOO_MUCH_ACC:
      cause = "requested accuracy unreachable in floating point";
      break;
    case ARK_ERR_FAILURE:
      cause = "step size collapsed: the local error test failed repeatedly";
      break;
    case ARK_CONV_FAILURE:
      cause = "step size collapsed: the Newton iteration failed to converge repeatedly";
      break;
    case ARK_RHSFUNC_FAIL:
    case ARK_UNREC_RHSFUNC_ERR:
    case ARK_REPTD_RHSFUNC_ERR:
    case ARK_FIRST_RHSFUNC_ERR:
      cause = "the right-hand side failed";
      break;
    case ARK_LSETUP_FAIL:
      cause = "the linear-solver setup (Jacobian or factorisation) failed";
      break;
    case ARK_LSOLVE_FAIL:
      cause = "the linear solve failed";
      break;
    default:
      cause = "ARKODE failure";
      break;
  }
  // t is the last accepted time; ARKODE's current time is where the failing stage sat.
  std::string msg = "time integration failed in step " + std::to_string(num_steps() + 1) +
                    " from t = " + fmt(t) + " (dt = " + fmt(h) +
                    ", failing evaluation at t = " + fmt(tcur) + "): " + cause + " [" + flag_name +
                    "]";
  if (!system_message.empty()) msg += "; system: " + system_message;
  if (!ark_message.empty()) msg += "; ARKODE: " + ark_message;
  throw NumericalError(msg);
}

// ---- public API ---------------------------------------------------------------------------

Integrator::Integrator(OdeSystem& sys, Real t0, std::vector<Real> y0,
                       const IntegratorSettings& settings)
    : impl_(std::make_unique<Impl>(sys, t0, std::move(y0), settings)) {
  impl_->create();
}

Integrator::~Integrator() = default;

Real Integrator::advance_to(Real tout) { return advance_until(tout, tout); }

Real Integrator::advance_until(Real soft, Real tout) {
  Impl& d = *impl_;
  if (soft == d.t || tout == d.t) return d.t;
  if (!(tout > d.t) || !(soft <= tout))
    throw Error("Integrator::advance_until: soft " + fmt(soft) + ", hard " + fmt(tout) +
                " must satisfy t = " + fmt(d.t) + " < hard and soft <= hard");
  Timer timer;
  while (d.t < soft) {
    if (d.num_steps() >= d.set.max_steps)
      throw NumericalError("time integration stopped at t = " + fmt(d.t) +
                           ": integrator.max_steps = " + std::to_string(d.set.max_steps) +
                           " steps reached before t = " + fmt(soft));
    // tstop is cleared whenever ARKODE reaches it or is reset, so set it before every step.
    d.set_stop_time(tout);
    d.ark_message.clear();
    realtype tret = d.t;
    Timer step_timer;
    int flag = d.imex ? ARKStepEvolve(d.mem.get(), tout, d.y_nv.get(), &tret, ARK_ONE_STEP)
                      : ERKStepEvolve(d.mem.get(), tout, d.y_nv.get(), &tret, ARK_ONE_STEP);
    d.step_seconds += step_timer.seconds();
    d.rethrow_pending();
    if (flag < 0) {
      d.wall_seconds += timer.seconds();
      d.fail(flag);
    }
    d.t = (flag == ARK_TSTOP_RETURN) ? tout : tret;
    d.after_step();
    if (d.stop_flag && *d.stop_flag) break;
  }
  d.wall_seconds += timer.seconds();
  return d.t;
}

void Integrator::set_stop_flag(const volatile std::sig_atomic_t* flag) { impl_->stop_flag = flag; }

const std::vector<Real>& Integrator::state() const { return impl_->y; }
Real Integrator::time() const { return impl_->t; }

void Integrator::reset(Real t, const Real* y) {
  Impl& d = *impl_;
  std::copy(y, y + d.n, d.y.begin());
  d.t = t;
  if (d.need_J && d.sys.pattern_version() != d.pattern_version) {
    d.load_pattern();
    d.reinit_linear_algebra();
    ++d.pattern_resets;
  }
  d.do_reset();
}

IntegratorStats Integrator::stats() const {
  const Impl& d = *impl_;
  void* m = d.mem.get();
  IntegratorStats s;
  realtype h = 0;
  if (d.imex) {
    long nfe = 0, nfi = 0, nfels = 0;
    ARKStepGetNumSteps(m, &s.steps);
    ARKStepGetNumStepAttempts(m, &s.step_attempts);
    ARKStepGetNumErrTestFails(m, &s.error_test_fails);
    ARKStepGetNumRhsEvals(m, &nfe, &nfi);
    ARKStepGetNumLinRhsEvals(m, &nfels);
    s.rhs_explicit_evals = nfe;
    s.rhs_implicit_evals = nfi + nfels + d.jtimes_rhs_evals;
    ARKStepGetNumNonlinSolvIters(m, &s.newton_iters);
    ARKStepGetNumNonlinSolvConvFails(m, &s.newton_conv_fails);
    ARKStepGetNumLinSolvSetups(m, &s.linear_setups);
    if (d.gmres) {
      ARKStepGetNumLinIters(m, &s.linear_iters);
      ARKStepGetNumPrecEvals(m, &s.prec_evals);
      ARKStepGetNumPrecSolves(m, &s.prec_solves);
      s.jac_evals = d.own_jac_evals;
    } else {
      ARKStepGetNumJacEvals(m, &s.jac_evals);
    }
    ARKStepGetLastStep(m, &h);
    s.jacobian_nnz = d.J.nnz();
    if (d.klu)
      if (const sun_klu_symbolic* sym = SUNLinSol_KLUGetSymbolic(d.klu.get()))
        s.analysed_nnz = sym->nz;
  } else {
    long nfe = 0;
    ERKStepGetNumSteps(m, &s.steps);
    ERKStepGetNumStepAttempts(m, &s.step_attempts);
    ERKStepGetNumErrTestFails(m, &s.error_test_fails);
    ERKStepGetNumRhsEvals(m, &nfe);
    s.rhs_explicit_evals = nfe;
    s.rhs_implicit_evals = d.explicit_sum ? nfe : 0;
    ERKStepGetLastStep(m, &h);
  }
  s.last_dt = h;
  s.max_dt = d.max_dt;
  s.pattern_resets = d.pattern_resets;
  s.resets = d.resets;
  s.wall_seconds = d.wall_seconds;
  s.factor_seconds = d.factor_seconds;
  s.prec_solve_seconds = d.prec_solve_seconds;
  return s;
}

std::string Integrator::describe() const {
  const Impl& d = *impl_;
  const IntegratorSettings& s = d.set;
  std::ostringstream o;
  o << "method=" << s.method;
  if (d.imex)
    o << " tables=" << d.erk_name << "+" << d.dirk_name;
  else
    o << " table=" << d.erk_name << (d.explicit_sum ? " rhs=f_E+f_I" : " rhs=f_E");
  if (s.fixed_dt > 0)
    o << " fixed_dt=" << fmt(s.fixed_dt);
  else
    o << " adaptive rtol=" << fmt(s.rtol) << " atol=" << fmt(s.atol);
  o << " cfl_safety=" << fmt(s.cfl_safety);
  if (d.imex) {
    int msbp = s.lsetup_frequency > 0 ? s.lsetup_frequency : kDefaultLSetupFrequency;
    long msbj = s.max_steps_between_jac > 0 ? s.max_steps_between_jac : kDefaultStepsBetweenJac;
    Real dgmax = s.delta_gamma_max > 0 ? s.delta_gamma_max
                 : d.own_prec          ? kOwnPrecDeltaGammaMax
                                       : kDefaultDeltaGammaMax;
    if (d.gmres)
      o << " linear_solver=gmres(SPGMR krylov_dim=" << s.krylov_dim << " jtimes=" << s.jtimes
        << (d.own_prec ? " prec=diffusion(the system's own)" : " prec=KLU(AMD) of I-gamma*J")
        << ")";
    else
      o << " linear_solver=direct(KLU AMD)";
    if (d.auto_lu_per_row > 0)
      o << " (auto: estimated nnz(L+U)/row " << fmt(d.auto_lu_per_row) << ", threshold "
        << fmt(kAutoMaxLuPerRow) << ")";
    if (d.own_prec && s.lsetup_frequency == 0)
      o << " lsetup_frequency=auto(" << d.lsetup_frequency << " now, setups ~"
        << fmt(kOwnPrecSetupShare) << " of the run)";
    else
      o << " lsetup_frequency=" << msbp;
    o << " max_steps_between_jac=" << msbj << " delta_gamma_max=" << fmt(dgmax)
      << " jacobian_nnz=" << d.J.nnz();
  }
  return o.str();
}

}  // namespace mlsale
