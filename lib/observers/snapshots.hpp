#pragma once
// Snapshots (design §7): the initial state, every output time before t_end, and the final state
// with the exact solution beside it; each with the restart data of its state (checkpoint.hpp),
// so any snapshot can continue the run. Output times are hard stops whether or not a file is
// written, so a run takes the same steps with and without --out.
#include <functional>

#include "io/snapshot.hpp"
#include "observers/observer.hpp"

namespace mlsale {

template <int Dim>
using ExactSolution = std::function<typename Euler<Dim>::Primitive(const Vec<Dim>&, Real)>;

// The visualisation fields of the particles (position, volume, density, velocity, pressure,
// temperature, smoothing length, kind).
template <int Dim>
SnapshotData snapshot_of(const ParticleSet<Dim>& p, const IdealGas& gas);

template <int Dim>
class Snapshots : public Observer<Dim> {
 public:
  // writer may be null (no --out): then only the output clock runs. exact may be empty.
  Snapshots(SnapshotWriter* writer, const IdealGas& gas, Real interval, ExactSolution<Dim> exact)
      : writer_(writer), gas_(gas), interval_(interval), exact_(std::move(exact)) {}
  Real next_time() const override { return clock_.next(); }
  bool hard_stop() const override { return true; }
  void start(const RunView<Dim>& v) override;
  void observe(const RunView<Dim>& v) override;
  void finish(const RunView<Dim>& v) override;

  // Writes the current state now (a checkpoint, the last good state); its snapshot index.
  std::size_t write_now(const RunView<Dim>& v);
  // Whether the last observe() wrote a snapshot (a checkpoint at that stop reuses it).
  bool wrote_at_last_stop() const { return wrote_; }
  SnapshotWriter* writer() const { return writer_; }

 private:
  SnapshotData snapshot(const RunView<Dim>& v) const;
  SnapshotWriter* writer_;
  IdealGas gas_;
  Real interval_;
  ExactSolution<Dim> exact_;
  OutputClock clock_{0, 0, 0};
  bool wrote_ = false;
};

}  // namespace mlsale
