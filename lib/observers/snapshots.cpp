#include "observers/snapshots.hpp"

#include "observers/checkpoint.hpp"

namespace mlsale {

template <int Dim>
SnapshotData snapshot_of(const ParticleSet<Dim>& p, const IdealGas& gas) {
  using Model = Euler<Dim>;
  const Index n = p.size();
  SnapshotData s;
  Field pos{"position", {}, Dim}, vol{"volume", {}, 1}, rho{"density", {}, 1},
      vel{"velocity", {}, Dim}, pre{"pressure", {}, 1}, tem{"temperature", {}, 1},
      hh{"smoothing_length", {}, 1};
  for (Index i = 0; i < n; ++i) {
    const auto q = Model::to_primitive(typename Model::State(p.U.col(i)), gas);
    for (int a = 0; a < Dim; ++a) {
      pos.data.push_back(p.x(a, i));
      vel.data.push_back(q[1 + a]);
    }
    vol.data.push_back(p.volume[i]);
    rho.data.push_back(q[0]);
    pre.data.push_back(q[Dim + 1]);
    tem.data.push_back(gas.temperature(q[0], q[Dim + 1]));
    hh.data.push_back(p.h[i]);
  }
  s.fields = {pos, vol, rho, vel, pre, tem, hh};
  s.int_fields.push_back({"kind", std::vector<int>(p.kind.begin(), p.kind.end())});
  return s;
}

template <int Dim>
SnapshotData Snapshots<Dim>::snapshot(const RunView<Dim>& v) const {
  SnapshotData s = snapshot_of(v.particles(), gas_);
  add_restart_data(s, v.op(), v.state(), v.stats(), v.steps_before());
  return s;
}

template <int Dim>
void Snapshots<Dim>::start(const RunView<Dim>& v) {
  clock_ = OutputClock(v.t, interval_, v.t_end);
  if (writer_) writer_->write_snapshot(v.t, snapshot(v));
}

template <int Dim>
void Snapshots<Dim>::observe(const RunView<Dim>& v) {
  // t_end itself is written by finish(), with the exact solution.
  wrote_ = writer_ && clock_.at_output(v.t) && v.t < v.t_end;
  if (wrote_) writer_->write_snapshot(v.t, snapshot(v));
  clock_.advance(v.t);
}

template <int Dim>
std::size_t Snapshots<Dim>::write_now(const RunView<Dim>& v) {
  return writer_ ? writer_->write_snapshot(v.t, snapshot(v)) : 0;
}

template <int Dim>
void Snapshots<Dim>::finish(const RunView<Dim>& v) {
  if (!writer_) return;
  SnapshotData snap = snapshot(v);
  if (exact_) {  // the exact solution beside the numerical one, for plots and checks
    const ParticleSet<Dim>& p = v.particles();
    Field rho{"exact_density", {}, 1}, vel{"exact_velocity", {}, Dim}, pre{"exact_pressure", {}, 1};
    for (Index i = 0; i < p.size(); ++i) {
      const auto qe = exact_(p.x.col(i), v.t);
      rho.data.push_back(qe[0]);
      for (int a = 0; a < Dim; ++a) vel.data.push_back(qe[1 + a]);
      pre.data.push_back(qe[Dim + 1]);
    }
    snap.fields.push_back(rho);
    snap.fields.push_back(vel);
    snap.fields.push_back(pre);
  }
  writer_->write_snapshot(v.t, snap);
}

template SnapshotData snapshot_of<2>(const ParticleSet<2>&, const IdealGas&);
template class Snapshots<2>;
template SnapshotData snapshot_of<3>(const ParticleSet<3>&, const IdealGas&);
template class Snapshots<3>;

}  // namespace mlsale
