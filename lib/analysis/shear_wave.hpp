#pragma once
// A decaying transverse shear wave on the periodic box of side L, k = 2π/L:
//   v = V sin(k x) exp(−ν k² t),   every other velocity component 0,   ρ = ρ0,   p = p0.
// v depends on x only, so ∇·u = 0 and (u·∇)u = 0: the momentum equation reduces to
// v_t = ν v_xx, which this satisfies exactly (Stokes' first problem in its periodic form). In
// the compressible equations viscous heating μ v_x² raises p at O((γ − 1) Ma²) relative, the
// model floor of the comparison. Any Dim ≥ 2 (the wave varies along x, moves along y).
#include "core/types.hpp"
#include "physics/euler.hpp"

namespace mlsale {

template <int Dim>
struct ShearWave {
  static_assert(Dim >= 2, "ShearWave: the wave needs two directions");
  Real amplitude = 1;  // V
  Real nu = 1;         // kinematic viscosity
  Real length = 1, density = 1;
  Real p0 = 1;

  Real wavenumber() const;
  Real decay(Real t) const;  // exp(−ν k² t)
  Vec<Dim> velocity(const Vec<Dim>& x, Real t) const;
  typename Euler<Dim>::Primitive primitive(const Vec<Dim>& x, Real t) const;
  // Root mean square of |u| over the box: V exp(−ν k² t) / √2.
  Real velocity_rms(Real t) const;
};

}  // namespace mlsale
