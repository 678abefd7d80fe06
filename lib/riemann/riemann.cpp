#include "riemann/riemann.hpp"

#include "core/errors.hpp"

namespace mlsale {

RiemannSolver riemann_solver_from_string(const std::string& name) {
  if (name == "central") return RiemannSolver::central;
  if (name == "rusanov") return RiemannSolver::rusanov;
  if (name == "hllc") return RiemannSolver::hllc;
  if (name == "roe") return RiemannSolver::roe;
  throw ConfigError("unknown Riemann solver '" + name +
                    "'; valid names: central, rusanov, hllc, roe");
}

const char* to_string(RiemannSolver s) {
  switch (s) {
    case RiemannSolver::central:
      return "central";
    case RiemannSolver::rusanov:
      return "rusanov";
    case RiemannSolver::hllc:
      return "hllc";
    case RiemannSolver::roe:
      return "roe";
  }
  return "?";
}

WaveSpeedEstimate wave_speed_estimate_from_string(const std::string& name) {
  if (name == "davis") return WaveSpeedEstimate::davis;
  if (name == "einfeldt") return WaveSpeedEstimate::einfeldt;
  if (name == "pressure") return WaveSpeedEstimate::pressure;
  throw ConfigError("unknown wave speed estimate '" + name +
                    "'; valid names: davis, einfeldt, pressure");
}

const char* to_string(WaveSpeedEstimate e) {
  switch (e) {
    case WaveSpeedEstimate::davis:
      return "davis";
    case WaveSpeedEstimate::einfeldt:
      return "einfeldt";
    case WaveSpeedEstimate::pressure:
      return "pressure";
  }
  return "?";
}

}  // namespace mlsale
