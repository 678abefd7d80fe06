#pragma once
// The physics preamble every flow driver shares: the keys re, mach and prandtl, and the
// nondimensional reference state they define. Reference density ρ0 = 1, speed U and length L
// of the case, an ideal gas with γ = 1.4 and R = 1 (every driver today; γ is not a key):
//   ν = U L / Re,   μ = ρ0 ν,   c0 = U / Ma,   p0 = ρ0 U² / (γ Ma²) = ρ0 c0² / γ,   T0 = p0 / (ρ0
//   R).
// The keys are flow_physics_table()'s, declared by declare_flow_physics_parameters: directly by
// the drivers with their own ranges (cavity, cylinder), through declare_viscous_parameters
// (driver.hpp, which also declares check.velocity_rel) by the others.
#include <string>

#include "params/params.hpp"
#include "params/settings_table.hpp"
#include "semidiscrete/operator.hpp"

namespace mlsale {

// Default, help text and range of re and of mach (aggregate order).
struct FlowPhysicsKeys {
  double re = 1;
  std::string re_doc = "Reynolds number";
  double re_min = 1e-6, re_max = 1e8;
  double mach = 0.1;
  std::string mach_doc = "Mach number";
  double mach_min = 1e-4, mach_max = 10.0;
};

struct ReferenceFlow {
  Real gamma = 1.4;
  Real density = 1, speed = 1, length = 1;
  Real re = 1, mach = 0.1, prandtl = 0.72;

  IdealGas gas() const { return IdealGas(gamma); }
  Real viscosity() const;    // kinematic ν = U L / Re
  Real pressure() const;     // p0 = ρ0 U² / (γ Ma²)
  Real temperature() const;  // T0 = p0 / (ρ0 R)
  Real sound_speed() const;  // c0 = U / Ma
  // The gas, μ = ρ0 ν and the Prandtl number; the rest (body force, sources) at their defaults.
  template <int Dim>
  FlowPhysics<Dim> physics() const;
};

// The keys re, mach and prandtl (top level, no section) of a ReferenceFlow; its defaults are
// the table's, a driver's own defaults, help and ranges come from FlowPhysicsKeys.
const SettingsTable<ReferenceFlow>& flow_physics_table();

// re, mach and prandtl from p, with the case's reference speed and length.
// Declares re, mach and prandtl (default 0.72, range [1e-3, 1e3]) from flow_physics_table().
void declare_flow_physics_parameters(Params& p, const FlowPhysicsKeys& keys);
ReferenceFlow reference_flow_from_parameters(const Params& p, Real speed = 1, Real length = 1);

}  // namespace mlsale
