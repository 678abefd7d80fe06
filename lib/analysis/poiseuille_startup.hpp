#pragma once
// Start-up plane Poiseuille flow: fluid at rest between no-slip walls at y = 0 and y = H, driven
// from t = 0 by a uniform body force f (per unit mass) along x. u(y, t) e_x solves
// u_t = ν u_yy + f with u(0, t) = u(H, t) = 0, u(y, 0) = 0; the steady parabola
// f/(2ν) y (H − y) minus its sine expansion in the modes of the slab (Carslaw & Jaeger 1959,
// ch. III; only odd modes, the parabola being symmetric about H/2) gives
//   u(y, t) = f/(2ν) y (H − y) − Σ_{n odd} 4 f H² / (ν π³ n³) sin(nπ y/H) exp(−n² π² ν t / H²).
// f = 8 ν U / H² sets the steady centreline speed to U. The series stops at the first factor
// exp(−n² π² ν t / H²) below 1e-17, or after n = 799. At t ≤ 0 the fluid is at rest.
// Flow along axis 0, walls normal to axis `normal` (any Dim ≥ 2).
#include "core/types.hpp"
#include "physics/euler.hpp"

namespace mlsale {

template <int Dim>
struct PoiseuilleStartup {
  Real nu = 1;  // kinematic viscosity
  Real height = 1, centreline_speed = 1, density = 1;
  Real p0 = 1;
  int normal = Dim - 1;  // wall-normal axis

  Real body_force() const;  // f = 8 ν U / H²
  Real velocity(Real y, Real t) const;
  typename Euler<Dim>::Primitive primitive(const Vec<Dim>& x, Real t) const;
  Real diffusion_time() const { return height * height / nu; }  // H² / ν
};

}  // namespace mlsale
