#include "driver/flow_physics_params.hpp"

#include <cmath>

namespace mlsale {

const SettingsTable<ReferenceFlow>& flow_physics_table() {
  using R = ReferenceFlow;
  static const SettingsTable<R> table =
      SettingsTable<R>("")
          .real("re", &R::re, "Reynolds number", 1e-6, 1e8)
          .real("mach", &R::mach, "Mach number", 1e-4, 10.0)
          .real("prandtl", &R::prandtl, "Prandtl number", 1e-3, 1e3);
  return table;
}

void declare_flow_physics_parameters(Params& p, const FlowPhysicsKeys& keys) {
  ReferenceFlow defaults;
  defaults.re = keys.re;
  defaults.mach = keys.mach;
  using O = SettingsTable<ReferenceFlow>::Override;
  flow_physics_table().declare(p, defaults,
                               {{"re", O{keys.re_doc, keys.re_min, keys.re_max}},
                                {"mach", O{keys.mach_doc, keys.mach_min, keys.mach_max}}});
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
  flow_physics_table().read_all(p, r);
  return r;
}

}  // namespace mlsale
