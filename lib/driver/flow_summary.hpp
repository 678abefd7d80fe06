#pragma once
// The end of run_flow_case, serial (flow_case.cpp) or on MPI ranks (flow_case_distributed.cpp):
// the FlowResult, the run's own summary, the error table, each observer's results and the
// file's /summary.
#include <vector>

#include "driver/flow_case.hpp"
#include "driver/initial_state.hpp"
#include "observers/conservation.hpp"
#include "observers/steady_state.hpp"

namespace mlsale {

class SnapshotWriter;

// res: with steady, steady_solve and steady_time set; the rest is filled in here. op is the
// operator on the whole cloud and end the view of the final state (the gathered one on MPI).
template <int Dim>
FlowResult<Dim> summarise_flow_run(DriverContext& ctx, const FlowCase<Dim>& fc,
                                   const InitialCloud<Dim>& ic, const SemiDiscreteOperator<Dim>& op,
                                   const Integrator& integ, const RunView<Dim>& end,
                                   const std::vector<Observer<Dim>*>& observers,
                                   const ConservationMonitor<Dim>& conservation,
                                   const SteadyState<Dim>* steady, double wall_seconds,
                                   SnapshotWriter* file, FlowResult<Dim> res);

}  // namespace mlsale
