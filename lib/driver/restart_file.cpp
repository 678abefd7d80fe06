#include "driver/restart.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "core/errors.hpp"
#include "io/snapshot.hpp"

// The restart-file side of restart.hpp: only SnapshotReader and ParticleSet, so the fuzz
// target (tests/fuzz/fuzz_restart.cpp) links it without the operator.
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
  // The step count is stored as a double: check it is a count before converting (a corrupt
  // value outside long's range would make the conversion undefined; found by the fuzzer).
  const double steps = r.attribute(p.index, "steps");
  p.last_dt = r.attribute(p.index, "last_dt");
  const bool steps_ok = steps >= 0 && steps <= 9007199254740992.0 && std::floor(steps) == steps;
  if (!std::isfinite(p.time) || !(p.last_dt >= 0) || !std::isfinite(p.last_dt) || !steps_ok)
    throw IoError(where + ": bad restart attributes (time " + fmt(p.time) + ", last_dt " +
                  fmt(p.last_dt) + ", steps " + fmt(steps) + ")");
  p.steps = static_cast<long>(steps);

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
  if (has("smoothing_length_ratio")) {  // scheme.smoothing_length = volume (operator.cpp)
    const Field hr = r.read_field(p.index, "smoothing_length_ratio");
    expect("smoothing_length_ratio", hr.rows(), hr.components, 1);
    p.cloud.h_ratio = Eigen::Map<const Eigen::VectorXd>(hr.data.data(), N);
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

template RestartPoint<2> read_restart<2>(const std::string&);
template RestartPoint<3> read_restart<3>(const std::string&);

}  // namespace mlsale
