#pragma once
// Start-up Poiseuille flow in a square duct: fluid at rest in the duct |y|, |z| < H/2 (no-slip
// walls, flow along x, axes 1 and 2 across), driven from t = 0 by a uniform body force f (per
// unit mass) along x. u(y, z, t) e_x solves the forced heat equation u_t = ν (u_yy + u_zz) + f
// with u = 0 on the walls and u(·, 0) = 0. In η = y + H/2, ζ = z + H/2 ∈ [0, H]:
//   steady (Boussinesq's single series; White, Viscous Fluid Flow, 3-48):
//     u_s = f/(2ν) η (H − η) − Σ_{n odd} 4 f H² / (ν π³ n³) sin(nπη/H) cosh(nπ(ζ − H/2)/H) /
//     cosh(nπ/2)
//   start-up (double sine series of the heat equation, the modes of the square):
//     u = u_s − Σ_{m, n odd} 16 f H² / (ν π⁴ m n (m² + n²)) sin(mπη/H) sin(nπζ/H)
//         exp(−π² (m² + n²) ν t / H²).
// The single series is summed along whichever of η, ζ lies nearer its walls (the square's
// symmetry), so its terms decay like exp(−nπ d/H), d the larger wall distance; the double series
// stops at the first factor exp(...) below 1e-17, or after m, n = 799. At t ≤ 0 the fluid is at
// rest. f is set by the steady centreline speed U: f = U ν / (c H²), c = u_s(0, 0) ν / (f H²)
// = 0.07367... (centreline_coefficient). The flow rate Q_s = C f H⁴/ν with C = 1/12 − (16/π⁵)
// Σ_{n odd} tanh(nπ/2)/n⁵ = 0.0351443..., i.e. Fanning friction factor times Reynolds number
// (hydraulic diameter H) 1/(2C) = 14.227 (Shah & London 1978).
#include "core/types.hpp"
#include "physics/euler.hpp"

namespace mlsale {

struct DuctStartup {
  Real nu = 1;  // kinematic viscosity
  Real height = 1, centreline_speed = 1, density = 1;
  Real p0 = 1;

  static Real centreline_coefficient();  // u_s(0, 0) ν / (f H²)
  static Real flow_rate_coefficient();   // Q_s ν / (f H⁴)
  Real body_force() const;               // f = U ν / (c H²)
  Real steady_velocity(Real y, Real z) const;
  Real velocity(Real y, Real z, Real t) const;
  Real flow_rate(Real t) const;  // ∫∫ u dy dz over the section
  Euler<3>::Primitive primitive(const Vec<3>& x, Real t) const;
  Real diffusion_time() const { return height * height / nu; }  // H² / ν
};

}  // namespace mlsale
