#include "semidiscrete/flow_physics.hpp"

#include <cmath>

#include "core/errors.hpp"

namespace mlsale {

template <int Dim>
void FlowPhysics<Dim>::validate() const {
  if (!(mu >= 0) || !std::isfinite(mu)) throw ConfigError("physics: mu must be >= 0 and finite");
  if (!(prandtl > 0) || !std::isfinite(prandtl)) throw ConfigError("physics: prandtl must be > 0");
  if (!(bulk_ratio >= 0)) throw ConfigError("physics: bulk viscosity ratio must be >= 0");
  if (viscosity_law == ViscosityLaw::sutherland && (!(T_ref > 0) || !(sutherland_S >= 0)))
    throw ConfigError("physics: Sutherland law needs T_ref > 0 and S >= 0");
}

template struct FlowPhysics<2>;
template struct FlowPhysics<3>;

}  // namespace mlsale
