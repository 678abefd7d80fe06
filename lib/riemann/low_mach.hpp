#pragma once
// Low-Mach correction of the states handed to a Riemann solver (Thornber et al. 2008, J.
// Comput. Phys. 227): the velocity jump is scaled by z = min(1, max(M_L, M_R)), so upwind
// dissipation of velocity scales with M and not with the sound speed. Mean velocity, density and
// pressure are untouched; z = 1 at and above M = 1 (shocks). States are primitive (rho, u, p).
//
// The Mach numbers are |u|/c in the fixed frame, also on moving clouds. Measured relative to the
// interface velocity w they were near zero on a Lagrangian or ALE cloud (u - w is the shifting
// velocity only), and z then removed the velocity-jump dissipation that keeps a moving cloud
// regular: the 20^2 ALE vortex failed at t = 87 instead of running 10 periods
// (docs/verification.md, docs/stability.md).
#include <algorithm>

#include "physics/euler.hpp"

namespace mlsale {

template <int Dim>
void thornber_correct(Eigen::Matrix<Real, Dim + 2, 1>& qL, Eigen::Matrix<Real, Dim + 2, 1>& qR,
                      const IdealGas& gas) {
  constexpr int nvar = Dim + 2;
  const Vec<Dim> uL = qL.template segment<Dim>(1), uR = qR.template segment<Dim>(1);
  const Real mL = uL.norm() / gas.sound_speed(qL[0], qL[nvar - 1]);
  const Real mR = uR.norm() / gas.sound_speed(qR[0], qR[nvar - 1]);
  const Real z = std::min(1.0, std::max(mL, mR));
  const Vec<Dim> mean = 0.5 * (uL + uR), jump = 0.5 * z * (uL - uR);
  qL.template segment<Dim>(1) = mean + jump;
  qR.template segment<Dim>(1) = mean - jump;
}

}  // namespace mlsale
