#pragma once
// HLLC flux (Toro, Spruce & Speares 1994; Toro 2009 §10.4) for an interface moving with
// velocity w. The approximate Riemann fan has waves S_L ≤ S* ≤ S_R and states
// U_L, U*L, U*R, U_R; the interface travels along the ray x/t = ξ = w·n, so the ALE flux is the
// flux of the fan on that ray (integral form of Eq. 5 over the moving interface):
//   G = F(ξ) − ξ U(ξ),  F(ξ) = F_K + S_K (U*K − U_K) in a star region (Rankine–Hugoniot).
// Note F*K is HLLC's star flux, not F_E evaluated on U*K with the EOS pressure: the pressure of
// U*K from the EOS differs from p* in general, and only the Rankine–Hugoniot flux keeps the fan
// consistent with the integral form (hence with conservation and with G(U,U) = F_w(U)).
// For ξ = 0 this is Toro's HLLC flux; for any ξ it equals HLLC solved in the frame of the
// interface and transformed back, because the wave-speed estimates and star states are
// Galilean covariant.
//
// Low Mach number: like every upwind flux, HLLC's dissipation on the acoustic waves scales with
// c rather than |u|, so at M → 0 the pressure field is polluted at O(M) instead of O(M²)
// (Guillard & Viozat 1999). A preconditioned or low-dissipation variant (e.g. Thornber et al.
// 2008 reconstruction scaling, or Li & Gu's all-speed HLLC) is the known fix; not done yet.
#include "riemann/wave_speeds.hpp"

namespace mlsale {

struct Hllc {
  template <int Dim>
  static typename Euler<Dim>::State flux(const typename Euler<Dim>::State& UL,
                                         const typename Euler<Dim>::State& UR, const Vec<Dim>& n,
                                         const Vec<Dim>& w, const IdealGas& gas,
                                         WaveSpeedEstimate estimate = WaveSpeedEstimate::einfeldt) {
    using State = typename Euler<Dim>::State;
    const riemann_detail::SideState<Dim> L(UL, n, gas), R(UR, n, gas);
    const Real xi = w.dot(n);
    Real SL, SR;
    riemann_detail::wave_speeds(L, R, n, gas, estimate, SL, SR);

    // Contact speed (Toro 2009, §10.4.2); the denominator is < 0 since S_L < u_L, S_R > u_R.
    auto contact_speed = [&]() {
      const Real mL = L.rho * (SL - L.un), mR = R.rho * (SR - R.un);
      return (R.p - L.p + mL * L.un - mR * R.un) / (mL - mR);
    };
    Real Sstar = contact_speed();
    // Star densities ρ_K (S_K − u_K)/(S_K − S*) are positive only for S_L < S* < S_R. Davis and
    // Einfeldt bounds give that for admissible data (checked on 2·10^5 random pairs with
    // Mach numbers up to ~40); the pressure-based estimate can miss it in hypersonic collisions.
    // The test is symmetric in L and R, so the fallback keeps G conservative.
    if (!(SL < Sstar && Sstar < SR)) {
      riemann_detail::wave_speeds(L, R, n, gas, WaveSpeedEstimate::einfeldt, SL, SR);
      Sstar = contact_speed();
    }

    if (xi <= SL) return Euler<Dim>::flux(UL, L.p, n) - xi * UL;
    if (xi >= SR) return Euler<Dim>::flux(UR, R.p, n) - xi * UR;

    // Star state of side K (Toro 2009, §10.4.2): normal velocity S*, tangential velocity and
    // entropy-wave jump carried over, energy from the Rankine–Hugoniot condition across S_K.
    auto star = [&](const State& U, const riemann_detail::SideState<Dim>& K, Real S) {
      const Real f = K.rho * (S - K.un) / (S - Sstar);
      State Us;
      Us(0) = f;
      Us.template segment<Dim>(1) = f * (K.u + (Sstar - K.un) * n);
      Us(Dim + 1) =
          f * (U(Dim + 1) / K.rho + (Sstar - K.un) * (Sstar + K.p / (K.rho * (S - K.un))));
      return Us;
    };
    if (xi <= Sstar) {
      const State Us = star(UL, L, SL);
      return Euler<Dim>::flux(UL, L.p, n) + SL * (Us - UL) - xi * Us;
    }
    const State Us = star(UR, R, SR);
    return Euler<Dim>::flux(UR, R.p, n) + SR * (Us - UR) - xi * Us;
  }
};

}  // namespace mlsale
