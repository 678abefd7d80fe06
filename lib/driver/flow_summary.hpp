#pragma once
// What run_flow_case shares between the serial run (flow_case.cpp) and the MPI ranks
// (flow_case_distributed.cpp): the time loop, and the end of the run (the FlowResult, the run's
// own summary, the error table, each observer's results and the file's /summary).
#include <functional>
#include <string>
#include <vector>

#include "driver/flow_case.hpp"
#include "driver/initial_state.hpp"
#include "observers/conservation.hpp"
#include "observers/snapshots.hpp"
#include "observers/steady_state.hpp"

namespace mlsale {

class SnapshotWriter;

// How the time loop sees one run. Serially `view` reads the integrator's state and the stops are
// the observers' own; on MPI ranks `view` gathers the whole state (a collective call, made on
// every rank) and `agree` / `agree_halt` take rank 0's stop and end for all ranks.
template <int Dim>
struct RunLoop {
  std::string name;  // for messages
  std::function<RunView<Dim>(Real t)> view;
  std::function<Stop(Stop)> agree = [](Stop s) { return s; };
  std::function<bool(bool)> agree_halt = [](bool halt) { return halt; };
  bool reset_at_hard_stops = false;  // fixed-step IMEX: a hard stop is a restart point
};

// From t0 to t_end (or a steady state), stopping where the observers ask (next_stop: the
// earliest wish, landing exactly on the earliest hard one) and calling all of them at every stop.
// A numerical or geometry failure writes the last good state before it propagates. Returns the
// final time.
template <int Dim>
Real integrate(const RunLoop<Dim>& loop, Integrator& integ,
               const std::vector<Observer<Dim>*>& observers, Snapshots<Dim>& snapshots, Real t0,
               Real t_end);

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
