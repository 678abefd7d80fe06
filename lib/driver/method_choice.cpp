#include "driver/method_choice.hpp"

#include <cmath>
#include <optional>

namespace mlsale {

namespace {

// integrator.method = auto: IMEX only where the explicit viscous step would be much smaller than
// the advective/acoustic one. Both limits come from the operator on the initial state: the
// viscous one is C dx^2 / nu_eff with C measured from the MLS stencil (operator.hpp), so the
// rule compares the actual explicit limits, not textbook 5-point values.
// The implicit side also pays Newton and GMRES iterations (one f_I each) and the setups of its
// linear solver, which a short run never amortises, and its step is still bounded by accuracy.
// How short depends on the linear solver linear_solver = auto would use. Measured
// (docs/viscous.md, bench/auto_choice, 15 Dec 2026, third session; estimated explicit steps,
// explicit against IMEX CPU s):
//   KLU on the exact Jacobian (walled strips): Couette, Re 0.0125, 8 across: 71 steps 0.085 /
//   0.111, 142 steps 0.108 / 0.126, 356 steps 0.170 / 0.136; 20 across, 44 steps 0.100 / 0.167.
//   The assembled Jacobian and its factorisations need a few hundred explicit steps.
//   GMRES + diffusion preconditioner (periodic clouds): Taylor-Green, Re 1: 16^2, 36 steps
//   0.099 / 0.114, 72 steps 0.159 / 0.166; 24^2, 20 steps 0.112 / 0.114, 41 steps 0.174 / 0.140;
//   32^2, 36 steps 0.243 / 0.172, 144 steps 0.803 / 0.303. A few dozen suffice.
// integrator.method = auto picks the steady solve (docs/steady.md) for a case that declares a
// steady target (steady.tolerance > 0) on a fixed cloud, where it was measured to win by one to
// two orders of magnitude in CPU (22 Dec 2026, one thread, march to its criterion against the
// solve, back to back): cylinder Re 40, resolution 20: 123.6 s against 3.0 s; cylinder Re 20,
// resolution 10, far field 6.6 D, march to 1e-8: 11.5 s against 0.3 s; the 16^2 closed-area
// cavity, march to 1e-8: 11.1 s against 0.2 s. Not where a closed domain's discrete operator loses
// mass (the g_minus_fi flux with the plain consistent areas leaks through walls; the default
// consistent_conservative areas and closed ones do not, docs/schemes.md): there no steady
// state of the initial mass exists (the 16^2 cavity with the default consistent areas plateaus at
// 7e-4), and marching to the velocity criterion is what still works.
template <int Dim>
bool steady_solve_applies(const Params& P, const SemiDiscreteOperator<Dim>& op) {
  if (!P.is_declared("steady.tolerance") || !(P.get_real("steady.tolerance") > 0)) return false;
  if (op.moving() || !op.has_steady_jacobian()) return false;
  const SchemeSettings& sc = op.scheme();
  const bool conserves = sc.flux == FluxForm::g || sc.area == AreaForm::closed ||
                         sc.area == AreaForm::consistent_conservative;
  return !op.closed_domain() || conserves;
}

constexpr Real imex_pays_below = 0.5;                 // dt_visc < 0.5 dt_adv
constexpr Real imex_min_explicit_steps_direct = 300;  // t_span / (cfl dt_visc) above this
constexpr Real imex_min_explicit_steps_gmres = 30;

}  // namespace

IntegratorSettings integrator_settings(const Params& p) {
  IntegratorSettings s;
  integrator_settings_table().read_all(p, s);
  pseudo_transient_settings_table().read_all(p, s.steady);
  return s;
}

template <int Dim>
IntegratorSettings choose_method(DriverContext& ctx, SemiDiscreteOperator<Dim>& op, Real t0) {
  const Params& P = ctx.params;
  JsonValue choice = JsonValue::object();
  IntegratorSettings s = integrator_settings(P);
  const IntegratorMethod asked = s.method;
  IntegratorMethod method = asked;
  // split = acoustic is an IMEX split (docs/all-speed.md): auto takes it as a request for imex;
  // set before the limits below, since it gives an inviscid operator an implicit part.
  if (s.split == SplitKind::acoustic) {
    if (method == IntegratorMethod::automatic) method = IntegratorMethod::imex;
    if (method != IntegratorMethod::imex)
      throw ConfigError("integrator.split = acoustic needs integrator.method = imex (or auto)");
    op.set_split(ImexSplit::acoustic);
  }
  const auto y0 = op.initial_state();
  const Real dt_adv = op.advective_stable_dt(y0.data());
  const Real dt_visc = op.viscous_stable_dt(y0.data());
  const Real t_span = P.get_real("t_end") - t0;
  const Real explicit_steps = t_span / (s.cfl_safety * std::min(dt_adv, dt_visc));
  Real min_steps = imex_min_explicit_steps_direct;
  std::optional<LinearSolverKind> linear_solver;  // the one auto would use, when it asked
  if (method == IntegratorMethod::automatic && steady_solve_applies(P, op)) {
    method = IntegratorMethod::steady;
  } else if (method == IntegratorMethod::automatic) {
    method = IntegratorMethod::explicit_;
    if (op.has_implicit() && dt_visc < imex_pays_below * dt_adv) {
      IntegratorSettings probe = s;
      probe.method = IntegratorMethod::imex;
      linear_solver = probe.linear_solver == LinearSolverKind::automatic
                          ? auto_linear_solver(op, probe)
                          : probe.linear_solver;
      if (*linear_solver == LinearSolverKind::gmres) min_steps = imex_min_explicit_steps_gmres;
      if (explicit_steps > min_steps) method = IntegratorMethod::imex;
    }
  }
  if (method == IntegratorMethod::steady) {
    // R = f_E + f_I whichever part holds the diffusion; the treatment only sets the stable step.
    ctx.report() << "method: steady" << (asked == IntegratorMethod::automatic ? " (auto)" : "")
                 << " (pseudo-transient Newton-Krylov to R = 0, docs/steady.md)\n";
  } else if (op.has_implicit()) {
    op.set_diffusion_treatment(method == IntegratorMethod::imex ? DiffusionTreatment::implicit
                                                                : DiffusionTreatment::explicit_);
    // No Jacobian size here: building the two-ring pattern just to print it would cost what the
    // diffusion preconditioner avoids (the integrator line reports jacobian_nnz when one is used).
    ctx.report() << "method: " << to_string(method)
                 << (asked == IntegratorMethod::automatic ? " (auto)" : "")
                 << ": explicit limits dt_adv " << dt_adv << ", dt_visc " << dt_visc
                 << ", explicit steps ~" << std::llround(explicit_steps) << " (imex when dt_visc < "
                 << imex_pays_below << " dt_adv and over " << min_steps << " explicit steps"
                 << (linear_solver ? " with " + to_string(*linear_solver) : "") << ")\n";
    choice.set("dt_advective", dt_adv);
    choice.set("dt_viscous", dt_visc);
    choice.set("explicit_steps_estimate", explicit_steps);
  }
  if (op.split() == ImexSplit::acoustic) {
    const Real dt_conv = op.convective_stable_dt(y0.data());
    ctx.report() << "split: acoustic (f_I = acoustic + diffusive fluxes, docs/all-speed.md): "
                    "explicit limit dt_conv "
                 << dt_conv << "\n";
    choice.set("split", to_string(s.split));
    choice.set("dt_convective", dt_conv);
  }
  choice.set("asked", to_string(asked));
  choice.set("method", to_string(method));
  ctx.summary.set("method_choice", choice);
  s.method = method;
  return s;
}

template IntegratorSettings choose_method<2>(DriverContext&, SemiDiscreteOperator<2>&, Real);
template IntegratorSettings choose_method<3>(DriverContext&, SemiDiscreteOperator<3>&, Real);

}  // namespace mlsale
