// BoundaryTerm (boundary_term.hpp): weak boundary fluxes (Eq. 13, boundary integral): with sum_j
// N_j = 1 on the boundary, the term sum_j [G_ij - F_i] . int N_i N_j n ds becomes int N_i (G_b -
// F_i) . n ds, evaluated with the Gauss points of the boundary segments:
//   d(V_i U_i)/dt -= sum_q w_q N_i(x_q) (G_b(x_q) - F_w(U_i) . n_q)
// G_b is the Riemann flux between the MLS-interpolated interior state at x_q and an exterior
// state set by the boundary condition (mirror state for walls, prescribed values for inflow,
// outflow and far field), so characteristics decide what the boundary imposes.
#include "semidiscrete/boundary_term.hpp"
#include "riemann/low_mach.hpp"

namespace mlsale {

template <int Dim>
typename BoundaryTerm<Dim>::State BoundaryTerm<Dim>::point_flux(const Boundary<Dim>& b, Index q,
                                                                const Prim& qb, const IdealGas& gas,
                                                                bool low_mach_walls) const {
  const Vec<Dim> n = b.normal[q];
  const BoundaryCondition<Dim>& bc = b.conditions[b.condition[q]];
  Prim qi = qb, ghost = qb;
  const Vec<Dim> u = qb.template segment<Dim>(1);
  const Vec<Dim> ub = b.velocity_at(q);
  switch (bc.type) {
    case BoundaryType::slip_wall:  // mirror the normal velocity relative to the wall
      ghost.template segment<Dim>(1) = u - 2 * (u - ub).dot(n) * n;
      break;
    case BoundaryType::no_slip_wall:  // mirror the whole relative velocity
      ghost.template segment<Dim>(1) = 2 * ub - u;
      break;
    case BoundaryType::inflow:  // subsonic: density and velocity in, pressure from inside
      ghost[0] = bc.density;
      ghost.template segment<Dim>(1) = ub;
      break;
    case BoundaryType::outflow:  // subsonic: pressure imposed, the rest from inside
      ghost[nvar - 1] = bc.pressure;
      break;
    case BoundaryType::far_field:
      ghost[0] = bc.density;
      ghost.template segment<Dim>(1) = ub;
      ghost[nvar - 1] = bc.pressure;
      break;
  }
  // Walls: the mirror state's velocity jump is what the Riemann solver's acoustic
  // dissipation acts on; without the low-Mach scaling it adds rho c (u - u_wall) . n to the
  // wall pressure, a term that grows as 1/M against the dynamic pressure (docs/riemann.md).
  // The far field and the inflow/outflow conditions keep their characteristic fluxes.
  const bool wall = bc.type == BoundaryType::slip_wall || bc.type == BoundaryType::no_slip_wall;
  if (low_mach_walls && wall) thornber_correct<Dim>(qi, ghost, gas);
  return numerical_flux<Dim>(riemann_, Model::to_conserved(qi, gas),
                             Model::to_conserved(ghost, gas), n, Vec<Dim>::Zero(), gas);
}

template <int Dim>
Index BoundaryTerm<Dim>::interpolate(const Geometry<Dim>& geom,
                                     const Eigen::Matrix<Real, nvar, Eigen::Dynamic>& prim, Index q,
                                     Prim& qb) {
  qb.setZero();
  for (Index a = geom.bq_begin(q); a < geom.bq_end(q); ++a)
    qb += geom.bq_value(a) * prim.col(geom.bq_particle(a));
  if (qb[0] > 0 && qb[nvar - 1] > 0) return -1;
  // MLS overshoot next to a strong gradient: the state of the particle with the largest N_j
  Index nearest = geom.bq_particle(geom.bq_begin(q));
  Real best = -1;
  for (Index a = geom.bq_begin(q); a < geom.bq_end(q); ++a)
    if (geom.bq_value(a) > best) {
      best = geom.bq_value(a);
      nearest = geom.bq_particle(a);
    }
  qb = prim.col(nearest);
  return nearest;
}

template <int Dim>
void BoundaryTerm<Dim>::add(const TermContext<Dim>& c, Real* ydot) const {
  const Geometry<Dim>& geom = c.geom;
  const Boundary<Dim>& b = geom.boundary();
  if (b.empty()) return;
  const IdealGas& gas = c.physics.gas;
  const bool minus_fi = c.scheme.flux == FluxForm::g_minus_fi;
  const bool low_mach_walls = c.scheme.low_mach == LowMachFix::thornber;
  const auto& prim = c.prim;
  const StateLayout<Dim>& L = c.layout;
  for (Index q = 0; q < b.size(); ++q) {
    Prim qb;
    interpolate(geom, prim, q, qb);
    const Vec<Dim> n = b.normal[q];
    const State Gb = point_flux(b, q, qb, gas, low_mach_walls);
    for (Index a = geom.bq_begin(q); a < geom.bq_end(q); ++a) {
      const Index j = geom.bq_particle(a);
      const Real wN = b.weight[q] * geom.bq_value(a);
      State flux = Gb;
      if (minus_fi)
        flux -= Model::ale_flux(State(c.particles.U.col(j)), n, Vec<Dim>(c.w.col(j)), gas);
      for (int v = 0; v < nvar; ++v) ydot[L.conserved(j, v)] -= wN * flux[v];
    }
  }
}

template class BoundaryTerm<2>;
template class BoundaryTerm<3>;

}  // namespace mlsale
