#pragma once
// AdvectiveTerm: the advective part of Eq. 15, pair Riemann fluxes between reconstructed states,
//   d(V_i U_i)/dt -= sum_j [G_ij - F_i] . A_ij   (flux = g_minus_fi)   or   sum_j G_ij . A_ij,
// with the MLS reconstruction of the primitive variables (Eq. 97/98), the limiter, the low-Mach
// fix, and the advective/acoustic stable step. advective_term.cpp.
#include "riemann/riemann.hpp"
#include "semidiscrete/motion_term.hpp"
#include "semidiscrete/term_context.hpp"

namespace mlsale {

template <int Dim>
class AdvectiveTerm {
 public:
  static constexpr int nvar = Dim + 2;
  using Model = Euler<Dim>;
  using State = typename Model::State;

  AdvectiveTerm(const SchemeSettings& s, Index n);

  // Gradients, Hessians (quadratic reconstruction) and limiter factors of c.prim.
  void reconstruct(const TermContext<Dim>& c);
  // The pair sum of Eq. 15 into the V U block of ydot; interface velocities from motion.
  void add(const TermContext<Dim>& c, const MotionTerm<Dim>& motion, Real* ydot) const;
  // Advective/acoustic limit V_i^(1/d) / (|u - w| + c), minimised over particles.
  Real stable_dt(const TermContext<Dim>& c, const Real* y) const;

 private:
  RiemannSolver riemann_;
  Eigen::Matrix<Real, nvar * Dim, Eigen::Dynamic> grad_;  // d q_v / d x_a at (v + nvar a)
  Eigen::Matrix<Real, nvar * Dim*(Dim + 1) / 2, Eigen::Dynamic> hess_;
  Eigen::Matrix<Real, nvar, Eigen::Dynamic> phi_;                 // limiter factors
  mutable Eigen::Matrix<Real, nvar, Eigen::Dynamic> pair_aflux_;  // |A_ij| G_ij, j > i
};

}  // namespace mlsale
