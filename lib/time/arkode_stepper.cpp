#include "time/arkode_stepper.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "core/timer.hpp"

#ifdef MLSALE_MPI
#include <mpi.h>
#include <nvector/nvector_parallel.h>
#endif

namespace mlsale::stepping {
namespace {

// ARKODE multiplies the stability function's value by this fraction (it refuses values >= 1),
// so the function returns cap / kCflFraction to make the step cap exactly cfl_safety * dt.
constexpr Real kCflFraction = 0.5;

int stability_cb(N_Vector y, realtype t, realtype* hstab, void* data) {
  auto* d = static_cast<ArkodeStepper*>(data);
  return d->guarded([&] {
    Real dt = d->system().explicit_stable_dt(t, N_VGetArrayPointer(y));
    // A non-positive value tells ARKODE there is no stability limit.
    *hstab = (std::isfinite(dt) && dt > 0) ? d->settings().cfl_safety * dt / kCflFraction : -1.0;
  });
}

void error_handler_cb(int code, const char* module, const char* function, char* msg, void* data) {
  auto* d = static_cast<ArkodeStepper*>(data);
  std::string text = std::string(module) + "::" + function + ": " + msg;
  // Errors go into the NumericalError we throw; printing them too would duplicate them.
  if (code == ARK_WARNING)
    std::cerr << "mlsale: ARKODE warning: " << text << "\n";
  else
    d->set_arkode_message(text);
}

const char* failure_cause(int flag) {
  switch (flag) {
    case ARK_TOO_CLOSE:
      return "output time too close to the current time";
    case ARK_TOO_MUCH_WORK:
      return "too many internal steps";
    case ARK_TOO_MUCH_ACC:
      return "requested accuracy unreachable in floating point";
    case ARK_ERR_FAILURE:
      return "step size collapsed: the local error test failed repeatedly";
    case ARK_CONV_FAILURE:
      return "step size collapsed: the Newton iteration failed to converge repeatedly";
    case ARK_RHSFUNC_FAIL:
    case ARK_UNREC_RHSFUNC_ERR:
    case ARK_REPTD_RHSFUNC_ERR:
    case ARK_FIRST_RHSFUNC_ERR:
      return "the right-hand side failed";
    case ARK_LSETUP_FAIL:
      return "the linear-solver setup (Jacobian or factorisation) failed";
    case ARK_LSOLVE_FAIL:
      return "the linear solve failed";
    default:
      return "ARKODE failure";
  }
}

}  // namespace

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

void check_flag(int flag, const std::string& call) {
  if (flag != ARK_SUCCESS)
    throw ConfigError("ARKODE rejected " + call + " (flag " + std::to_string(flag) + ")");
}

int rhs_explicit_cb(realtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* d = static_cast<ArkodeStepper*>(data);
  return d->guarded(
      [&] { d->system().rhs_explicit(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)); });
}

// ---- construction -------------------------------------------------------------------------

ArkodeStepper::ArkodeStepper(OdeSystem& sys, Real t0, std::vector<Real> y0,
                             const IntegratorSettings& set, const StepFunctions& fns)
    : set_(set), t_(t0), y_(std::move(y0)), sys_(sys), fns_(fns), n_(sys.size()) {}

ArkodeStepper::~ArkodeStepper() { release_memory(); }

N_Vector ArkodeStepper::state_vector() {
  if (const void* comm = sys_.mpi_communicator()) {
#ifdef MLSALE_MPI
    // A distributed system (lib/parallel): this rank's n_ entries of a global vector; ARKODE's
    // norms and dot products, and so SPGMR's Gram-Schmidt and ARKStep's Newton test, then
    // reduce over the ranks. The implicit stepper runs matrix-free there (GMRES, J v by
    // differences of f_I, the system's own preconditioner): the assembled-matrix paths of
    // linear_solver.cpp are serial, and the system reports has_jacobian() false.
    y_nv_.reset(N_VMake_Parallel(*static_cast<const MPI_Comm*>(comm), n_, sys_.global_size(),
                                 y_.data(), context_.ctx));
    if (!y_nv_) throw NumericalError("N_VMake_Parallel failed");
    return y_nv_.get();
#else
    (void)comm;
    throw ConfigError("a distributed system needs a build with MLSALE_MPI");
#endif
  }
  y_nv_.reset(N_VMake_Serial(n_, y_.data(), context_.ctx));
  if (!y_nv_) throw NumericalError("N_VMake_Serial failed");
  return y_nv_.get();
}

