#include "driver/flow_case_distributed.hpp"
#include "driver/flow_summary.hpp"

#include <algorithm>
#include <cstdlib>
#include <iostream>

#include "core/errors.hpp"
#include "core/timer.hpp"
#include "driver/initial_state.hpp"
#include "driver/method_choice.hpp"
#include "driver/output_settings.hpp"
#include "driver/run_summary.hpp"
#include "observers/conservation.hpp"
#include "observers/progress.hpp"
#include "observers/steady_state.hpp"
#include "parallel/communicator.hpp"
#include "parallel/distributed_operator.hpp"

namespace mlsale {

namespace {

// Halo depth in neighbour-graph steps (parallel/decomposition.hpp says why 2). The environment
// variable MLSALE_HALO_LAYERS overrides it for measurements: on the CI Taylor-Green vortex at
// 4 ranks, 1 layer differs from the serial run by 1.3e-5 and 2 and 3 give it bit for bit.
int halo_layers() {
  if (const char* s = std::getenv("MLSALE_HALO_LAYERS")) {
    const int l = std::atoi(s);
    if (l < 1 || l > 8) throw ConfigError("MLSALE_HALO_LAYERS must be 1 .. 8");
    return l;
  }
  return 2;
}

// Per rank, on rank 0: owned and halo particles, what one exchange sends, and the CPU seconds
// in the local operator and in communication (report and summary key `mpi`).
template <int Dim>
void report_ranks(DriverContext& ctx, const parallel::DistributedOperator<Dim>& dop) {
  const parallel::Decomposition& dec = dop.decomposition();
  const std::vector<Real> all = parallel::all_ranks(
      {Real(dec.owned_size()), Real(dec.halo_size()), Real(dec.sent_per_exchange()),
       Real(dec.peers()), dop.compute_seconds(), dop.communication_seconds()});
  const char* names[] = {"owned",
                         "halo",
                         "sent_per_exchange",
                         "peers",
                         "compute_cpu_seconds",
                         "communication_cpu_seconds"};
  std::ostream& out = ctx.report();
  out << "MPI: " << dop.exchanges() << " halo exchanges of " << Dim + 2 << " values a particle\n";
  JsonValue per_rank = JsonValue::array();
  for (int r = 0; r < dec.ranks(); ++r) {
    const Real* v = all.data() + 6 * r;
    out << "  rank " << r << ": " << v[0] << " owned, " << v[1] << " halo, " << v[2]
        << " particles sent per exchange to " << v[3] << " peers; " << v[4]
        << " CPU s in the operator, " << v[5] << " CPU s in communication\n";
    JsonValue row = JsonValue::object();
    for (int k = 0; k < 6; ++k) row.set(names[k], v[k]);
    per_rank.push(row);
  }
  JsonValue mpi = JsonValue::object();
  mpi.set("ranks", dec.ranks());
  mpi.set("halo_layers", dec.layers());
  mpi.set("exchanges", dop.exchanges());
  mpi.set("per_rank", per_rank);
  ctx.summary.set("mpi", mpi);
}

}  // namespace

template <int Dim>
FlowResult<Dim> run_flow_case_distributed(DriverContext& ctx, const FlowCase<Dim>& fc) {
  const Params& P = ctx.params;
  std::ostream& out = ctx.report();
  const bool root = parallel::is_root();
  if (!ctx.restart.empty())
    throw ConfigError("--restart is not available on several MPI ranks yet (issue 21)");
  const SchemeSettings requested = scheme_from_parameters(P);
  if (ctx.writes_output() && root) preflight_output(ctx.output_path("h5"), ctx.force, ctx.restart);
  const Real t0 = 0.0, t_end = P.get_real("t_end");

  // The whole cloud and its operator, on every rank.
  const InitialCloud<Dim> ic = initial_cloud<Dim>(ctx, fc, requested, nullptr);
  const SchemeSettings& scheme = ic.scheme;
  if (scheme.transport != Transport::eulerian)
    throw ConfigError(
        "MPI runs need a fixed cloud in this version (scheme.transport = eulerian); moving "
        "clouds would repartition at neighbour rebuilds (issue 21)");
  out << ctx.name << ": " << ic.cloud.size() << " particles, spacing " << ic.dx << ", h "
      << ic.cloud.h[0] << ", " << ic.boundary.size() << " boundary quadrature points\n"
      << scheme.to_toml();
  SemiDiscreteOperator<Dim> op(ic.cloud, fc.box, ic.boundary, scheme, fc.physics);
  IntegratorSettings is = choose_method(ctx, op, t0);
  if (is.method != IntegratorMethod::explicit_)
    throw ConfigError("MPI runs support integrator.method = explicit only in this version (got " +
                      to_string(is.method) + ")");

  // The decomposition, the local cloud and its operator, the distributed system.
  const Timer setup;
  const parallel::Decomposition dec = parallel::decompose(op, ic.cloud, halo_layers());
  // The corrected areas (scheme.area = consistent, closed) are global solves that a rank's
  // truncated cloud cannot repeat: the local operator starts from Eq. 81 and takes the whole
  // cloud's areas pair by pair (Geometry::adopt_areas), on the halo too.
  if (scheme.viscous_area && *scheme.viscous_area != scheme.area)
    throw ConfigError("MPI runs: a separate scheme.viscous_area is not distributed yet (issue 21)");
  SchemeSettings local_scheme = scheme;
  if (scheme.area != AreaForm::collocation) local_scheme.area = AreaForm::antisymmetric;
  local_scheme.viscous_area.reset();
  SemiDiscreteOperator<Dim> local_op(parallel::local_cloud(ic.cloud, dec), fc.box,
                                     parallel::local_boundary(ic.boundary, op.geometry(), dec),
                                     local_scheme, fc.physics);
  local_op.adopt_areas(op, dec.local_to_global());
  local_op.set_diffusion_treatment(op.diffusion_treatment());
  local_op.set_split(op.split());
  parallel::DistributedOperator<Dim> dop(local_op, dec);
  Integrator integ(dop, t0, dop.owned_part(local_op.initial_state()), is);
  out << "integrator: " << integ.describe() << "\n";
  out << "MPI: " << dec.ranks() << " ranks, Morton decomposition, " << dec.layers()
      << " halo layers, set-up " << setup.seconds() << " s\n";
  std::optional<SnapshotWriter> writer;
  if (root) writer = open_run_file<Dim>(ctx, scheme);
  SnapshotWriter* file = writer ? &*writer : nullptr;

  // Observers as in the serial run, minus the signal checkpoint (a signal reaches the ranks at
  // different steps); the progress lines on rank 0 only.
  const OutputSettings output = output_settings(P);
  const SteadySettings steady_set = steady_settings(P);
  std::optional<SteadyState<Dim>> steady;
  if (steady_set.tolerance > 0) steady.emplace(steady_set.tolerance, steady_set.interval);
  Snapshots<Dim> snapshots(file, fc.physics.gas, output.interval, fc.exact);
  std::optional<ErrorHistory<Dim>> errors;
  if (fc.exact) errors.emplace(fc.exact, fc.physics.gas, output.interval, out);
  ConservationMonitor<Dim> conservation;
  Progress<Dim> progress(ctx.name, output.progress_seconds, is.fixed_dt,
                         steady ? &*steady : nullptr);
  std::vector<Observer<Dim>*> observers;
  if (steady) observers.push_back(&*steady);
  for (const auto& o : fc.observers) observers.push_back(o.get());
  observers.push_back(&snapshots);
  if (errors) observers.push_back(&*errors);
  observers.push_back(&conservation);
  if (root) observers.push_back(&progress);

  // The shared time loop: every rank steps and observes the gathered state; rank 0 decides the
  // stops and the end.
  const Timer wall;
  std::vector<Real> global;
  RunLoop<Dim> loop;
  loop.name = ctx.name;
  loop.view = [&](Real at) {
    dec.gather_all(integ.state().data(), SemiDiscreteOperator<Dim>::nvar, global);
    return RunView<Dim>(at, t_end, op, integ, 0, global);
  };
  loop.agree = [](Stop stop) {
    Real s[2] = {stop.target, stop.hard};
    parallel::broadcast(s, 2);
    return Stop{s[0], s[1]};
  };
  loop.agree_halt = [](bool halt) {
    Real h = halt;
    parallel::broadcast(&h, 1);
    return h != 0;
  };
  const Real t = integrate(loop, integ, observers, snapshots, t0, t_end);
  const RunView<Dim> end = loop.view(t);
  for (Observer<Dim>* o : observers) o->finish(end);

  report_ranks(ctx, dop);

  // Summarise as the serial run does (the same on every rank; rank 0 writes).
  FlowResult<Dim> res;
  res.steady = steady && steady->steady();
  res.steady_time = res.steady ? t : 0;
  return summarise_flow_run(ctx, fc, ic, op, integ, end, observers, conservation,
                            steady ? &*steady : nullptr, wall.seconds(), file, std::move(res));
}

template FlowResult<2> run_flow_case_distributed<2>(DriverContext&, const FlowCase<2>&);
template FlowResult<3> run_flow_case_distributed<3>(DriverContext&, const FlowCase<3>&);

}  // namespace mlsale
