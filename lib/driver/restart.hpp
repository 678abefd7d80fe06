#pragma once
// Restart (docs/exit-codes.md, "Restarting"): reading back what observers/checkpoint.hpp
// writes into every snapshot, and the checks made before a run writes its file. The file side
// is restart_file.cpp (SnapshotReader only, so the fuzz target links it without the operator);
// the operator side and the output preflight are restart_state.cpp.
#include <cstddef>
#include <string>
#include <vector>

#include "particles/particle_set.hpp"
#include "semidiscrete/operator.hpp"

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

}  // namespace mlsale
