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

bool all_digits(const std::string& s, std::size_t from) {
  if (from >= s.size()) return false;
  for (std::size_t k = from; k < s.size(); ++k)
    if (s[k] < '0' || s[k] > '9') return false;
  return true;
}

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// ODE state layout of SemiDiscreteOperator (operator.hpp): [V_i U_i] nvar*N, then for moving
// clouds [x_i] Dim*N (unwrapped) and [V_i] N.
template <int Dim>
void check_layout(const SemiDiscreteOperator<Dim>& op) {
  constexpr int nvar = Dim + 2;
  const Index n = op.particles();
  if (op.size() != n * nvar + (op.moving() ? n * (Dim + 1) : 0))
    throw Error("checkpoint: the operator's ODE state layout is not the one checkpoint.cpp knows");
}

}  // namespace

RestartSource parse_restart(const std::string& spec) {
  RestartSource r;
  r.path = spec;
  std::error_code ec;
  const std::size_t colon = spec.rfind(':');
  if (colon != std::string::npos && colon > 0 && !fs::exists(spec, ec)) {
    const std::size_t from = colon + 1 + (colon + 1 < spec.size() && spec[colon + 1] == '-');
    if (all_digits(spec, from)) {
      r.path = spec.substr(0, colon);
      r.index = std::stol(spec.substr(colon + 1));
    }
  }
  if (r.path.empty()) throw ConfigError("--restart expects FILE or FILE:INDEX, got '" + spec + "'");
  return r;
}

std::string restart_parameters(const std::string& spec) {
  const RestartSource src = parse_restart(spec);
  std::error_code ec;
  if (!fs::is_regular_file(src.path, ec))
    throw IoError("restart file '" + src.path + "' does not exist or is not a regular file");
  const SnapshotReader r(src.path);
  return r.root_attribute("parameters");
}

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
RestartPoint<Dim> read_restart(const std::string& spec) {
  constexpr int nvar = Dim + 2;
  const RestartSource src = parse_restart(spec);
  std::error_code ec;
  if (!fs::is_regular_file(src.path, ec))
    throw IoError("restart file '" + src.path + "' does not exist or is not a regular file");
  const SnapshotReader r(src.path);
  if (r.dim() != Dim)
    throw ConfigError("restart file " + src.path + " is " + std::to_string(r.dim()) +
                      "-D, this driver is " + std::to_string(Dim) + "-D");
  const long count = static_cast<long>(r.count());
  if (count == 0) throw IoError("restart file " + src.path + " has no complete snapshot");
  const long idx = src.index < 0 ? count + src.index : src.index;
  if (idx < 0 || idx >= count)
    throw ConfigError("--restart " + spec + ": snapshot index " + std::to_string(src.index) +
                      " out of range, the file has " + std::to_string(count) +
                      " complete snapshots (0 to " + std::to_string(count - 1) + ")");
  RestartPoint<Dim> p;
  p.path = src.path;
  p.index = static_cast<std::size_t>(idx);
  const std::string where = src.path + " snapshot " + std::to_string(idx);
  p.time = r.time(p.index);
  if (!r.has_attribute(p.index, "steps") || !r.has_attribute(p.index, "last_dt"))
    throw IoError(where + " has no restart data (attributes steps, last_dt)");
  p.steps = static_cast<long>(r.attribute(p.index, "steps"));
  p.last_dt = r.attribute(p.index, "last_dt");
  if (!std::isfinite(p.time) || !(p.last_dt >= 0) || !std::isfinite(p.last_dt) || p.steps < 0)
    throw IoError(where + ": bad restart attributes (time " + fmt(p.time) + ", last_dt " +
                  fmt(p.last_dt) + ", steps " + std::to_string(p.steps) + ")");

  const auto names = r.field_names(p.index);
  auto has = [&](const std::string& n) {
    for (const auto& s : names)
      if (s == n) return true;
    return false;
  };
  for (const char* need : {"position", "volume", "smoothing_length", "conserved", "kind"})
    if (!has(need)) throw IoError(where + " has no field '" + need + "' (not a restart point)");
  const Field x = r.read_field(p.index, "position");
  const Field vol = r.read_field(p.index, "volume");
  const Field h = r.read_field(p.index, "smoothing_length");
  const Field cons = r.read_field(p.index, "conserved");
  const IntField kind = r.read_int_field(p.index, "kind");
  const std::size_t n = vol.rows();
  auto expect = [&](const std::string& name, std::size_t rows, int comps, int want) {
    if (rows != n || comps != want)
      throw IoError(where + ": field '" + name + "' is " + std::to_string(rows) + " x " +
                    std::to_string(comps) + ", expected " + std::to_string(n) + " x " +
                    std::to_string(want));
  };
  if (n == 0) throw IoError(where + " has no particles");
  expect("volume", vol.rows(), vol.components, 1);
  expect("position", x.rows(), x.components, Dim);
  expect("smoothing_length", h.rows(), h.components, 1);
  expect("conserved", cons.rows(), cons.components, nvar);
  expect("kind", kind.data.size(), 1, 1);

  const Index N = static_cast<Index>(n);
  p.cloud.resize(N);
  p.conserved.resize(nvar, N);
  for (Index i = 0; i < N; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    for (int a = 0; a < Dim; ++a) p.cloud.x(a, i) = x.data[k * Dim + a];
    p.cloud.volume[i] = vol.data[k];
    p.cloud.h[i] = h.data[k];
    p.cloud.kind[k] = kind.data[k];
    if (!(vol.data[k] > 0) || !(h.data[k] > 0) || !std::isfinite(vol.data[k]) ||
        !std::isfinite(h.data[k]))
      throw IoError(where + ": particle " + std::to_string(i) + " has volume " + fmt(vol.data[k]) +
                    ", smoothing length " + fmt(h.data[k]));
    for (int v = 0; v < nvar; ++v) {
      p.conserved(v, i) = cons.data[k * nvar + v];
      p.cloud.U(v, i) = p.conserved(v, i) / p.cloud.volume[i];
    }
    if (!p.cloud.U.col(i).allFinite() || !p.cloud.x.col(i).allFinite())
      throw IoError(where + ": particle " + std::to_string(i) + " has non-finite data");
  }
  if (has("position_state")) {
    const Field xs = r.read_field(p.index, "position_state");
    expect("position_state", xs.rows(), xs.components, Dim);
    p.position_state.resize(Dim, N);
    for (Index i = 0; i < N; ++i)
      for (int a = 0; a < Dim; ++a)
        p.position_state(a, i) = xs.data[static_cast<std::size_t>(i) * Dim + a];
  }
  return p;
}