double ArkodeStepper::agreed_max(double value) const {
#ifdef MLSALE_MPI
  if (const void* comm = sys_.mpi_communicator()) {
    double out = value;
    MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MAX, *static_cast<const MPI_Comm*>(comm));
    return out;
  }
#endif
  return value;
}

void ArkodeStepper::adopt_memory(void* mem, const char* create_call) {
  if (!mem) throw NumericalError(std::string(create_call) + " failed");
  mem_ = mem;
}

void ArkodeStepper::release_memory() {
  if (mem_) fns_.free(&mem_);
  mem_ = nullptr;
}

void ArkodeStepper::configure_common() {
  void* m = mem_;
  const std::string p = fns_.prefix;
  check_flag(fns_.set_user_data(m, this), p + "SetUserData");
  check_flag(fns_.set_err_handler_fn(m, error_handler_cb, this), p + "SetErrHandlerFn");
  check_flag(fns_.ss_tolerances(m, set_.rtol, set_.atol), p + "SStolerances");
  if (set_.fixed_dt > 0) check_flag(fns_.set_fixed_step(m, set_.fixed_dt), p + "SetFixedStep");
  if (set_.initial_dt > 0) check_flag(fns_.set_init_step(m, set_.initial_dt), p + "SetInitStep");
  check_flag(fns_.set_stability_fn(m, stability_cb, this), p + "SetStabilityFn");
  check_flag(fns_.set_cfl_fraction(m, kCflFraction), p + "SetCFLFraction");
  // The stability function limits steps after the first; ARKODE's initial-step estimate does
  // not consult it, so the first step is capped through hmax (lifted after that step). Without
  // a given initial_dt an IMEX run starts at that cap: ARKODE's error-based estimate was 6x
  // smaller on Taylor-Green Re 1 at rtol 1e-3 and the run took 7 steps instead of 5 to grow out
  // of it, and no IMEX case measured took more steps from the cap; a first step that is
  // too large fails the error test and is retried shorter. Explicit runs keep ARKODE's estimate:
  // starting them at the cap moved their step counts by -21 % to +25 % through the step
  // controller (docs/time-integration.md).
  if (set_.fixed_dt <= 0) {
    Real dt0 = sys_.explicit_stable_dt(t_, y_.data());
    if (std::isfinite(dt0) && dt0 > 0) {
      Real cap = set_.cfl_safety * dt0;
      check_flag(fns_.set_max_step(m, cap), p + "SetMaxStep");
      if (set_.initial_dt <= 0 && starts_at_step_cap())
        check_flag(fns_.set_init_step(m, cap), p + "SetInitStep");
      first_step_capped_ = true;
    }
  }
}

// ---- stepping -----------------------------------------------------------------------------

long ArkodeStepper::num_steps() const {
  long ns = 0;
  fns_.get_num_steps(mem_, &ns);
  return ns;
}

