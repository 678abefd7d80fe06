#pragma once
// run_flow_case on several MPI ranks (issue 21, first version; docs/scaling.md). run_flow_case
// calls it when the run has more than one rank. The same pipeline as the serial one, with:
//   - the whole cloud and its operator built on every rank (the method choice, the neighbour
//     graph the decomposition cuts, and the observers' view of the gathered state);
//   - the time loop on lib/parallel's DistributedOperator (owned particles, halo exchange before
//     each evaluation) and ERKStep on NVECTOR_PARALLEL;
//   - at every observer stop the state gathered onto every rank (MPI_Allgatherv), the observers
//     run on it everywhere, and rank 0 alone writes the file, the report and the summary; stop
//     times and the stop decision come from rank 0 (its progress observer reads a wall clock).
// Refused with a ConfigError for now: restarts, moving clouds, boundaries (walls, inflow) and
// implicit methods (IMEX, steady).
#include "driver/flow_case.hpp"

namespace mlsale {

template <int Dim>
FlowResult<Dim> run_flow_case_distributed(DriverContext& ctx, const FlowCase<Dim>& fc);

}  // namespace mlsale
