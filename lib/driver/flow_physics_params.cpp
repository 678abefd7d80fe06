#include "driver/flow_physics_params.hpp"

#include <cmath>

namespace mlsale {

void declare_flow_physics_parameters(Params& p, const FlowPhysicsKeys& keys) {
  p.declare_real("re", keys.re, keys.re_doc, keys.re_min, keys.re_max);
  p.declare_real("mach", keys.mach, keys.mach_doc, keys.mach_min, keys.mach_max);
  p.declare_real("prandtl", 0.72, "Prandtl number", 1e-3, 1e3);
}

Real ReferenceFlow::viscosity() const { return speed * length / re; }

Real ReferenceFlow::pressure() const {
  return density * speed * speed / (gamma * std::pow(mach, 2));
}

Real ReferenceFlow::temperature() const { return gas().temperature(density, pressure()); }

Real ReferenceFlow::sound_speed() const { return speed / mach; }

template <int Dim>
FlowPhysics<Dim> ReferenceFlow::physics() const {
  FlowPhysics<Dim> f;
  f.gas = gas();
  f.mu = density * viscosity();
  f.prandtl = prandtl;
  return f;
}

template FlowPhysics<2> ReferenceFlow::physics<2>() const;
template FlowPhysics<3> ReferenceFlow::physics<3>() const;

ReferenceFlow reference_flow_from_parameters(const Params& p, Real speed, Real length) {
  ReferenceFlow r;
  r.speed = speed;
  r.length = length;
  r.re = p.get_real("re");
  r.mach = p.get_real("mach");
  r.prandtl = p.get_real("prandtl");
  return r;
}

}  // namespace mlsale
