#include "driver/flow_case.hpp"

#include <algorithm>
#include <iostream>
#include <sstream>

#include "core/errors.hpp"
#include "core/timer.hpp"
#include "driver/flow_case_distributed.hpp"
#include "driver/flow_summary.hpp"
#include "driver/initial_state.hpp"
#include "driver/method_choice.hpp"
#include "driver/output_settings.hpp"
#include "driver/run_summary.hpp"
#include "observers/conservation.hpp"
#include "observers/progress.hpp"
#include "observers/signal_checkpoint.hpp"
#include "observers/steady_solve.hpp"
#include "parallel/communicator.hpp"

namespace mlsale {

template <int Dim>
Real integrate(const RunLoop<Dim>& loop, Integrator& integ,
               const std::vector<Observer<Dim>*>& observers, Snapshots<Dim>& snapshots, Real t0,
               Real t_end) {
  Real t = t0;
  {
    const RunView<Dim> initial = loop.view(t);
    for (Observer<Dim>* o : observers) o->start(initial);
  }
  try {
    while (t < t_end) {
      const Stop stop = loop.agree(next_stop(observers, t_end));
      t = integ.advance_until(stop.target, stop.hard);
      const RunView<Dim> v = loop.view(t);
      for (Observer<Dim>* o : observers) o->observe(v);
      if (loop.agree_halt(std::any_of(observers.begin(), observers.end(),
                                      [](auto* o) { return o->stop_run(); })))
        break;
      // A restart starts ARKODE afresh at a hard stop (an output time). With a fixed IMEX step
      // the uninterrupted run does the same, so that its continuation is the restart's, bit for
      // bit (issue 21): no Newton history or preconditioner age carries over. Explicit fixed
      // steps carry no such history (bit-identical without), and a reset would cost them one
      // extra right-hand side per stop (the first stage is no longer the last one's). Only where
      // the loop landed on the hard stop: soft stops (progress lines) follow the wall clock.
      if (loop.reset_at_hard_stops && t == stop.hard && t < t_end)
        integ.reset(t, integ.state().data());
    }
  } catch (const Error& e) {
    // Numerical failures, and a moving cloud that degraded inside a right-hand side (singular MLS
    // moment matrix, too few neighbours): keep the last good state, the integrator's last
    // accepted step. Other errors (configuration, I/O) pass through untouched.
    const bool geometry = dynamic_cast<const GeometryError*>(&e) != nullptr;
    if (!geometry && !dynamic_cast<const NumericalError*>(&e)) throw;
    const RunView<Dim> last = loop.view(integ.time());  // on every rank: MPI gathers it
    if (SnapshotWriter* w = snapshots.writer()) {
      snapshots.write_now(last);
      std::cerr << loop.name << ": last good state (t = " << integ.time() << ") written to "
                << w->path() << "\n";
    }
    if (!geometry) throw;
    std::ostringstream m;  // geometry messages gain the time and step they happened at
    m << e.what() << " (during the step from t = " << integ.time() << ", step " << last.steps() + 1
      << ")";
    throw GeometryError(m.str());
  }
  return t;
}

template <int Dim>
FlowResult<Dim> run_flow_case(DriverContext& ctx, const FlowCase<Dim>& fc) {
  if (parallel::world_size() > 1) return run_flow_case_distributed<Dim>(ctx, fc);  // under mpirun
  const Params& P = ctx.params;
  std::ostream& out = ctx.report();
  const SchemeSettings requested = scheme_from_parameters(P);
  // Before any work: the output file (clobbering, directory), then the restart point.
  if (ctx.writes_output()) preflight_output(ctx.output_path("h5"), ctx.force, ctx.restart);
  std::optional<RestartPoint<Dim>> restart;
  if (!ctx.restart.empty()) restart = read_restart<Dim>(ctx.restart);
  const Real t0 = restart ? restart->time : 0.0, t_end = P.get_real("t_end");
  const long steps_before = restart ? restart->steps : 0;

  // Build: cloud and boundary, operator.
  const InitialCloud<Dim> ic = initial_cloud(ctx, fc, requested, restart ? &*restart : nullptr);
  const SchemeSettings& scheme = ic.scheme;  // with the degree the cloud asks for
  out << ctx.name << ": " << ic.cloud.size() << " particles, spacing " << ic.dx << ", h "
      << ic.cloud.h[0] << ", " << ic.boundary.size() << " boundary quadrature points\n"
      << scheme.to_toml();
  SemiDiscreteOperator<Dim> op(ic.cloud, fc.box, ic.boundary, scheme, fc.physics);

  // Choose the method (and with it the diffusion treatment), then the integrator.
  IntegratorSettings is = choose_method(ctx, op, t0);
  if (restart) resume_settings(is, *restart, out);
  Integrator integ(op, t0, restart ? restart_state(op, *restart) : op.initial_state(), is);
  integ.set_stop_flag(interrupt_flag());
  out << "integrator: " << integ.describe() << "\n";
  std::optional<SnapshotWriter> writer = open_run_file<Dim>(ctx, scheme);
  SnapshotWriter* file = writer ? &*writer : nullptr;

  // Observers, in the order they are called at every stop.
  const OutputSettings output = output_settings(P);
  const Real interval = output.interval;
  const SteadySettings steady_set = steady_settings(P);
  // method = steady solves R = 0 (SteadySolve ends the run); time marching may stop at the
  // steady-state criterion of steady.tolerance (SteadyState).
  const bool steady_solve = is.method == IntegratorMethod::steady;
  std::optional<SteadySolve<Dim>> solve;
  if (steady_solve) solve.emplace(ctx.name, output.progress_seconds, is.steady.residual_tolerance);
  std::optional<SteadyState<Dim>> steady;
  if (steady_set.tolerance > 0 && !steady_solve)
    steady.emplace(steady_set.tolerance, steady_set.interval);
  Snapshots<Dim> snapshots(file, fc.physics.gas, interval, fc.exact);
  std::optional<ErrorHistory<Dim>> errors;
  if (fc.exact) errors.emplace(fc.exact, fc.physics.gas, interval, out);
  ConservationMonitor<Dim> conservation;
  SignalCheckpoint<Dim> checkpoint(ctx.name, snapshots);  // SIGINT/SIGTERM: checkpoint, exit 6
  Progress<Dim> progress(ctx.name, output.progress_seconds, is.fixed_dt,
                         steady ? &*steady : nullptr);
  std::vector<Observer<Dim>*> observers;
  if (steady) observers.push_back(&*steady);
  if (solve) observers.push_back(&*solve);
  for (const auto& o : fc.observers) observers.push_back(o.get());
  observers.push_back(&snapshots);
  if (errors) observers.push_back(&*errors);
  observers.insert(observers.end(), {&conservation, &checkpoint});
  if (!steady_solve) observers.push_back(&progress);

  // Integrate. A steady solve stands for the state at t_end (its t -> infinity limit: exact
  // solutions and the last snapshot are taken there); its pseudo-time is not time.
  const Timer wall;
  RunLoop<Dim> loop;
  loop.name = ctx.name;
  loop.view = [&](Real at) { return RunView<Dim>(at, t_end, op, integ, steps_before); };
  loop.reset_at_hard_stops = is.fixed_dt > 0 && is.method == IntegratorMethod::imex;
  Real t = integrate(loop, integ, observers, snapshots, t0, t_end);
  if (steady_solve) t = t_end;
  const RunView<Dim> end(t, t_end, op, integ, steps_before);
  for (Observer<Dim>* o : observers) o->finish(end);

  // Summarise: the run's own record, then each observer's, then /summary.
  FlowResult<Dim> res;
  res.steady = (steady && steady->steady()) || (solve && solve->converged());
  res.steady_solve = steady_solve;
  res.steady_time = res.steady ? t : 0;
  return summarise_flow_run(ctx, fc, ic, op, integ, end, observers, conservation,
                            steady ? &*steady : nullptr, wall.seconds(), file, std::move(res));
}

template <int Dim>
FlowResult<Dim> summarise_flow_run(DriverContext& ctx, const FlowCase<Dim>& fc,
                                   const InitialCloud<Dim>& ic, const SemiDiscreteOperator<Dim>& op,
                                   const Integrator& integ, const RunView<Dim>& end,
                                   const std::vector<Observer<Dim>*>& observers,
                                   const ConservationMonitor<Dim>& conservation,
                                   const SteadyState<Dim>* steady, double wall_seconds,
                                   SnapshotWriter* file, FlowResult<Dim> res) {
  std::ostream& out = ctx.report();
  const SchemeSettings& scheme = ic.scheme;
  const Real t = end.t, t_end = end.t_end;
  res.t_end = t;
  res.conservation_drift = conservation.drift();
  res.steps = end.steps();
  res.final_state = end.particles();
  std::map<std::string, double> numbers = summarise_run(
      ctx, op, integ, scheme, RunEnd<Dim>{t, t_end, wall_seconds, res.conservation_drift, steady});
  if (ic.regularity.interior > 0) {
    numbers["cloud_irregularity"] = ic.regularity.irregularity;
    ctx.summary.set("cloud_irregularity", ic.regularity.irregularity);
  }
  if (fc.exact) {
    res.errors = flow_errors<Dim>(res.final_state, fc.physics.gas, fc.exact, t);
    report_errors(ctx, *res.errors, t, numbers);
  }
  RunOutputs outputs{out, ctx.summary, ctx.metrics, file};
  for (Observer<Dim>* o : observers) o->write_results(end, outputs);
  if (file) {
    file->write_summary(numbers, {{"integrator", integ.describe()}, {"scheme", scheme.to_toml()}});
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
  ctx.report() << "relative L2 velocity error " << rel << " (";
  for (int a = 0; a < Dim; ++a)
    ctx.report() << (a ? ", " : "") << "xyz"[a] << " " << std::sqrt(comp[a] / norm);
  ctx.report() << ")\ncheck: " << rel << (rel <= tol ? " <= " : " > ") << tol << "\n";
  // A steady solve is measured against the exact solution at t_end only when it converged.
  if (r.steady_solve && !r.steady)
    ctx.report() << "check: the steady solve did not converge (see its report above)\n";
  return rel <= tol && (!r.steady_solve || r.steady);
}

template bool check_relative_velocity_error<2>(DriverContext&, const FlowCase<2>&,
                                               const FlowResult<2>&);
template FlowResult<2> run_flow_case<2>(DriverContext&, const FlowCase<2>&);
template Real integrate<2>(const RunLoop<2>&, Integrator&, const std::vector<Observer<2>*>&,
                           Snapshots<2>&, Real, Real);
template bool check_relative_velocity_error<3>(DriverContext&, const FlowCase<3>&,
                                               const FlowResult<3>&);
template FlowResult<3> run_flow_case<3>(DriverContext&, const FlowCase<3>&);
template Real integrate<3>(const RunLoop<3>&, Integrator&, const std::vector<Observer<3>*>&,
                           Snapshots<3>&, Real, Real);
template FlowResult<2> summarise_flow_run<2>(DriverContext&, const FlowCase<2>&,
                                             const InitialCloud<2>&, const SemiDiscreteOperator<2>&,
                                             const Integrator&, const RunView<2>&,
                                             const std::vector<Observer<2>*>&,
                                             const ConservationMonitor<2>&, const SteadyState<2>*,
                                             double, SnapshotWriter*, FlowResult<2>);
template FlowResult<3> summarise_flow_run<3>(DriverContext&, const FlowCase<3>&,
                                             const InitialCloud<3>&, const SemiDiscreteOperator<3>&,
                                             const Integrator&, const RunView<3>&,
                                             const std::vector<Observer<3>*>&,
                                             const ConservationMonitor<3>&, const SteadyState<3>*,
                                             double, SnapshotWriter*, FlowResult<3>);

}  // namespace mlsale