template <int Dim>
std::vector<Real> restart_state(const SemiDiscreteOperator<Dim>& op, const RestartPoint<Dim>& r) {
  constexpr int nvar = Dim + 2;
  check_layout(op);
  const Index n = op.particles();
  if (n != r.cloud.size())
    throw Error("restart: operator has " + std::to_string(n) + " particles, the file " +
                std::to_string(r.cloud.size()));
  std::vector<Real> y = op.initial_state();  // volumes and wrapped positions from the cloud
  for (Index i = 0; i < n; ++i)
    for (int v = 0; v < nvar; ++v) y[i * nvar + v] = r.conserved(v, i);
  if (op.moving() && r.position_state.cols() == n)
    for (Index i = 0; i < n; ++i)
      for (int a = 0; a < Dim; ++a) y[n * nvar + i * Dim + a] = r.position_state(a, i);
  return y;
}

template <int Dim>
void add_restart_data(SnapshotData& s, const SemiDiscreteOperator<Dim>& op,
                      const std::vector<Real>& y, const IntegratorStats& st, long steps_before) {
  constexpr int nvar = Dim + 2;
  check_layout(op);
  const Index n = op.particles();
  Field cons{"conserved", std::vector<double>(y.begin(), y.begin() + n * nvar), nvar};
  s.fields.push_back(std::move(cons));
  if (op.moving()) {
    Field xs{"position_state",
             std::vector<double>(y.begin() + n * nvar, y.begin() + n * (nvar + Dim)), Dim};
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

template RestartPoint<2> read_restart<2>(const std::string&);
template std::vector<Real> restart_state<2>(const SemiDiscreteOperator<2>&, const RestartPoint<2>&);
template void add_restart_data<2>(SnapshotData&, const SemiDiscreteOperator<2>&,
                                  const std::vector<Real>&, const IntegratorStats&, long);

}  // namespace mlsale
