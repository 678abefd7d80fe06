#include "driver/checkpoint.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/errors.hpp"
#include "driver/signals.hpp"

namespace mlsale {

namespace fs = std::filesystem;

namespace {

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

void preflight_output(const std::string& path, bool force, const std::string& restart_spec) {
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw IoError("output directory '" + dir.string() + "' does not exist or is not a directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw IoError("output directory '" + dir.string() + "' is not writable");
  if (!restart_spec.empty()) {
    const RestartSource src = parse_restart(restart_spec);
    if (fs::exists(path, ec) && fs::equivalent(path, src.path, ec))
      throw ConfigError("--restart reads " + src.path +
                        ", the run would overwrite it: pass another --out directory");
  }
  if (fs::exists(path, ec) && !force)
    throw IoError(path + " exists; pass --force to overwrite (nothing was run)");
  if (fs::exists(path, ec) && ::access(path.c_str(), W_OK) != 0)
    throw IoError(path + " exists and is not writable");
}

template <int Dim>
std::vector<Real> restart_state(const SemiDiscreteOperator<Dim>& op, const RestartPoint<Dim>& r) {
  const StateLayout<Dim>& L = op.layout();
  const Index n = L.n;
  if (n != r.cloud.size())
    throw Error("restart: operator has " + std::to_string(n) + " particles, the file " +
                std::to_string(r.cloud.size()));
  std::vector<Real> y = op.initial_state();  // volumes and wrapped positions from the cloud
  for (Index i = 0; i < n; ++i)
    for (int v = 0; v < L.nvar; ++v) y[L.conserved(i, v)] = r.conserved(v, i);
  if (L.moving && r.position_state.cols() == n)
    for (Index i = 0; i < n; ++i)
      for (int a = 0; a < Dim; ++a) y[L.position(i, a)] = r.position_state(a, i);
  return y;
}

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

template std::vector<Real> restart_state<2>(const SemiDiscreteOperator<2>&, const RestartPoint<2>&);
template void add_restart_data<2>(SnapshotData&, const SemiDiscreteOperator<2>&,
                                  const std::vector<Real>&, const IntegratorStats&, long);

}  // namespace mlsale
