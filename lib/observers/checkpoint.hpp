#pragma once
// Checkpoints (docs/exit-codes.md, "Restarting"): what the snapshot observer writes and the
// signal checkpoint says. Every snapshot a flow run writes carries what a restart needs besides the
// visualisation fields: `conserved` (N x nvar, the ODE state V_i U_i exactly as integrated),
// `position_state` (N x Dim, unwrapped positions, moving clouds only) and the attributes `last_dt`
// and `steps`; the root attribute `parameters` holds the resolved parameters. `--restart
// FILE[:INDEX]` rebuilds the cloud and the ODE state bit for bit from them (lib/driver/restart.hpp
// reads them back).
#include <cstddef>
#include <string>
#include <vector>

#include "io/snapshot.hpp"
#include "semidiscrete/operator.hpp"
#include "time/integrator.hpp"

namespace mlsale {

// Adds the restart fields and attributes of state y to a snapshot.
template <int Dim>
void add_restart_data(SnapshotData& s, const SemiDiscreteOperator<Dim>& op,
                      const std::vector<Real>& y, const IntegratorStats& st, long steps_before);

// The run loop's next output time after a restart at t0: the same sequence first, first +
// step, ... (accumulated the same way) that an uninterrupted run has reached at t0.
Real resume_output_clock(Real t0, Real first, Real step);

// Message of the Interrupted exception.
std::string interrupt_message(const std::string& driver, int sig, Real t, long steps,
                              const std::string& checkpoint_path, std::size_t snapshot);

}  // namespace mlsale
