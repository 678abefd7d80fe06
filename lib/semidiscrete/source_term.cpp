// SourceTerm (source_term.hpp): body force and volumetric source of Eq. 1.
#include "semidiscrete/source_term.hpp"

namespace mlsale {

template <int Dim>
void SourceTerm<Dim>::add(const TermContext<Dim>& c, Real t, const Real* y, Real* ydot) const {
  const StateLayout<Dim>& L = c.layout;
  const FlowPhysics<Dim>& phys = c.physics;
  if (phys.body_force.squaredNorm() > 0) {
    // S = (0, rho f, rho f.u) (Eq. 1), integrated with one-point quadrature: V_i S_i
    for (Index i = 0; i < L.n; ++i) {
      const Real m = y[L.conserved(i)];
      for (int a = 0; a < Dim; ++a) ydot[L.conserved(i, 1 + a)] += m * phys.body_force[a];
      ydot[L.conserved(i, nvar - 1)] +=
          m * phys.body_force.dot(c.prim.col(i).template segment<Dim>(1));
    }
  }
  if (phys.source) {
    State S;
    for (Index i = 0; i < L.n; ++i) {
      phys.source(Vec<Dim>(c.particles.x.col(i)), t, S.data());
      for (int v = 0; v < nvar; ++v) ydot[L.conserved(i, v)] += c.particles.volume[i] * S[v];
    }
  }
}

template <int Dim>
void SourceTerm<Dim>::add_jacobian(const TermContext<Dim>& c, BlockJacobian<Dim>& P) const {
  const Vec<Dim> f = c.physics.body_force;
  if (!(f.squaredNorm() > 0)) return;
  // m f and m f . u = f . (m u) with m = V_i rho_i: d/d(V rho) = f in the momentum rows, and
  // d/d(V rho u) = f^T in the energy row (m f . u does not depend on m at fixed m u).
  typename BlockJacobian<Dim>::Block B = BlockJacobian<Dim>::Block::Zero();
  for (int a = 0; a < Dim; ++a) {
    B(1 + a, 0) = f[a];
    B(nvar - 1, 1 + a) = f[a];
  }
  for (Index i = 0; i < c.layout.n; ++i) P.add(i, i, B);
}

template class SourceTerm<2>;
template class SourceTerm<3>;

}  // namespace mlsale
