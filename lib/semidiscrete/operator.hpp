#pragma once
// SemiDiscreteOperator: the MLS-SPH-ALE semi-discrete system (Eq. 13, 15, 16, 20) as an
// OdeSystem. Assembly and dispatch live here; the terms live in their own files:
// advective_flux.cpp (pair Riemann fluxes with reconstruction), boundary_flux.cpp (weak
// boundary fluxes at quadrature points), and the particle motion / volume evolution below.
//
// ODE state y, particle-major blocks:
//   [ V_i U_i ]  nvar * N   always (mass, momentum, total energy carried by particle i)
//   [ x_i ]      Dim * N    only when particles move (transport != eulerian)
//   [ V_i ]      N          only when particles move
// With w = 0 positions and volumes leave the state and the geometry is built once.
#include <string>

#include "particles/particle_set.hpp"
#include "physics/euler.hpp"
#include "riemann/riemann.hpp"
#include "semidiscrete/geometry.hpp"
#include "time/ode_system.hpp"

namespace mlsale {

template <int Dim>
struct FlowPhysics {
  IdealGas gas;
  Vec<Dim> body_force = Vec<Dim>::Zero();
};

struct OperatorCounters {
  long rhs_explicit = 0;
  long geometry_updates = 0;
};

template <int Dim>
class SemiDiscreteOperator : public OdeSystem {
 public:
  static constexpr int nvar = Dim + 2;
  using Model = Euler<Dim>;
  using State = typename Model::State;
  using Positions = Eigen::Matrix<Real, Dim, Eigen::Dynamic>;

  SemiDiscreteOperator(const ParticleSet<Dim>& initial, const Box<Dim>& box,
                       const Boundary<Dim>& boundary, const SchemeSettings& scheme,
                       const FlowPhysics<Dim>& physics);

  Index size() const override { return size_; }
  Index particles() const { return n_; }
  bool moving() const { return moving_; }

  void rhs_explicit(Real t, const Real* y, Real* ydot) override;
  Real explicit_stable_dt(Real t, const Real* y) const override;
  bool after_step(Real t, Real* y) override;
  void check_state(Real t, const Real* y) const override;

  // Initial ODE state from the particle set.
  std::vector<Real> initial_state() const;
  // Particle data (positions, volumes, conserved variables) of an ODE state.
  ParticleSet<Dim> particles_of(const Real* y) const;
  // Sum over particles of V_i U_i: mass, momentum, energy.
  State totals(const Real* y) const;

  const Geometry<Dim>& geometry() const { return geom_; }
  const SchemeSettings& scheme() const { return scheme_; }
  const FlowPhysics<Dim>& physics() const { return phys_; }
  const OperatorCounters& counters() const { return counters_; }

 private:
  // Unpacks positions and volumes (moving clouds) and refreshes the geometry.
  void sync_geometry(const Real* y);
  // Primitive variables, gradients, Hessians and limiter factors from V U.
  void prepare_states(Real t, const Real* y);
  void transport_velocity();
  void add_advective_fluxes(Real* ydot) const;
  void add_boundary_fluxes(Real* ydot) const;
  void add_motion(Real* ydot) const;
  [[noreturn]] void fail_state(Real t, Index i, const std::string& what) const;

  Index n_ = 0;
  Index size_ = 0;
  bool moving_ = false;
  SchemeSettings scheme_;
  FlowPhysics<Dim> phys_;
  RiemannSolver riemann_;
  ParticleSet<Dim> p_;  // current positions, volumes, h; U is the conserved state of the RHS
  Geometry<Dim> geom_;
  OperatorCounters counters_;

  // work arrays, sized once
  Eigen::Matrix<Real, nvar, Eigen::Dynamic> prim_;
  Eigen::Matrix<Real, nvar * Dim, Eigen::Dynamic> grad_;  // d q_v / d x_a at (v + nvar a)
  Eigen::Matrix<Real, nvar * Dim*(Dim + 1) / 2, Eigen::Dynamic> hess_;
  Eigen::Matrix<Real, nvar, Eigen::Dynamic> phi_;  // limiter factors
  Positions w_;                                    // transport velocities
};

}  // namespace mlsale
