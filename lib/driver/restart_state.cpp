#include <unistd.h>

#include <filesystem>

#include "core/errors.hpp"
#include "driver/restart.hpp"

// The operator side of restart.hpp (the ODE state of a restart point) and the output preflight.
namespace mlsale {

namespace fs = std::filesystem;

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

template std::vector<Real> restart_state<2>(const SemiDiscreteOperator<2>&, const RestartPoint<2>&);
template std::vector<Real> restart_state<3>(const SemiDiscreteOperator<3>&, const RestartPoint<3>&);

}  // namespace mlsale
