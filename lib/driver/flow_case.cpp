#include "driver/flow_case.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <sstream>

#include "analysis/probe.hpp"
#include "core/errors.hpp"
#include "core/timer.hpp"
#include "driver/checkpoint.hpp"
#include "driver/signals.hpp"
#include "io/snapshot.hpp"
#include "particles/generators.hpp"
#include "time/integrator.hpp"

namespace mlsale {

namespace {

template <int Dim>
SnapshotData snapshot_of(const ParticleSet<Dim>& p, const IdealGas& gas) {
  using Model = Euler<Dim>;
  const Index n = p.size();
  SnapshotData s;
  Field pos{"position", {}, Dim}, vol{"volume", {}, 1}, rho{"density", {}, 1},
      vel{"velocity", {}, Dim}, pre{"pressure", {}, 1}, tem{"temperature", {}, 1},
      hh{"smoothing_length", {}, 1};
  for (Index i = 0; i < n; ++i) {
    const auto q = Model::to_primitive(typename Model::State(p.U.col(i)), gas);
    for (int a = 0; a < Dim; ++a) {
      pos.data.push_back(p.x(a, i));
      vel.data.push_back(q[1 + a]);
    }
    vol.data.push_back(p.volume[i]);
    rho.data.push_back(q[0]);
    pre.data.push_back(q[Dim + 1]);
    tem.data.push_back(gas.temperature(q[0], q[Dim + 1]));
    hh.data.push_back(p.h[i]);
  }
  s.fields = {pos, vol, rho, vel, pre, tem, hh};
  s.int_fields.push_back({"kind", std::vector<int>(p.kind.begin(), p.kind.end())});
  return s;
}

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
constexpr Real imex_pays_below = 0.5;                 // dt_visc < 0.5 dt_adv
constexpr Real imex_min_explicit_steps_direct = 300;  // t_span / (cfl dt_visc) above this
constexpr Real imex_min_explicit_steps_gmres = 30;

IntegratorSettings integrator_settings(const Params& p, const std::string& method) {
  IntegratorSettings s;
  s.method = method;
  const int order = static_cast<int>(p.get_int("integrator.order"));
  s.order = order > 0 ? order : 3;
  s.table = p.get_string("integrator.table");
  s.rtol = p.get_real("integrator.rtol");
  s.atol = p.get_real("integrator.atol");
  s.fixed_dt = p.get_real("integrator.fixed_dt");
  s.initial_dt = p.get_real("integrator.initial_dt");
  s.max_steps = static_cast<long>(p.get_int("integrator.max_steps"));
  s.linear_solver = p.get_string("integrator.linear_solver");
  s.preconditioner = p.get_string("integrator.preconditioner");
  s.cfl_safety = p.get_real("integrator.cfl");
  s.delta_gamma_max = p.get_real("integrator.delta_gamma_max");
  s.newton_conv_coef = p.get_real("integrator.newton_conv_coef");
  s.lsetup_frequency = static_cast<int>(p.get_int("integrator.lsetup_frequency"));
  s.max_steps_between_jac = static_cast<int>(p.get_int("integrator.max_steps_between_jac"));
  return s;
}

// Index into FlowCase::sides of the side that carries boundary point q (its outward normal).
template <int Dim>
int side_of(const FlowCase<Dim>& fc, const Boundary<Dim>& b, Index q) {
  (void)fc;
  for (int k = 0; k < Dim; ++k) {
    if (b.normal[q][k] < -0.5) return 2 * k;
    if (b.normal[q][k] > 0.5) return 2 * k + 1;
  }
  return 0;
}

// Velocity field of a state (Dim x n), for the steady-state criterion.
template <int Dim>
Eigen::Matrix<Real, Dim, Eigen::Dynamic> velocity_field(const ParticleSet<Dim>& p) {
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> u(Dim, p.size());
  for (Index i = 0; i < p.size(); ++i) u.col(i) = p.U.col(i).template segment<Dim>(1) / p.U(0, i);
  return u;
}

// Relative change of the velocity field per unit time, volume-weighted L2 norms.
template <int Dim>
Real steady_residual(const ParticleSet<Dim>& p, const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& u,
                     const Eigen::Matrix<Real, Dim, Eigen::Dynamic>& u_prev, Real dt) {
  Real du = 0, un = 0;
  for (Index i = 0; i < p.size(); ++i) {
    du += p.volume[i] * (u.col(i) - u_prev.col(i)).squaredNorm();
    un += p.volume[i] * u.col(i).squaredNorm();
  }
  if (!(un > 0)) return du > 0 ? std::numeric_limits<Real>::infinity() : 0;
  return std::sqrt(du / un) / dt;
}

// Grid sequencing: the primitive variables of the last complete snapshot of `path`, MLS-
// interpolated (the scheme's kernel, degree >= 1) onto `cloud`, replace its initial state.
template <int Dim>
void interpolate_initial_state(const std::string& path, const Box<Dim>& box,
                               const SchemeSettings& scheme, const IdealGas& gas,
                               ParticleSet<Dim>& cloud, std::ostream& out) {
  const SnapshotReader r(path);
  if (r.dim() != Dim)
    throw ConfigError("initial_from: " + path + " is " + std::to_string(r.dim()) + "-D");
  if (r.count() == 0) throw IoError("initial_from: " + path + " has no complete snapshot");
  const std::size_t k = r.count() - 1;
  const Field pos = r.read_field(k, "position"), h = r.read_field(k, "smoothing_length");
  const Field rho = r.read_field(k, "density"), vel = r.read_field(k, "velocity"),
              pre = r.read_field(k, "pressure");
  const Index m = static_cast<Index>(pos.rows());
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> xs(Dim, m);
  Eigen::VectorXd hs(m);
  Eigen::MatrixXd values(Dim + 2, m);
  for (Index j = 0; j < m; ++j) {
    for (int a = 0; a < Dim; ++a) {
      xs(a, j) = pos.data[j * Dim + a];
      values(1 + a, j) = vel.data[j * Dim + a];
    }
    hs[j] = h.data[j];
    values(0, j) = rho.data[j];
    values(Dim + 1, j) = pre.data[j];
  }
  std::vector<Vec<Dim>> targets;
  for (Index i = 0; i < cloud.size(); ++i) targets.emplace_back(cloud.x.col(i));
  const Kernel W(scheme.approx.kernel, Dim);
  const Eigen::MatrixXd q =
      interpolate_at<Dim>(xs, hs, box, W, std::max(1, scheme.approx.degree), values, targets);
  for (Index i = 0; i < cloud.size(); ++i) {
    const typename Euler<Dim>::Primitive qi = q.col(i);
    if (!(qi[0] > 0 && qi[Dim + 1] > 0))
      throw NumericalError("initial_from: interpolated density or pressure not positive at (" +
                           std::to_string(cloud.x(0, i)) + ", " + std::to_string(cloud.x(1, i)) +
                           ")");
    cloud.U.col(i) = Euler<Dim>::to_conserved(qi, gas);
  }
  out << "initial state interpolated from " << path << " (snapshot " << k << ", t = " << r.time(k)
      << ", " << m << " particles)\n";
}

JsonValue norms_json(const ErrorNorms& e) {
  JsonValue o = JsonValue::object();
  o.set("l1", e.l1);
  o.set("l2", e.l2);
  o.set("linf", e.linf);
  return o;
}

}  // namespace

template <int Dim>
FlowErrors flow_errors(
    const ParticleSet<Dim>& p, const IdealGas& gas,
    const std::function<typename Euler<Dim>::Primitive(const Vec<Dim>&, Real)>& exact, Real t) {
  using Model = Euler<Dim>;
  FlowErrors e;
  Real vol = 0;
  for (Index i = 0; i < p.size(); ++i) {
    const auto q = Model::to_primitive(typename Model::State(p.U.col(i)), gas);
    const auto qe = exact(p.x.col(i), t);
    const Real V = p.volume[i];
    const Real er = std::abs(q[0] - qe[0]);
    const Real eu = (q.template segment<Dim>(1) - qe.template segment<Dim>(1)).norm();
    const Real ep = std::abs(q[Dim + 1] - qe[Dim + 1]);
    for (auto [norm, err] :
         {std::pair<ErrorNorms*, Real>{&e.density, er}, {&e.velocity, eu}, {&e.pressure, ep}}) {
      norm->l1 += V * err;
      norm->l2 += V * err * err;
      norm->linf = std::max(norm->linf, err);
    }
    vol += V;
  }
  for (ErrorNorms* n : {&e.density, &e.velocity, &e.pressure}) {
    n->l1 /= vol;
    n->l2 = std::sqrt(n->l2 / vol);
  }
  return e;
}

template <int Dim>
FlowResult<Dim> run_flow_case(DriverContext& ctx, const FlowCase<Dim>& fc) {
  const Params& P = ctx.params;
  std::ostream& out = ctx.report();
  const SchemeSettings scheme = scheme_from_parameters(P);
  // Before any work: the output file (clobbering, directory), then the restart point.
  if (ctx.writes_output()) preflight_output(ctx.output_path("h5"), ctx.force, ctx.restart);
  std::optional<RestartPoint<Dim>> restart;
  if (!ctx.restart.empty()) restart = read_restart<Dim>(ctx.restart);

  // Cloud: `resolution` particles across the reference length, square cells.
  const Index resolution = P.get_int("resolution");
  const Real dx = fc.reference_length / static_cast<Real>(resolution);
  LatticeSpec<Dim> spec;
  spec.box = fc.box;
  for (int k = 0; k < Dim; ++k)
    spec.n[k] = std::max<Index>(1, static_cast<Index>(std::llround(fc.box.length()[k] / dx)));
  spec.h_over_dx = scheme.effective_h_over_dx();
  spec.jitter = P.get_real("jitter");
  spec.seed = static_cast<std::uint64_t>(P.get_int("seed"));
  // Measured, not guessed: the degree-1 viscous flux has an error floor on irregular clouds
  // (ns_manufactured, jitter 0.25: velocity 2.07e-3 at 48^2 and at 64^2, docs/viscous.md).
  // Degree-2 viscous gradients remove it (velocity order 2.73 over 48 -> 64).
  if (fc.physics.viscous() && spec.jitter > 0 && scheme.effective_viscous_degree() < 2 &&
      scheme.approx.gradient == GradientStrategy::mls)
    std::cerr << ctx.name << ": warning: MLS degree " << scheme.effective_viscous_degree()
              << " viscous fluxes do not converge on a jittered cloud (jitter = " << spec.jitter
              << "); use --set scheme.viscous_degree=2 (or scheme.degree=2; docs/viscous.md)\n";
  ParticleSet<Dim> cloud = restart         ? restart->cloud
                           : fc.make_cloud ? fc.make_cloud(dx, spec.h_over_dx)
                                           : make_lattice(spec);
  for (Index i = 0; i < cloud.size() && !restart; ++i)
    cloud.U.col(i) = Euler<Dim>::to_conserved(fc.initial(cloud.x.col(i)), fc.physics.gas);
  const std::string initial_from =
      P.is_declared("initial_from") ? P.get_string("initial_from") : std::string();
  if (!initial_from.empty() && !restart)
    interpolate_initial_state(initial_from, fc.box, scheme, fc.physics.gas, cloud, out);

  Boundary<Dim> boundary;
  if (fc.make_boundary) {
    boundary = fc.make_boundary(cloud);
  } else if constexpr (Dim == 2) {
    boundary = make_box_boundary(fc.box, dx, cloud.h[0], fc.sides);
    if (fc.wall_velocity)
      for (Index q = 0; q < boundary.size(); ++q)
        boundary.velocity.push_back(fc.wall_velocity(boundary.point[q], side_of(fc, boundary, q)));
  }

  out << ctx.name << ": " << cloud.size() << " particles, spacing " << dx << ", h " << cloud.h[0]
      << ", " << boundary.size() << " boundary quadrature points\n"
      << scheme.to_toml();
  SemiDiscreteOperator<Dim> op(cloud, fc.box, boundary, scheme, fc.physics);
  JsonValue choice = JsonValue::object();
  std::string method = P.get_string("integrator.method");
  {
    const auto y0 = op.initial_state();
    const Real dt_adv = op.advective_stable_dt(y0.data());
    const Real dt_visc = op.viscous_stable_dt(y0.data());
    const std::string asked = method;
    const Real t_span = P.get_real("t_end") - (restart ? restart->time : 0.0);
    const Real explicit_steps = t_span / (P.get_real("integrator.cfl") * std::min(dt_adv, dt_visc));
    Real min_steps = imex_min_explicit_steps_direct;
    std::string linear_solver;
    if (method == "auto") {
      method = "explicit";
      if (op.has_implicit() && dt_visc < imex_pays_below * dt_adv) {
        const IntegratorSettings probe = integrator_settings(P, "imex");
        linear_solver =
            probe.linear_solver == "auto" ? auto_linear_solver(op, probe) : probe.linear_solver;
        if (linear_solver == "gmres") min_steps = imex_min_explicit_steps_gmres;
        if (explicit_steps > min_steps) method = "imex";
      }
    }
    if (op.has_implicit()) {
      op.set_diffusion_treatment(method == "imex" ? DiffusionTreatment::implicit
                                                  : DiffusionTreatment::explicit_);
      out << "method: " << method << (asked == "auto" ? " (auto)" : "")
          << ": explicit limits dt_adv " << dt_adv << ", dt_visc " << dt_visc
          << ", explicit steps ~" << std::llround(explicit_steps) << " (imex when dt_visc < "
          << imex_pays_below << " dt_adv and over " << min_steps << " explicit steps"
          << (linear_solver.empty() ? "" : " with " + linear_solver) << ")";
      // No Jacobian size here: building the two-ring pattern just to print it would cost what the
      // diffusion preconditioner avoids (the integrator line reports jacobian_nnz when one is
      // used).
      out << "\n";
      choice.set("dt_advective", dt_adv);
      choice.set("dt_viscous", dt_visc);
      choice.set("explicit_steps_estimate", explicit_steps);
    }
    choice.set("asked", asked);
    choice.set("method", method);
  }
  ctx.summary.set("method_choice", choice);
  IntegratorSettings is = integrator_settings(P, method);
  const Real t0 = restart ? restart->time : 0.0;
  const long steps_before = restart ? restart->steps : 0;
  if (restart) {
    if (is.fixed_dt <= 0) is.initial_dt = restart->last_dt;
    is.max_steps = std::max(1L, is.max_steps - steps_before);
    out << "restart from " << restart->path << " snapshot " << restart->index << ": t = " << t0
        << ", step " << steps_before << "\n";
  }
  Integrator integ(op, t0, restart ? restart_state(op, *restart) : op.initial_state(), is);
  integ.set_stop_flag(interrupt_flag());
  auto snapshot = [&]() {  // visualisation fields plus the restart data of the current state
    SnapshotData s = snapshot_of(op.particles_of(integ.state().data()), fc.physics.gas);
    add_restart_data(s, op, integ.state(), integ.stats(), steps_before);
    return s;
  };
  out << "integrator: " << integ.describe() << "\n";

  std::optional<SnapshotWriter> writer;
  if (ctx.writes_output()) {
    RootAttributes ra;
    ra.case_name = ctx.name;
    ra.dim = Dim;
    ra.scheme_toml = scheme.to_toml();
    Params stored = P;  // resolved scheme keys: a restart rebuilds this scheme, not the defaults
    store_scheme_parameters(scheme, stored);
    ra.parameters_toml = stored.to_toml();
    writer.emplace(ctx.output_path("h5"), ra, ctx.force);
    writer->write_snapshot(t0, snapshot());
  }
  const auto totals0 = op.totals(integ.state().data());

  // Output times, plus progress stops so long runs report on stderr.
  const Real t_end = P.get_real("t_end");
  const Real interval = P.get_real("output.interval");
  const Real progress_s = P.get_real("output.progress_seconds");
  // Few progress stops: each one ends a step on it, which would cap adaptive implicit steps.
  const int chunks = 10;
  Real next_output =
      resume_output_clock(t0, interval > 0 ? interval : t_end, interval > 0 ? interval : t_end);
  const Timer wall;
  double last_progress = 0;
  Real t = t0;
  std::vector<std::vector<double>> history;  // t, density L1, density L2, velocity L2, pressure L2
  // Steady-state criterion: relative change of the velocity field per unit time between checks.
  const Real steady_tol = P.is_declared("steady.tolerance") ? P.get_real("steady.tolerance") : 0;
  const Real steady_dt = steady_tol > 0 ? P.get_real("steady.interval") : 0;
  Real next_steady = steady_tol > 0 ? t0 + steady_dt : std::numeric_limits<Real>::infinity();
  Real t_prev_steady = t0;
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> u_prev;
  if (steady_tol > 0) u_prev = velocity_field(op.particles_of(integ.state().data()));
  std::vector<std::vector<double>> steady_history;  // t, residual
  bool steady = false;
  const Real observe_dt = fc.observe ? fc.observe_interval : 0;
  Real next_observe = observe_dt > 0 ? t0 + observe_dt : std::numeric_limits<Real>::infinity();
  Real last_observed = t0;
  if (fc.observe) fc.observe(t0, op.particles_of(integ.state().data()));
  const InterruptHandlers handlers;  // SIGINT/SIGTERM: finish the step, checkpoint, exit 6
  try {
    while (t < t_end) {
      // Progress stops must not shorten fixed steps: with fixed_dt they are whole multiples of it.
      Real chunk = t_end / chunks;
      if (is.fixed_dt > 0) chunk = is.fixed_dt * std::max(1.0, std::round(chunk / is.fixed_dt));
      const Real target = std::min({t_end, next_output, t + chunk, next_steady, next_observe});
      // Only outputs and t_end are hard stops; progress and steady checks take the first step
      // end past them, so they never shorten a step (which would refactor IMEX Jacobians).
      t = integ.advance_until(target, std::min(t_end, next_output));
      if (fc.observe && t > last_observed && (t >= next_observe * (1 - 1e-12) || t >= t_end)) {
        fc.observe(t, op.particles_of(integ.state().data()));
        last_observed = t;
        while (next_observe <= t * (1 + 1e-12)) next_observe += observe_dt;
      }
      if (t >= next_steady * (1 - 1e-12)) {
        const ParticleSet<Dim> now = op.particles_of(integ.state().data());
        Eigen::Matrix<Real, Dim, Eigen::Dynamic> u = velocity_field(now);
        const Real r = steady_residual(now, u, u_prev, t - t_prev_steady);
        steady_history.push_back({t, r});
        u_prev = std::move(u);
        t_prev_steady = t;
        next_steady = t + steady_dt;
        steady = r < steady_tol;
      }
      const bool at_output = interval > 0 && t >= next_output * (1 - 1e-12);
      const bool output_time = writer && at_output && t < t_end;
      if (output_time) writer->write_snapshot(t, snapshot());
      if (at_output && fc.exact) {  // error history at every output time
        const ParticleSet<Dim> now = op.particles_of(integ.state().data());
        const FlowErrors e = flow_errors<Dim>(now, fc.physics.gas, fc.exact, t);
        history.push_back({t, e.density.l1, e.density.l2, e.velocity.l2, e.pressure.l2});
        char line[160];
        std::snprintf(line, sizeof line,
                      "t = %-10.4g density L2 %.4e  velocity L2 %.4e  pressure L2 %.4e\n", t,
                      e.density.l2, e.velocity.l2, e.pressure.l2);
        out << line;
      }
      if (interrupt_signal() != 0 && t < t_end) {
        const std::size_t k = !writer       ? 0
                              : output_time ? writer->count() - 1
                                            : writer->write_snapshot(t, snapshot());
        throw Interrupted(interrupt_message(ctx.name, interrupt_signal(), t,
                                            steps_before + integ.stats().steps,
                                            writer ? writer->path() : "", k));
      }
      if (t >= next_output * (1 - 1e-12)) next_output += interval > 0 ? interval : t_end;
      if (progress_s > 0 && wall.seconds() - last_progress > progress_s) {
        last_progress = wall.seconds();
        const auto st = integ.stats();
        std::fprintf(stderr, "%s: t = %.6g / %.6g (%3.0f%%), steps %ld, dt %.3e, wall %.1f s",
                     ctx.name.c_str(), t, t_end, 100 * t / t_end, st.steps, st.last_dt,
                     wall.seconds());
        if (!steady_history.empty())
          std::fprintf(stderr, ", steady residual %.3e (stop below %.3e)", steady_history.back()[1],
                       steady_tol);
        std::fprintf(stderr, "\n");
      }
      if (steady) break;
    }
  } catch (const Error& e) {
    // Numerical failures, and a moving cloud that degraded inside a right-hand side (singular MLS
    // moment matrix, too few neighbours): keep the last good state, the integrator's last
    // accepted step. Other errors (configuration, I/O) pass through untouched.
    const bool geometry = dynamic_cast<const GeometryError*>(&e) != nullptr;
    if (!geometry && !dynamic_cast<const NumericalError*>(&e)) throw;
    if (writer) {
      writer->write_snapshot(integ.time(), snapshot());
      std::cerr << ctx.name << ": last good state (t = " << integ.time() << ") written to "
                << ctx.output_path("h5") << "\n";
    }
    if (!geometry) throw;
    std::ostringstream m;  // geometry messages gain the time and step they happened at
    m << e.what() << " (during the step from t = " << integ.time() << ", step "
      << steps_before + integ.stats().steps + 1 << ")";
    throw GeometryError(m.str());
  }
  const ParticleSet<Dim> final_state = op.particles_of(integ.state().data());
  if (fc.observe && t > last_observed) fc.observe(t, final_state);
  if (writer) {
    SnapshotData snap = snapshot();
    if (fc.exact) {  // the exact solution beside the numerical one, for plots and checks
      Field rho{"exact_density", {}, 1}, vel{"exact_velocity", {}, Dim},
          pre{"exact_pressure", {}, 1};
      for (Index i = 0; i < final_state.size(); ++i) {
        const auto qe = fc.exact(final_state.x.col(i), t);
        rho.data.push_back(qe[0]);
        for (int a = 0; a < Dim; ++a) vel.data.push_back(qe[1 + a]);
        pre.data.push_back(qe[Dim + 1]);
      }
      snap.fields.push_back(rho);
      snap.fields.push_back(vel);
      snap.fields.push_back(pre);
    }
    writer->write_snapshot(t, snap);
  }

  FlowResult<Dim> res;
  res.t_end = t;
  res.steady = steady;
  res.steady_time = steady ? t : 0;
  const auto totals1 = op.totals(integ.state().data());
  JsonValue drift = JsonValue::array();
  for (int v = 0; v < Euler<Dim>::nvar; ++v) {
    const Real scale = std::max(std::abs(totals0[v]), std::abs(totals0[0]));
    res.conservation_drift.push_back(std::abs(totals1[v] - totals0[v]) / scale);
    drift.push(res.conservation_drift.back());
  }
  const auto st = integ.stats();
  res.steps = steps_before + st.steps;
  res.final_state = final_state;

  JsonValue stats = JsonValue::object();
  stats.set("steps", st.steps);
  stats.set("step_attempts", st.step_attempts);
  stats.set("error_test_fails", st.error_test_fails);
  stats.set("rhs_explicit_evals", st.rhs_explicit_evals);
  stats.set("rhs_implicit_evals", st.rhs_implicit_evals);
  stats.set("newton_iters", st.newton_iters);
  stats.set("linear_iters", st.linear_iters);
  stats.set("linear_setups", st.linear_setups);
  stats.set("jac_evals", st.jac_evals);
  stats.set("newton_conv_fails", st.newton_conv_fails);
  stats.set("resets", st.resets);
  stats.set("factor_seconds", st.factor_seconds);
  stats.set("prec_solve_seconds", st.prec_solve_seconds);
  stats.set("jacobian_nnz", st.jacobian_nnz);
  if (const long fnnz = op.preconditioner_factor_nnz(); fnnz > 0) {
    stats.set("preconditioner_nnz", op.preconditioner_matrix().nnz());
    stats.set("preconditioner_factor_nnz", fnnz);
    stats.set("preconditioner_factorisation", op.preconditioner_factorisation());
  }
  stats.set("last_dt", st.last_dt);
  stats.set("integrator_wall_seconds", st.wall_seconds);
  stats.set("neighbor_builds", op.geometry().neighbor_builds());
  stats.set("shape_builds", op.geometry().shape_builds());
  auto correction_json = [](AreaForm af, const AreaCorrectionStats& ac) {
    JsonValue c = JsonValue::object();
    c.set("solves", ac.solves);
    c.set("last_cg_iterations", ac.iterations);
    c.set("moment_defect_before", ac.defect_before);
    c.set("moment_defect_after", ac.defect_after);
    c.set("max_relative_change", ac.max_relative_change);
    c.set("reversed_pairs_before", ac.reversed_before);
    c.set("reversed_pairs_after", ac.reversed_after);
    if (af == AreaForm::closed) c.set("graph_components", ac.components);
    return c;
  };
  auto corrected = [](AreaForm af) {
    return af == AreaForm::consistent || af == AreaForm::consistent_walls ||
           af == AreaForm::consistent_walls_closed || af == AreaForm::closed;
  };
  if (const AreaForm af = op.scheme().area; corrected(af))
    stats.set("area_correction", correction_json(af, op.geometry().area_correction()));
  if (op.geometry().separate_viscous_area() && corrected(*op.scheme().viscous_area))
    stats.set("viscous_area_correction",
              correction_json(*op.scheme().viscous_area, op.geometry().viscous_area_correction()));
  ctx.summary.set("statistics", stats);
  ctx.summary.set("particles", op.particles());
  ctx.summary.set("unknowns", op.size());
  ctx.summary.set("scheme", scheme.to_toml());
  ctx.summary.set("integrator", integ.describe());
  ctx.summary.set("t_end", t);
  ctx.summary.set("conservation_drift", drift);
  if (steady_tol > 0) {
    ctx.summary.set("steady", steady);
    if (steady) ctx.summary.set("steady_time", t);
    if (!steady_history.empty()) ctx.summary.set("steady_residual", steady_history.back()[1]);
  }

  out << "\nrun: t = " << t << ", " << st.steps << " steps, " << st.rhs_explicit_evals
      << " explicit RHS, " << st.rhs_implicit_evals << " implicit RHS, " << st.newton_iters
      << " Newton, " << st.linear_setups << " linear setups, wall " << wall.seconds() << " s\n";
  if (steady_tol > 0) {
    if (steady)
      out << "steady state at t = " << t << ": velocity change " << steady_history.back()[1]
          << " per unit time < " << steady_tol << "\n";
    else
      out << "steady state NOT reached by t_end = " << t_end << ": velocity change "
          << (steady_history.empty() ? 0.0 : steady_history.back()[1])
          << " per unit time (tolerance " << steady_tol << ")\n";
  }
  out << "conservation drift (mass, momentum..., energy):";
  for (Real d : res.conservation_drift) out << " " << d;
  out << "\n";

  std::map<std::string, double> numbers = {{"steps", double(st.steps)},
                                           {"rhs_explicit_evals", double(st.rhs_explicit_evals)},
                                           {"rhs_implicit_evals", double(st.rhs_implicit_evals)},
                                           {"newton_iters", double(st.newton_iters)},
                                           {"linear_setups", double(st.linear_setups)},
                                           {"wall_seconds", wall.seconds()}};
  if (steady) numbers["steady_time"] = t;
  if (fc.exact) {
    res.errors = flow_errors<Dim>(final_state, fc.physics.gas, fc.exact, t);
    const FlowErrors& e = *res.errors;
    char line[256];
    out << "\nerror against the exact solution at t = " << t << "\n";
    std::snprintf(line, sizeof line, "%-10s %14s %14s %14s\n", "variable", "L1", "L2", "Linf");
    out << line;
    for (auto [name, n] : {std::pair<const char*, const ErrorNorms*>{"density", &e.density},
                           {"velocity", &e.velocity},
                           {"pressure", &e.pressure}}) {
      std::snprintf(line, sizeof line, "%-10s %14.6e %14.6e %14.6e\n", name, n->l1, n->l2, n->linf);
      out << line;
      numbers[std::string(name) + "_l1"] = n->l1;
      ctx.metrics.push_back({std::string(name) + "_l1", n->l1});
      ctx.metrics.push_back({std::string(name) + "_l2", n->l2});
      numbers[std::string(name) + "_l2"] = n->l2;
      numbers[std::string(name) + "_linf"] = n->linf;
    }
    JsonValue errs = JsonValue::object();
    errs.set("density", norms_json(e.density));
    errs.set("velocity", norms_json(e.velocity));
    errs.set("pressure", norms_json(e.pressure));
    ctx.summary.set("errors", errs);
  }
  if (writer && !steady_history.empty())
    writer->write_series("steady_residual", {"time", "velocity_change_per_time"}, steady_history);
  if (fc.finish) fc.finish(final_state, writer ? &*writer : nullptr);
  if (writer && !history.empty())
    writer->write_series(
        "errors", {"time", "density_l1", "density_l2", "velocity_l2", "pressure_l2"}, history);
  if (writer) {
    writer->write_summary(numbers,
                          {{"integrator", integ.describe()}, {"scheme", scheme.to_toml()}});
    out << "wrote " << ctx.output_path("h5") << "\n";
  }
  return res;
}

template <int Dim>
bool check_relative_velocity_error(DriverContext& ctx, const FlowCase<Dim>& fc,
                                   const FlowResult<Dim>& r) {
  // Per component as well: in the channels the exact v is 0, and a compressible flow's v (the
  // expansion by viscous heating) is model, not discretisation, error (docs/viscous.md).
  using Model = Euler<Dim>;
  const ParticleSet<Dim>& p = r.final_state;
  Real norm = 0, vol = 0;
  Vec<Dim> comp = Vec<Dim>::Zero();
  for (Index i = 0; i < p.size(); ++i) {
    const auto q = fc.exact(p.x.col(i), r.t_end);
    const auto qh = Model::to_primitive(typename Model::State(p.U.col(i)), fc.physics.gas);
    norm += p.volume[i] * q.template segment<Dim>(1).squaredNorm();
    comp +=
        p.volume[i] * (qh.template segment<Dim>(1) - q.template segment<Dim>(1)).cwiseAbs2().eval();
    vol += p.volume[i];
  }
  const Real rel = r.errors->velocity.l2 / std::sqrt(norm / vol);
  const Real tol = ctx.params.get_real("check.velocity_rel");
  ctx.summary.set("velocity_rel_l2", rel);
  JsonValue by_comp = JsonValue::array();
  for (int a = 0; a < Dim; ++a) by_comp.push(std::sqrt(comp[a] / norm));
  ctx.summary.set("velocity_rel_l2_components", by_comp);
  ctx.metrics.push_back({"velocity_rel_l2", rel});
  ctx.report() << "relative L2 velocity error " << rel << " (x " << std::sqrt(comp[0] / norm)
               << ", y " << std::sqrt(comp[Dim - 1] / norm) << ")\ncheck: " << rel
               << (rel <= tol ? " <= " : " > ") << tol << "\n";
  return rel <= tol;
}

template bool check_relative_velocity_error<2>(DriverContext&, const FlowCase<2>&,
                                               const FlowResult<2>&);
template FlowErrors flow_errors<2>(const ParticleSet<2>&, const IdealGas&,
                                   const std::function<Euler<2>::Primitive(const Vec<2>&, Real)>&,
                                   Real);
template FlowResult<2> run_flow_case<2>(DriverContext&, const FlowCase<2>&);

}  // namespace mlsale
