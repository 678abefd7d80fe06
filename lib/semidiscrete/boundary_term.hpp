#pragma once
// BoundaryTerm: the weak boundary fluxes of Eq. 13's boundary integral at the Gauss points of
// the boundary segments, d(V_i U_i)/dt -= sum_q w_q N_i(x_q) (G_b(x_q) - F_w(U_i) . n_q).
// boundary_term.cpp. (The viscous wall flux is DiffusiveTerm's, the boundary part of Eq. 20
// MotionTerm's.)
#include "riemann/riemann.hpp"
#include "semidiscrete/term_context.hpp"

namespace mlsale {

template <int Dim>
class BoundaryTerm {
 public:
  static constexpr int nvar = Dim + 2;
  using Model = Euler<Dim>;
  using State = typename Model::State;

  explicit BoundaryTerm(const SchemeSettings& s) : riemann_(s.riemann) {}

  // The boundary term into the V U block of ydot.
  void add(const TermContext<Dim>& c, Real* ydot) const;

 private:
  RiemannSolver riemann_;
};

}  // namespace mlsale
