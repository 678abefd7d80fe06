#pragma once
// Inviscid part of the governing equations (§2 of the method paper):
//   U   = (ρ, ρu, ρE)                                   (Eq. 1)
//   F_E·n = (ρ u_n, ρ u u_n + p n, ρ H u_n),  u_n = u·n   (Eq. 1, projected on n)
//   F_w = F_E − w ⊗ U  ⇒  F_w·n = F_E·n − (w·n) U         (Eq. 4–5, ALE flux)
// Everything here runs once per particle pair per RHS evaluation: fixed-size Eigen types, no
// heap, no exceptions on the hot path (check() returns bool; the caller throws with particle
// index and position, which only it knows).
#include <cmath>

#include "core/types.hpp"
#include "physics/ideal_gas.hpp"

namespace mlsale {

template <int Dim>
struct Euler {
  static_assert(Dim >= 1 && Dim <= 3, "Euler<Dim>: Dim must be 1, 2 or 3");

  static constexpr int nvar = Dim + 2;
  // Variable indices, shared by conserved (ρ, ρu, ρE) and primitive (ρ, u, p) vectors.
  static constexpr int i_rho = 0;
  static constexpr int i_mom = 1;           // first of Dim momentum / velocity components
  static constexpr int i_energy = Dim + 1;  // ρE in State, p in Primitive

  using VecD = Vec<Dim>;
  using State = Eigen::Matrix<Real, nvar, 1>;      // conserved (ρ, ρu, ρE)
  using Primitive = Eigen::Matrix<Real, nvar, 1>;  // primitive (ρ, u, p): what is reconstructed
  using Jacobian = Eigen::Matrix<Real, nvar, nvar>;

  // ---- construction and access -------------------------------------------------------------
  static Primitive primitive(Real rho, const VecD& u, Real p) {
    Primitive q;
    q(i_rho) = rho;
    q.template segment<Dim>(i_mom) = u;
    q(i_energy) = p;
    return q;
  }
  static VecD velocity(const Primitive& q) { return q.template segment<Dim>(i_mom); }
  static VecD momentum(const State& U) { return U.template segment<Dim>(i_mom); }

  // ρE = p/(γ−1) + ½ρ|u|²
  static State to_conserved(const Primitive& q, const IdealGas& gas) {
    State U;
    const Real rho = q(i_rho);
    const VecD u = velocity(q);
    U(i_rho) = rho;
    U.template segment<Dim>(i_mom) = rho * u;
    U(i_energy) = q(i_energy) / (gas.gamma - 1.0) + 0.5 * rho * u.squaredNorm();
    return U;
  }

  static Real pressure(const State& U, const IdealGas& gas) {
    return (gas.gamma - 1.0) * (U(i_energy) - 0.5 * momentum(U).squaredNorm() / U(i_rho));
  }

  static Primitive to_primitive(const State& U, const IdealGas& gas) {
    Primitive q;
    const Real rho = U(i_rho);
    q(i_rho) = rho;
    q.template segment<Dim>(i_mom) = momentum(U) / rho;
    q(i_energy) = pressure(U, gas);
    return q;
  }

  static Real sound_speed(const State& U, const IdealGas& gas) {
    return gas.sound_speed(U(i_rho), pressure(U, gas));
  }

  // ---- fluxes ------------------------------------------------------------------------------
  // F_E·n from the state and its pressure (avoids recomputing p where the caller has it).
  static State flux(const State& U, Real p, const VecD& n) {
    const Real rho = U(i_rho);
    const Real un = momentum(U).dot(n) / rho;
    State F;
    F(i_rho) = rho * un;
    F.template segment<Dim>(i_mom) = momentum(U) * un + p * n;
    F(i_energy) = (U(i_energy) + p) * un;  // ρH u_n
    return F;
  }
  // Eulerian flux projected on n, F_E·n (Eq. 1).
  static State flux(const State& U, const VecD& n, const IdealGas& gas) {
    return flux(U, pressure(U, gas), n);
  }
  // ALE flux through a surface moving with velocity w, F_w·n = F_E·n − (w·n) U (Eq. 5).
  static State ale_flux(const State& U, const VecD& n, const VecD& w, const IdealGas& gas) {
    return flux(U, n, gas) - w.dot(n) * U;
  }

  // Largest |characteristic speed| relative to the moving surface: |u·n − w·n| + c. The
  // eigenvalues of d(F_w·n)/dU are those of dF_E·n/dU shifted by −w·n.
  static Real max_wave_speed(const State& U, const VecD& n, const VecD& w, const IdealGas& gas) {
    const Real un = momentum(U).dot(n) / U(i_rho);
    return std::abs(un - w.dot(n)) + sound_speed(U, gas);
  }

  // Analytic Jacobian A_n = d(F_E·n)/dU of the ideal-gas Euler flux (used by Roe and by the
  // Jacobian tests). With φ = ½(γ−1)|u|², H = (ρE + p)/ρ:
  //   row ρ:    [0, nᵀ, 0]
  //   row ρu:   [φ n − u u_n,  u nᵀ + u_n I − (γ−1) n uᵀ,  (γ−1) n]
  //   row ρE:   [u_n (φ − H),  H nᵀ − (γ−1) u_n uᵀ,        γ u_n]
  static Jacobian flux_jacobian(const State& U, const VecD& n, const IdealGas& gas) {
    const Real g1 = gas.gamma - 1.0;
    const Real rho = U(i_rho);
    const VecD u = momentum(U) / rho;
    const Real un = u.dot(n);
    const Real p = pressure(U, gas);
    const Real H = (U(i_energy) + p) / rho;
    const Real phi = 0.5 * g1 * u.squaredNorm();
    Jacobian A = Jacobian::Zero();
    A.template block<1, Dim>(i_rho, i_mom) = n.transpose();
    A.template block<Dim, 1>(i_mom, i_rho) = phi * n - u * un;
    A.template block<Dim, Dim>(i_mom, i_mom) =
        u * n.transpose() + un * Mat<Dim>::Identity() - g1 * n * u.transpose();
    A.template block<Dim, 1>(i_mom, i_energy) = g1 * n;
    A(i_energy, i_rho) = un * (phi - H);
    A.template block<1, Dim>(i_energy, i_mom) = H * n.transpose() - g1 * un * u.transpose();
    A(i_energy, i_energy) = gas.gamma * un;
    return A;
  }
  // Jacobian of the ALE flux: d(F_w·n)/dU = A_n − (w·n) I (Eq. 5).
  static Jacobian ale_flux_jacobian(const State& U, const VecD& n, const VecD& w,
                                    const IdealGas& gas) {
    return flux_jacobian(U, n, gas) - w.dot(n) * Jacobian::Identity();
  }

  // ---- admissibility -----------------------------------------------------------------------
  // True when ρ > 0 and p > 0 and everything is finite. Written so that NaN fails.
  static bool check(const State& U, const IdealGas& gas) {
    if (!U.allFinite()) return false;
    return U(i_rho) > 0.0 && pressure(U, gas) > 0.0;
  }
  static bool check_primitive(const Primitive& q) {
    return q.allFinite() && q(i_rho) > 0.0 && q(i_energy) > 0.0;
  }
  static bool positive_density(const State& U) { return U(i_rho) > 0.0; }
  static bool positive_pressure(const State& U, const IdealGas& gas) {
    return pressure(U, gas) > 0.0;
  }
};

}  // namespace mlsale
