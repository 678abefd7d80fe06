#pragma once
// Start-up plane Couette flow: fluid at rest between no-slip walls at y = 0 (fixed) and y = H,
// which moves with speed U along x from t = 0+. The velocity u(y, t) e_x solves the heat
// equation u_t = ν u_yy with u(0, t) = 0, u(H, t) = U, u(y, 0) = 0; separating the steady
// profile U y/H and expanding the rest in the sine modes of the slab (Carslaw & Jaeger 1959,
// ch. III) gives
//   u(y, t) = U [ y/H + Σ_{n≥1} 2 (−1)^n / (nπ) sin(nπ y/H) exp(−n² π² ν t / H²) ].
// The series stops at the first factor exp(−n² π² ν t / H²) below 1e-17 (the remaining terms
// are smaller than rounding), or after n = 399: at ν t / H² ≥ 2.5e-5 the cut-off comes first.
// At t ≤ 0 the fluid is at rest. Flow along axis 0, walls normal to axis `normal` (any Dim ≥ 2).
#include "core/types.hpp"
#include "physics/euler.hpp"

namespace mlsale {

template <int Dim>
struct CouetteStartup {
  Real nu = 1;  // kinematic viscosity
  Real height = 1, wall_speed = 1, density = 1;
  Real p0 = 1;
  int normal = Dim - 1;  // wall-normal axis

  // u at distance y from the fixed wall.
  Real velocity(Real y, Real t) const;
  typename Euler<Dim>::Primitive primitive(const Vec<Dim>& x, Real t) const;
  Real diffusion_time() const { return height * height / nu; }  // H² / ν
};

}  // namespace mlsale
