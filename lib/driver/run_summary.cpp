#include "driver/run_summary.hpp"

#include <cstdio>

namespace mlsale {

namespace {

JsonValue norms_json(const ErrorNorms& e) {
  JsonValue o = JsonValue::object();
  o.set("l1", e.l1);
  o.set("l2", e.l2);
  o.set("linf", e.linf);
  return o;
}

JsonValue correction_json(AreaForm af, const AreaCorrectionStats& ac) {
  JsonValue c = JsonValue::object();
  c.set("solves", ac.solves);
  c.set("last_cg_iterations", ac.iterations);
  c.set("moment_defect_before", ac.defect_before);
  c.set("moment_defect_after", ac.defect_after);
  c.set("max_relative_change", ac.max_relative_change);
  c.set("reversed_pairs_before", ac.reversed_before);
  c.set("reversed_pairs_after", ac.reversed_after);
  if (af == AreaForm::closed) c.set("graph_components", ac.components);
  if (af == AreaForm::consistent_closed) c.set("target_shift", ac.compatibility);
  if (af == AreaForm::consistent_walls_conservative) {
    c.set("band_rows", ac.closed_rows);
    c.set("closure_defect_before", ac.closure_before);
    c.set("closure_defect_after", ac.closure_after);
    c.set("max_spread_change", ac.compatibility);
    c.set("incompatible_share", ac.incompatible);
  }
  return c;
}

bool corrected(AreaForm af) {
  return af == AreaForm::consistent || af == AreaForm::consistent_conservative ||
         af == AreaForm::consistent_walls || af == AreaForm::consistent_walls_closed ||
         af == AreaForm::consistent_closed || af == AreaForm::consistent_walls_conservative ||
         af == AreaForm::closed;
}

}  // namespace

template <int Dim>
std::optional<SnapshotWriter> open_run_file(const DriverContext& ctx,
                                            const SchemeSettings& scheme) {
  std::optional<SnapshotWriter> writer;
  if (!ctx.writes_output()) return writer;
  RootAttributes ra;
  ra.case_name = ctx.name;
  ra.dim = Dim;
  ra.scheme_toml = scheme.to_toml();
  Params stored = ctx.params;  // resolved scheme keys: a restart rebuilds this scheme, not defaults
  store_scheme_parameters(scheme, stored);
  ra.parameters_toml = stored.to_toml();
  writer.emplace(ctx.output_path("h5"), ra, ctx.force);
  return writer;
}

template <int Dim>
JsonValue run_statistics(const IntegratorStats& st, const SemiDiscreteOperator<Dim>& op) {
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
  if (const AreaForm af = op.scheme().area; corrected(af))
    stats.set("area_correction", correction_json(af, op.geometry().area_correction()));
  if (op.geometry().separate_viscous_area() && corrected(*op.scheme().viscous_area))
    stats.set("viscous_area_correction",
              correction_json(*op.scheme().viscous_area, op.geometry().viscous_area_correction()));
  return stats;
}

template <int Dim>
std::map<std::string, double> summarise_run(DriverContext& ctx, const SemiDiscreteOperator<Dim>& op,
                                            const Integrator& integ, const SchemeSettings& scheme,
                                            const RunEnd<Dim>& end) {
  const IntegratorStats st = integ.stats();
  const Real t = end.t;
  const SteadyState<Dim>* steady = end.steady;
  const bool reached = steady && steady->steady();
  ctx.summary.set("statistics", run_statistics(st, op));
  ctx.summary.set("particles", op.particles());
  ctx.summary.set("unknowns", op.size());
  ctx.summary.set("scheme", scheme.to_toml());
  ctx.summary.set("integrator", integ.describe());
  ctx.summary.set("t_end", t);
  JsonValue drift = JsonValue::array();
  for (Real d : end.drift) drift.push(d);
  ctx.summary.set("conservation_drift", drift);
  if (steady) {
    ctx.summary.set("steady", reached);
    if (reached) ctx.summary.set("steady_time", t);
    if (steady->checked()) ctx.summary.set("steady_residual", steady->last_residual());
  }

  std::ostream& out = ctx.report();
  out << "\nrun: t = " << t << ", " << st.steps << " steps, " << st.rhs_explicit_evals
      << " explicit RHS, " << st.rhs_implicit_evals << " implicit RHS, " << st.newton_iters
      << " Newton, " << st.linear_setups << " linear setups, wall " << end.wall_seconds << " s\n";
  if (steady) {
    if (reached)
      out << "steady state at t = " << t << ": velocity change " << steady->last_residual()
          << " per unit time < " << steady->tolerance() << "\n";
    else
      out << "steady state NOT reached by t_end = " << end.t_end << ": velocity change "
          << steady->last_residual() << " per unit time (tolerance " << steady->tolerance()
          << ")\n";
  }
  out << "conservation drift (mass, momentum..., energy):";
  for (Real d : end.drift) out << " " << d;
  out << "\n";

  std::map<std::string, double> numbers = {{"steps", double(st.steps)},
                                           {"rhs_explicit_evals", double(st.rhs_explicit_evals)},
                                           {"rhs_implicit_evals", double(st.rhs_implicit_evals)},
                                           {"newton_iters", double(st.newton_iters)},
                                           {"linear_setups", double(st.linear_setups)},
                                           {"wall_seconds", end.wall_seconds}};
  if (reached) numbers["steady_time"] = t;
  return numbers;
}

void report_errors(DriverContext& ctx, const FlowErrors& e, Real t,
                   std::map<std::string, double>& numbers) {
  std::ostream& out = ctx.report();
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

template std::optional<SnapshotWriter> open_run_file<2>(const DriverContext&,
                                                        const SchemeSettings&);
template JsonValue run_statistics<2>(const IntegratorStats&, const SemiDiscreteOperator<2>&);
template std::map<std::string, double> summarise_run<2>(DriverContext&,
                                                        const SemiDiscreteOperator<2>&,
                                                        const Integrator&, const SchemeSettings&,
                                                        const RunEnd<2>&);
template std::optional<SnapshotWriter> open_run_file<3>(const DriverContext&,
                                                        const SchemeSettings&);
template JsonValue run_statistics<3>(const IntegratorStats&, const SemiDiscreteOperator<3>&);
template std::map<std::string, double> summarise_run<3>(DriverContext&,
                                                        const SemiDiscreteOperator<3>&,
                                                        const Integrator&, const SchemeSettings&,
                                                        const RunEnd<3>&);

}  // namespace mlsale
