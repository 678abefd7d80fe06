#pragma once
// Roe flux (Roe 1981) for an interface moving with velocity w, with the Harten–Hyman (1983)
// entropy fix. The linearised problem U_t + Ã_n U_x = 0 sampled on the ray x/t = ξ = w·n gives
//   G = ½ (F_w(U_L) + F_w(U_R))·n − ½ Σ_k |λ̃_k − ξ| α_k r̃_k,
// (F_w = F_E − w⊗U, Eq. 5): the Roe property Σ λ̃_k α_k r̃_k = ΔF_E·n makes this exactly the
// upwind flux of F_w·n, whose eigenvalues are λ̃_k − ξ. Waves (n-normal, Dim ≥ 1):
//   k = 1:      λ = ũ_n − c̃, r = (1, ũ − c̃ n, H̃ − ũ_n c̃),   α = (Δp − ρ̃ c̃ Δu_n) / (2c̃²)
//   entropy:    λ = ũ_n,     r = (1, ũ, ½|ũ|²),               α = Δρ − Δp / c̃²
//   shear:      λ = ũ_n,     contributes ρ̃ (0, Δu_t, ũ·Δu_t), Δu_t = Δu − Δu_n n
//   k = nvar:   λ = ũ_n + c̃, r = (1, ũ + c̃ n, H̃ + ũ_n c̃),   α = (Δp + ρ̃ c̃ Δu_n) / (2c̃²)
// Harten–Hyman fix (Toro 2009, §11.4.2) on the two acoustic waves, with all speeds relative to
// the interface: if the wave is a transonic rarefaction, λ_K < 0 < λ_K* between the outer state
// and the Roe star state next to it, the wave is split and its upwind part uses
//   λ̄ = λ_L (λ_R − λ̃)/(λ_R − λ_L)   (left wave)   λ̄ = λ_R (λ̃ − λ_L)/(λ_R − λ_L)  (right wave),
// which in the dissipation form above replaces |λ̃| by λ̃ − 2λ̄ (left) or 2λ̄ − λ̃ (right).
//
// Low Mach number: the acoustic dissipation scales with c̃ Δu_n and Δp / c̃, so as M → 0 the
// scheme loses accuracy (Guillard & Viozat 1999); a Turkel/Weiss–Smith preconditioned
// dissipation or a low-Mach velocity-jump scaling (Rieper 2011) is the known fix. Not done yet.
#include <algorithm>
#include <cmath>

#include "riemann/interface_state.hpp"

namespace mlsale {

struct Roe {
  template <int Dim>
  static typename Euler<Dim>::State flux(const typename Euler<Dim>::State& UL,
                                         const typename Euler<Dim>::State& UR, const Vec<Dim>& n,
                                         const Vec<Dim>& w, const IdealGas& gas,
                                         bool entropy_fix = true) {
    using State = typename Euler<Dim>::State;
    constexpr int E = Dim + 1;
    const riemann_detail::SideState<Dim> L(UL, n, gas), R(UR, n, gas);
    const riemann_detail::RoeAverage<Dim> m(L, R, n, gas);
    const Real xi = w.dot(n);

    const Real drho = R.rho - L.rho, dp = R.p - L.p, dun = R.un - L.un;
    const Vec<Dim> dut = (R.u - L.u) - dun * n;
    const Real c2 = m.c * m.c;
    const Real a1 = (dp - m.rho * m.c * dun) / (2.0 * c2);
    const Real a5 = (dp + m.rho * m.c * dun) / (2.0 * c2);
    const Real a2 = drho - dp / c2;

    State r1, r5;
    r1(0) = 1.0;
    r1.template segment<Dim>(1) = m.u - m.c * n;
    r1(E) = m.H - m.un * m.c;
    r5(0) = 1.0;
    r5.template segment<Dim>(1) = m.u + m.c * n;
    r5(E) = m.H + m.un * m.c;

    // Eigenvalues of the ALE flux Jacobian, relative to the interface.
    const Real l1 = m.un - m.c - xi, l2 = m.un - xi, l5 = m.un + m.c - xi;
    Real abs1 = std::abs(l1), abs5 = std::abs(l5);
    if (entropy_fix) {
      // Left acoustic wave: between U_L and U*L = U_L + α_1 r_1.
      const Real lL = L.un - L.c - xi;
      if (lL < 0.0) {  // only a wave that may be transonic needs the star state
        const State Us = UL + a1 * r1;
        Real lR;
        if (star_speed(Us, n, gas, -1.0, lR)) {
          lR -= xi;
          if (lL < 0.0 && lR > 0.0) abs1 = std::max(abs1, l1 - 2.0 * lL * (lR - l1) / (lR - lL));
        }
      }
      // Right acoustic wave: between U*R = U_R − α_5 r_5 and U_R.
      const Real lR = R.un + R.c - xi;
      if (lR > 0.0) {
        const State Us = UR - a5 * r5;
        Real lL;
        if (star_speed(Us, n, gas, +1.0, lL)) {
          lL -= xi;
          if (lL < 0.0 && lR > 0.0) abs5 = std::max(abs5, 2.0 * lR * (l5 - lL) / (lR - lL) - l5);
        }
      }
    }

    // Dissipation Σ |λ_k − ξ| α_k r_k, the two λ = ũ_n waves combined.
    State D = (abs1 * a1) * r1 + (abs5 * a5) * r5;
    const Real abs2 = std::abs(l2);
    D(0) += abs2 * a2;
    D.template segment<Dim>(1) += abs2 * (a2 * m.u + m.rho * dut);
    D(E) += abs2 * (a2 * 0.5 * m.u.squaredNorm() + m.rho * m.u.dot(dut));

    return 0.5 * (Euler<Dim>::flux(UL, L.p, n) + Euler<Dim>::flux(UR, R.p, n)) -
           0.5 * xi * (UL + UR) - 0.5 * D;
  }

 private:
  // Acoustic speed u·n + sign c of an intermediate Roe state; false where the linearisation
  // produced a non-admissible state (then the fix is skipped and |λ̃| is used).
  template <int Dim>
  static bool star_speed(const typename Euler<Dim>::State& U, const Vec<Dim>& n,
                         const IdealGas& gas, Real sign, Real& speed) {
    if (!(U(0) > 0.0)) return false;
    const Real p = Euler<Dim>::pressure(U, gas);
    if (!(p > 0.0)) return false;
    speed = Euler<Dim>::momentum(U).dot(n) / U(0) + sign * gas.sound_speed(U(0), p);
    return true;
  }
};

}  // namespace mlsale
