#pragma once
// Estimates of the slowest (S_L) and fastest (S_R) signal speeds of the Riemann problem, used by
// HLLC. Speeds are absolute; all three estimates shift by s·n when every velocity is shifted by
// s, so the moving-interface fluxes built on them are Galilean invariant (tests/test_riemann.cpp).
#include <algorithm>
#include <cmath>
#include <string>

#include "riemann/interface_state.hpp"

namespace mlsale {

enum class WaveSpeedEstimate {
  davis,     // S_L = min(u_L − c_L, u_R − c_R), S_R = max(u_L + c_L, u_R + c_R) (Davis 1988)
  einfeldt,  // S_L = min(u_L − c_L, ũ − c̃), S_R = max(u_R + c_R, ũ + c̃) (Einfeldt 1988)
  pressure,  // Toro's pressure-based estimate from the PVRS p* (Toro 2009, §10.5.2)
};

WaveSpeedEstimate wave_speed_estimate_from_string(const std::string& name);
const char* to_string(WaveSpeedEstimate e);

namespace riemann_detail {

template <int Dim>
inline void wave_speeds(const SideState<Dim>& L, const SideState<Dim>& R, const Vec<Dim>& n,
                        const IdealGas& gas, WaveSpeedEstimate estimate, Real& SL, Real& SR) {
  switch (estimate) {
    case WaveSpeedEstimate::davis:
      SL = std::min(L.un - L.c, R.un - R.c);
      SR = std::max(L.un + L.c, R.un + R.c);
      return;
    case WaveSpeedEstimate::einfeldt: {
      const RoeAverage<Dim> roe(L, R, n, gas);
      SL = std::min(L.un - L.c, roe.un - roe.c);
      SR = std::max(R.un + R.c, roe.un + roe.c);
      return;
    }
    case WaveSpeedEstimate::pressure: {
      // Toro (2009) §10.5.2: S_K = u_K ∓ c_K q_K, q_K = sqrt(1 + (γ+1)/(2γ) (p*/p_K − 1)) where
      // the K wave is a shock (p* > p_K), 1 where it is a rarefaction. p* comes from Toro's
      // adaptive noniterative solver (§9.5.2): PVRS where the data are nearly uniform, the
      // two-rarefaction value where p* < min p_K, the two-shock value otherwise. PVRS alone
      // underestimates p* in strong collisions badly enough to give S_L > S_R.
      const Real g = gas.gamma;
      const Real du = R.un - L.un;
      const Real rho_bar = 0.5 * (L.rho + R.rho), c_bar = 0.5 * (L.c + R.c);
      const Real p_pvrs = std::max(0.0, 0.5 * (L.p + R.p) - 0.5 * du * rho_bar * c_bar);
      const Real pmin = std::min(L.p, R.p), pmax = std::max(L.p, R.p);
      Real pstar;
      if (pmax / pmin <= 2.0 && p_pvrs >= pmin && p_pvrs <= pmax) {
        pstar = p_pvrs;
      } else if (p_pvrs < pmin) {
        const Real z = (g - 1.0) / (2.0 * g);
        const Real num = L.c + R.c - 0.5 * (g - 1.0) * du;
        pstar = num > 0.0
                    ? std::pow(num / (L.c / std::pow(L.p, z) + R.c / std::pow(R.p, z)), 1.0 / z)
                    : 0.0;
      } else {
        const Real gL =
            std::sqrt((2.0 / ((g + 1.0) * L.rho)) / (p_pvrs + (g - 1.0) / (g + 1.0) * L.p));
        const Real gR =
            std::sqrt((2.0 / ((g + 1.0) * R.rho)) / (p_pvrs + (g - 1.0) / (g + 1.0) * R.p));
        pstar = std::max(0.0, (gL * L.p + gR * R.p - du) / (gL + gR));
      }
      const Real k = (g + 1.0) / (2.0 * g);
      const Real qL = pstar <= L.p ? 1.0 : std::sqrt(1.0 + k * (pstar / L.p - 1.0));
      const Real qR = pstar <= R.p ? 1.0 : std::sqrt(1.0 + k * (pstar / R.p - 1.0));
      SL = L.un - L.c * qL;
      SR = R.un + R.c * qR;
      // In hypersonic collisions the two-shock p* is still too low and the speeds can come out
      // unordered (S* outside [S_L, S_R]); Hllc detects that and falls back to Einfeldt.
      return;
    }
  }
  SL = std::min(L.un - L.c, R.un - R.c);  // unreachable; keeps compilers quiet
  SR = std::max(L.un + L.c, R.un + R.c);
}

}  // namespace riemann_detail
}  // namespace mlsale
