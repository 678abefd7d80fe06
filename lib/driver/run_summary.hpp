#pragma once
// The record of a flow run: its HDF5 file, the statistics and results in the summary (the JSON
// line of --summary-json, /summary in the file) and the report on stdout.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "driver/flow_case.hpp"
#include "io/snapshot.hpp"
#include "observers/error_history.hpp"
#include "observers/steady_state.hpp"

namespace mlsale {

// out_dir/<name>.h5 with the root attributes (design §7), or nothing without --out.
template <int Dim>
std::optional<SnapshotWriter> open_run_file(const DriverContext& ctx, const SchemeSettings& scheme);

// Counters of the integrator and the operator's geometry (summary key `statistics`).
template <int Dim>
JsonValue run_statistics(const IntegratorStats& st, const SemiDiscreteOperator<Dim>& op);

template <int Dim>
struct RunEnd {
  Real t = 0, t_end = 0;
  double wall_seconds = 0;
  std::vector<Real> drift;                   // ConservationMonitor::drift()
  const SteadyState<Dim>* steady = nullptr;  // null: no steady-state criterion
};

// Summary keys, report lines and /summary numbers of the run itself (not of its observers).
template <int Dim>
std::map<std::string, double> summarise_run(DriverContext& ctx, const SemiDiscreteOperator<Dim>& op,
                                            const Integrator& integ, const SchemeSettings& scheme,
                                            const RunEnd<Dim>& end);

// The error table against the exact solution at t: report, summary `errors`, metrics and numbers.
void report_errors(DriverContext& ctx, const FlowErrors& e, Real t,
                   std::map<std::string, double>& numbers);

}  // namespace mlsale
