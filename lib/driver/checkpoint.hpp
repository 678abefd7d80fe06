#pragma once
// Checkpoint and restart (docs/exit-codes.md, "Restarting"). Every snapshot a flow run writes
// carries what a restart needs besides the visualisation fields: `conserved` (N x nvar, the
// ODE state V_i U_i exactly as integrated), `position_state` (N x Dim, unwrapped positions,
// moving clouds only) and the attributes `last_dt` and `steps`; the root attribute
// `parameters` holds the resolved parameters. `--restart FILE[:INDEX]` rebuilds the cloud and
// the ODE state bit for bit from them.
#include <cstddef>
#include <string>
#include <vector>

#include "io/snapshot.hpp"
#include "semidiscrete/operator.hpp"
#include "time/integrator.hpp"

namespace mlsale {

// "FILE" (last complete snapshot) or "FILE:INDEX" (complete snapshot INDEX, counted from 0;
// negative counts from the end). A FILE that exists under the whole name wins.
struct RestartSource {
  std::string path;
  long index = -1;
};
RestartSource parse_restart(const std::string& spec);

// The root attribute `parameters` (TOML) of the restart file: IoError if the file is missing,
// not HDF5, or has no such attribute.
std::string restart_parameters(const std::string& spec);

// Everything that can make writing `path` fail, checked before any work: the directory must
// exist and be writable, the file must not exist unless `force`, and it must not be the file a
// restart reads from (`restart_spec`, may be empty). IoError / ConfigError naming the path.
void preflight_output(const std::string& path, bool force, const std::string& restart_spec);

template <int Dim>
struct RestartPoint {
  std::string path;
  std::size_t index = 0;  // complete-snapshot index in the file
  Real time = 0;
  Real last_dt = 0;        // 0 if the snapshot was written before the first step
  long steps = 0;          // accepted steps up to this snapshot, over all earlier restarts
  ParticleSet<Dim> cloud;  // positions, volumes, h, kind; U = conserved / volume
  Eigen::Matrix<Real, Dim + 2, Eigen::Dynamic> conserved;   // V_i U_i as integrated
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> position_state;  // empty unless stored
};

// Reads and validates the restart point (IoError for missing or unreadable data, ConfigError
// for an index out of range or a file of another dimension).
template <int Dim>
RestartPoint<Dim> read_restart(const std::string& spec);

// The ODE state of `op` (built on r.cloud) at the restart point, bit for bit as written.
template <int Dim>
std::vector<Real> restart_state(const SemiDiscreteOperator<Dim>& op, const RestartPoint<Dim>& r);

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
