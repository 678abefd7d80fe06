#include "observers/checkpoint.hpp"

#include <cmath>
#include <cstdio>

#include "core/errors.hpp"
#include "observers/signals.hpp"

namespace mlsale {

namespace {

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

template <int Dim>
void add_restart_data(SnapshotData& s, const SemiDiscreteOperator<Dim>& op,
                      const std::vector<Real>& y, const IntegratorStats& st, long steps_before) {
  const StateLayout<Dim>& L = op.layout();
  Field cons{"conserved", std::vector<double>(y.begin(), y.begin() + L.conserved_size()), L.nvar};
  s.fields.push_back(std::move(cons));
  if (L.moving) {
    Field xs{"position_state",
             std::vector<double>(y.begin() + L.positions_begin(), y.begin() + L.positions_end()),
             Dim};
    s.fields.push_back(std::move(xs));
  }
  if (op.smoothing_length_ratio().size() > 0) {  // scheme.smoothing_length = volume
    const Eigen::VectorXd& r = op.smoothing_length_ratio();
    s.fields.push_back(
        Field{"smoothing_length_ratio", std::vector<double>(r.data(), r.data() + r.size()), 1});
  }
  s.attributes["last_dt"] = st.last_dt;
  s.attributes["steps"] = static_cast<double>(steps_before + st.steps);
}

Real resume_output_clock(Real t0, Real first, Real step) {
  Real next = first;
  if (!(step > 0)) return next;
  while (t0 >= next * (1 - 1e-12)) next += step;
  return next;
}

std::string interrupt_message(const std::string& driver, int sig, Real t, long steps,
                              const std::string& checkpoint_path, std::size_t snapshot) {
  std::string m = "interrupted by " + signal_name(sig) + " at t = " + fmt(t) + " (step " +
                  std::to_string(steps) + ")";
  if (checkpoint_path.empty()) return m + "; no --out, nothing written";
  return m + "; checkpoint written to " + checkpoint_path + " (snapshot " +
         std::to_string(snapshot) + "); continue with: " + driver + " --restart " +
         checkpoint_path + " --out OTHER_DIR";
}

template void add_restart_data<2>(SnapshotData&, const SemiDiscreteOperator<2>&,
                                  const std::vector<Real>&, const IntegratorStats&, long);
template void add_restart_data<3>(SnapshotData&, const SemiDiscreteOperator<3>&,
                                  const std::vector<Real>&, const IntegratorStats&, long);

}  // namespace mlsale
