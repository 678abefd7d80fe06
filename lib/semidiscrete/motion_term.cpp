// Particle motion (Eq. 16) and volume evolution (Eq. 20) of moving clouds: motion_term.hpp.
#include "semidiscrete/motion_term.hpp"

#include <sstream>

#include "core/errors.hpp"

namespace mlsale {

template <int Dim>
MotionTerm<Dim>::MotionTerm(const SchemeSettings& s, Index n)
    : relax_(s.transport != Transport::eulerian && s.volume_relaxation > 0),
      kappa_(s.volume_relaxation) {
  w_.setZero(Dim, n);
  if (relax_) {
    volume_ratio_.setZero(n);
    relax_sound_.setZero(n);
  }
}

template <int Dim>
void MotionTerm<Dim>::update(const TermContext<Dim>& c) {
  transport_velocity(c);
  if (relax_) relax_volumes(c);
}

template <int Dim>
void MotionTerm<Dim>::transport_velocity(const TermContext<Dim>& c) {
  const Index n = c.layout.n;
  const auto& prim = c.prim;
  for (Index i = 0; i < n; ++i) w_.col(i) = prim.col(i).template segment<Dim>(1);
  if (c.scheme.transport != Transport::ale || c.scheme.shifting <= 0) return;
  // ALE: w = u + dw with a Fickian particle-shifting velocity (Lind et al. 2012, J. Comput.
  // Phys. 231; velocity form as in Oger et al. 2016) dw_i = -beta c_i h_i grad C_i, where
  // C_i = sum_j V_j W_ij is the particle concentration. Switched off for particles whose support
  // touches a boundary, where C is truncated by the wall and not by disorder.
  const auto& nl = c.geom.neighbors();
  const auto& W = c.geom.kernel();
  const Box<Dim>& box = c.geom.box();
  const std::vector<char>& wall = c.geom.near_wall();
  const ParticleSet<Dim>& p = c.particles;
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (wall[i]) continue;
    Vec<Dim> gradC = Vec<Dim>::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      gradC +=
          p.volume[j] * kernel_gradient<Dim>(W, box.displacement(p.x.col(i), p.x.col(j)), p.h[i]);
    }
    const Real cs = c.physics.gas.sound_speed(prim(0, i), prim(nvar - 1, i));
    w_.col(i) -= c.scheme.shifting * cs * p.h[i] * gradC;
  }
}

template <int Dim>
void MotionTerm<Dim>::relax_volumes(const TermContext<Dim>& c) {
  // Eq. 20 keeps V_i consistent with the motion (a uniform state stays uniform) but nothing ties
  // V_i to the positions: any w changes V_i and the space around i alike, so a mismatch, once
  // made by the discretisation, never decays. On the ALE vortex the ratio of V_i to the
  // particles' Voronoi volumes spread to 0.08 - 4.4 until a volume reached zero
  // (docs/verification.md). The paper's other volume, Eq. 31, partitions the domain by the
  // particle functions; with psi_i = W_i / sum_j W_j and one-point quadrature at x_i it is
  // v_i = 1 / sum_j W_ij (Hopkins 2015). Here r_i = V_i / v_i; interface_velocity turns its
  // differences into interface velocities (docs/schemes.md). Supports truncated by a wall are
  // marked with r_i = 0 and take no part.
  const Index n = c.layout.n;
  const auto& nl = c.geom.neighbors();
  const auto& W = c.geom.kernel();
  const Box<Dim>& box = c.geom.box();
  const std::vector<char>& wall = c.geom.near_wall();
  const ParticleSet<Dim>& p = c.particles;
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    // c_i once per particle: every pair's relaxation velocity reads it (interface_velocity).
    relax_sound_[i] = c.physics.gas.sound_speed(c.prim(0, i), c.prim(nvar - 1, i));
    if (wall[i]) {
      volume_ratio_[i] = 0;
      continue;
    }
    Real sum = 0;
    for (Index k = nl.begin(i); k < nl.end(i); ++k)
      sum += W.value(box.displacement(p.x.col(i), p.x.col(nl.neighbor(k))).norm(), p.h[i]);
    volume_ratio_[i] = p.volume[i] * sum;  // the list holds i itself, so sum > 0
  }
}

template <int Dim>
void MotionTerm<Dim>::add(const TermContext<Dim>& c, Real* ydot) const {
  const StateLayout<Dim>& L = c.layout;
  if (!L.moving) return;
  const Index n = L.n;
  // Eq. 16 with N_ij -> delta_ij: each particle moves with its own transport velocity.
  for (Index i = 0; i < n; ++i)
    for (int a = 0; a < Dim; ++a) ydot[L.position(i, a)] = w_(a, i);
  // Eq. 20, pair sum, over the pairs with a face (those the advective flux crosses).
  const auto& nl = c.geom.neighbors();
#pragma omp parallel for schedule(dynamic, 64)
  for (Index i = 0; i < n; ++i) {
    Real dV = 0;
    const Vec<Dim> wi = w_.col(i);
    for (Index k = nl.begin(i); k < nl.end(i); ++k) {
      const Index j = nl.neighbor(k);
      if (j == i) continue;
      const Vec<Dim> A = c.geom.area(k);
      const Real Anorm = A.norm();
      if (!(Anorm > 0)) continue;
      dV += (interface_velocity(i, j, A / Anorm) - wi).dot(A);
    }
    ydot[L.volume(i)] += dV;
  }
  // Eq. 20, boundary term: the boundary is at rest.
  const Boundary<Dim>& b = c.geom.boundary();
  for (Index q = 0; q < b.size(); ++q) {
    const Vec<Dim> nq = b.normal[q];
    for (Index a = c.geom.bq_begin(q); a < c.geom.bq_end(q); ++a) {
      const Index j = c.geom.bq_particle(a);
      const Real wN = b.weight[q] * c.geom.bq_value(a);
      ydot[L.volume(j)] -= wN * w_.col(j).dot(nq);
    }
  }
}

template <int Dim>
void MotionTerm<Dim>::check_inside(const Box<Dim>& box, const Positions& x) {
  for (Index i = 0; i < x.cols(); ++i)
    for (int k = 0; k < Dim; ++k) {
      if (box.periodic[k]) continue;
      const bool below = x(k, i) < box.lo[k];
      const bool above = x(k, i) > box.hi[k];
      if (!below && !above) continue;
      std::ostringstream m;
      m << "particle " << i << " at (";
      for (int a = 0; a < Dim; ++a) m << (a ? ", " : "") << x(a, i);
      m << ") has left the domain through the wall "
        << "xyz"[k] << " = " << (below ? box.lo[k] : box.hi[k])
        << " (moving cloud: scheme.transport = lagrangian or "
        << "ale)";
      throw GeometryError(m.str());
    }
}

template class MotionTerm<2>;
template class MotionTerm<3>;

}  // namespace mlsale
