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
#include "driver/restart.hpp"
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

// The distributed diffusion preconditioner (DistributedOperator): schwarz (default) or
// block_jacobi, from the environment variable MLSALE_MPI_PRECONDITIONER. Schwarz by default:
// on Taylor-Green 64^2 at Re 1 (IMEX, adaptive) GMRES took 2.24 iterations per Newton
// iteration serially, 2.82 / 2.90 at 2 / 4 ranks with Schwarz and 7.39 / 7.93 with
// block-Jacobi (docs/scaling.md).
template <int Dim>
typename parallel::DistributedOperator<Dim>::Preconditioner mpi_preconditioner() {
  using P = typename parallel::DistributedOperator<Dim>::Preconditioner;
  const char* s = std::getenv("MLSALE_MPI_PRECONDITIONER");
  if (!s || std::string(s) == "schwarz") return P::schwarz;
  if (std::string(s) == "block_jacobi") return P::block_jacobi;
  throw ConfigError("MLSALE_MPI_PRECONDITIONER must be block_jacobi or schwarz");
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
  if (dop.has_preconditioner())
    mpi.set("preconditioner",
            dop.preconditioner() == parallel::DistributedOperator<Dim>::Preconditioner::schwarz
                ? "schwarz"
                : "block_jacobi");
  mpi.set("per_rank", per_rank);
  ctx.summary.set("mpi", mpi);
}

// What the distributed integrators cannot do yet, as a ConfigError naming the key. IMEX runs
// matrix-free (GMRES, J v by differences, block-Jacobi of the diffusion preconditioner:
// DistributedOperator); everything that needs the assembled Jacobian is serial.
void check_distributed_method(const IntegratorSettings& is) {
  const auto refuse = [](const std::string& what) {
    throw ConfigError("MPI runs: " + what + " is not distributed yet (issue 21)");
  };
  if (is.method == IntegratorMethod::steady)
    refuse("integrator.method = steady (KLU factors of the assembled steady Jacobian)");
  if (is.method != IntegratorMethod::imex) return;
  if (is.split == SplitKind::acoustic)
    refuse("integrator.split = acoustic (its preconditioner is the assembled Jacobian)");
  if (is.linear_solver == LinearSolverKind::direct)
    refuse("integrator.linear_solver = direct (KLU on the assembled Jacobian); use gmres or auto");
  if (is.preconditioner == PreconditionerKind::jacobian)
    refuse("integrator.preconditioner = jacobian (KLU of I - gamma J); use diffusion or auto");
  if (is.jtimes == JacobianTimes::assembled)
    refuse("integrator.jtimes = assembled (the CSR Jacobian); use dq");
}

// This rank's owned part of a whole (serial-order) state, in the order of dec.owned().
std::vector<Real> owned_of_global(const parallel::Decomposition& dec,
                                  const std::vector<Real>& global) {
  const int nvar = static_cast<int>(global.size() / static_cast<std::size_t>(dec.global_size()));
  std::vector<Real> y(static_cast<std::size_t>(dec.owned_size() * nvar));
  const std::vector<Index>& g = dec.local_to_global();
  const std::vector<Index>& owned = dec.owned();
  for (std::size_t k = 0; k < owned.size(); ++k) {
    const auto at = global.begin() + g[static_cast<std::size_t>(owned[k])] * nvar;
    std::copy(at, at + nvar, y.begin() + static_cast<std::ptrdiff_t>(k) * nvar);
  }
  return y;
}

}  // namespace

template <int Dim>
FlowResult<Dim> run_flow_case_distributed(DriverContext& ctx, const FlowCase<Dim>& fc) {
  const Params& P = ctx.params;
  std::ostream& out = ctx.report();
  const bool root = parallel::is_root();
  const SchemeSettings requested = scheme_from_parameters(P);
  if (ctx.writes_output() && root) preflight_output(ctx.output_path("h5"), ctx.force, ctx.restart);
  // A restart: every rank reads the (one, gathered) file and keeps its own part of the state
  // once the decomposition is made, so the rank count of the run that wrote it does not matter.
  std::optional<RestartPoint<Dim>> restart;
  if (!ctx.restart.empty()) restart = read_restart<Dim>(ctx.restart);
  const Real t0 = restart ? restart->time : 0.0, t_end = P.get_real("t_end");
  const long steps_before = restart ? restart->steps : 0;

  // The whole cloud and its operator, on every rank.
  const InitialCloud<Dim> ic =
      initial_cloud<Dim>(ctx, fc, requested, restart ? &*restart : nullptr);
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
  check_distributed_method(is);
  if (restart) resume_settings(is, *restart, out);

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
  dop.set_preconditioner(mpi_preconditioner<Dim>());
  Integrator integ(dop, t0,
                   restart ? owned_of_global(dec, restart_state(op, *restart))
                           : dop.owned_part(local_op.initial_state()),
                   is);
  out << "integrator: " << integ.describe() << "\n";
  out << "MPI: " << dec.ranks() << " ranks, Morton decomposition, " << dec.layers()
      << " halo layers, set-up " << setup.seconds() << " s";
  if (is.method == IntegratorMethod::imex)
    out << ", preconditioner "
        << (dop.preconditioner() == parallel::DistributedOperator<Dim>::Preconditioner::schwarz
                ? "restricted additive Schwarz (the local factor, halo exchanged)"
                : "block-Jacobi (each rank's owned block)");
  out << "\n";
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
    return RunView<Dim>(at, t_end, op, integ, steps_before, global);
  };
  // As the serial run: a fixed IMEX step resets ARKODE at every output time, where a restart
  // starts afresh (flow_case.cpp, integrate()).
  loop.reset_at_hard_stops = is.fixed_dt > 0 && is.method == IntegratorMethod::imex;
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