Real ArkodeStepper::advance_until(Real soft, Real tout) {
  if (soft == t_ || tout == t_) return t_;
  if (!(tout > t_) || !(soft <= tout))
    throw Error("Integrator::advance_until: soft " + fmt(soft) + ", hard " + fmt(tout) +
                " must satisfy t = " + fmt(t_) + " < hard and soft <= hard");
  Timer timer;
  while (t_ < soft) {
    if (num_steps() >= set_.max_steps)
      throw NumericalError("time integration stopped at t = " + fmt(t_) +
                           ": integrator.max_steps = " + std::to_string(set_.max_steps) +
                           " steps reached before t = " + fmt(soft));
    // tstop is cleared whenever ARKODE reaches it or is reset, so set it before every step.
    if (int r = fns_.set_stop_time(mem_, tout); r != ARK_SUCCESS) fail(r);
    ark_message_.clear();
    realtype tret = t_;
    Timer step_timer;
    int flag = fns_.evolve(mem_, tout, y_nv_.get(), &tret, ARK_ONE_STEP);
    step_seconds_ += step_timer.seconds();
    rethrow_pending();
    if (flag < 0) {
      wall_seconds_ += timer.seconds();
      fail(flag);
    }
    t_ = (flag == ARK_TSTOP_RETURN) ? tout : tret;
    after_step();
    if (stop_flag_ && *stop_flag_) break;
  }
  wall_seconds_ += timer.seconds();
  return t_;
}

void ArkodeStepper::after_step() {
  realtype h = 0;
  fns_.get_last_step(mem_, &h);
  max_dt_ = std::max(max_dt_, std::abs(static_cast<double>(h)));
  if (first_step_capped_) {
    fns_.set_max_step(mem_, 0.0);
    first_step_capped_ = false;
  }
  consecutive_failures_ = 0;
  system_message_.clear();
  on_step_accepted();

  sys_.check_state(t_, y_.data());
  bool must_reset = sys_.after_step(t_, y_.data());
  if (refresh_pattern()) must_reset = true;
  if (must_reset) do_reset();
}

void ArkodeStepper::reset(Real t, const Real* y) {
  std::copy(y, y + n_, y_.begin());
  t_ = t;
  refresh_pattern();
  do_reset();
}

void ArkodeStepper::do_reset() {
  if (int r = fns_.reset(mem_, t_, y_nv_.get()); r != ARK_SUCCESS) fail(r);
  on_reset();
  ++resets_;
}

void ArkodeStepper::rethrow_pending() {
  if (pending_) {
    std::exception_ptr p = pending_;
    pending_ = nullptr;
    std::rethrow_exception(p);
  }
}

void ArkodeStepper::fail(int flag) {
  char* name = fns_.get_return_flag_name(flag);
  std::string flag_name = name ? name : std::to_string(flag);
  std::free(name);
  realtype tcur = t_, h = 0;
  fns_.get_current_time(mem_, &tcur);
  fns_.get_current_step(mem_, &h);
  // t is the last accepted time; ARKODE's current time is where the failing stage sat.
  std::string msg = "time integration failed in step " + std::to_string(num_steps() + 1) +
                    " from t = " + fmt(t_) + " (dt = " + fmt(h) +
                    ", failing evaluation at t = " + fmt(tcur) + "): " + failure_cause(flag) +
                    " [" + flag_name + "]";
  if (!system_message_.empty()) msg += "; system: " + system_message_;
  if (!ark_message_.empty()) msg += "; ARKODE: " + ark_message_;
  throw NumericalError(msg);
}

// ---- output -------------------------------------------------------------------------------

IntegratorStats ArkodeStepper::stats() const {
  IntegratorStats s;
  fns_.get_num_steps(mem_, &s.steps);
  fns_.get_num_step_attempts(mem_, &s.step_attempts);
  fns_.get_num_err_test_fails(mem_, &s.error_test_fails);
  add_stats(s);
  realtype h = 0;
  fns_.get_last_step(mem_, &h);
  s.last_dt = h;
  s.max_dt = max_dt_;
  s.resets = resets_;
  s.wall_seconds = wall_seconds_;
  return s;
}

std::string ArkodeStepper::describe() const {
  std::ostringstream o;
  o << "method=" << to_string(set_.method);
  if (set_.split == SplitKind::acoustic) o << " split=" << to_string(set_.split);
  describe_tables(o);
  if (set_.fixed_dt > 0)
    o << " fixed_dt=" << fmt(set_.fixed_dt);
  else
    o << " adaptive rtol=" << fmt(set_.rtol) << " atol=" << fmt(set_.atol);
  o << " cfl_safety=" << fmt(set_.cfl_safety);
  describe_solver(o);
  return o.str();
}

}  // namespace mlsale::stepping
