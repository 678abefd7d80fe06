#pragma once
// SemiDiscreteOperator: the MLS-SPH-ALE semi-discrete system (Eq. 13, 15, 16, 20) as an
// OdeSystem. Assembly and dispatch live here; the terms live in their own files:
// advective_flux.cpp (pair Riemann fluxes with reconstruction), boundary_flux.cpp (weak
// boundary fluxes at quadrature points), diffusive_flux.cpp (viscous stress and heat flux, the
// implicit part, with its exact Jacobian), and the particle motion / volume evolution below.
//
// ODE state y, particle-major blocks:
//   [ V_i U_i ]  nvar * N   always (mass, momentum, total energy carried by particle i)
//   [ x_i ]      Dim * N    only when particles move (transport != eulerian)
//   [ V_i ]      N          only when particles move
// With w = 0 positions and volumes leave the state and the geometry is built once.
#include <functional>
#include <memory>
#include <string>

#include "linalg/sparse_cholesky.hpp"
#include "linalg/sparse_lu.hpp"
#include "particles/particle_set.hpp"
#include "physics/euler.hpp"
#include "riemann/riemann.hpp"
#include "semidiscrete/geometry.hpp"
#include "time/ode_system.hpp"

namespace mlsale {

// Dynamic viscosity as a function of temperature.
enum class ViscosityLaw { constant, sutherland };

// Material data of Eq. 1. mu = 0 is the Euler system: no implicit part is built.
template <int Dim>
struct FlowPhysics {
  IdealGas gas;
  Vec<Dim> body_force = Vec<Dim>::Zero();
  // Volumetric source S(x, t) of every conserved variable (manufactured solutions): fills
  // S[0..Dim+1]. Explicit part, integrated with one-point quadrature V_i S(x_i, t) like the body
  // force. Empty: none.
  std::function<void(const Vec<Dim>& x, Real t, Real* S)> source = nullptr;
  // constant: mu(T) = mu. sutherland: mu(T) = mu (T/T_ref)^(3/2) (T_ref + S)/(T + S).
  Real mu = 0;
  ViscosityLaw viscosity_law = ViscosityLaw::constant;
  Real T_ref = 1;
  Real sutherland_S = 0;
  // Bulk (volumetric) viscosity as a multiple of mu: mu_v = bulk_ratio * mu (0: Stokes).
  Real bulk_ratio = 0;
  // k = mu c_p / Pr (Fourier heat flux q = -k grad T).
  Real prandtl = 0.72;

  bool viscous() const { return mu > 0; }
  // Throws ConfigError on negative or non-finite coefficients.
  void validate() const;
};

// Whether the diffusive part is integrated implicitly (IMEX) or explicitly; only the stable step
// of the explicit part depends on it (the integrator decides which RHS it calls).
enum class DiffusionTreatment { implicit, explicit_ };

struct OperatorCounters {
  long rhs_explicit = 0;
  long rhs_implicit = 0;
  long jacobian_evals = 0;
  long pattern_builds = 0;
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

  // Implicit part: exactly the diffusive fluxes D (Eq. 1 in Eq. 15) and their exact Jacobian
  // with respect to the ODE state, on the two-ring pattern built once (Eulerian clouds).
  bool has_implicit() const override { return viscous_; }
  void rhs_implicit(Real t, const Real* y, Real* ydot) override;
  const CsrMatrix& jacobian_pattern() const override;
  double estimated_direct_lu_nnz() const override;
  std::uint64_t pattern_version() const override { return 0; }
  // A moving cloud has no assembled Jacobian (its pattern would follow the neighbour list, and
  // it would miss dg_ij/dx and dA_ij/dx); IMEX runs there with GMRES, the diffusion
  // preconditioner and J v in the conserved unknowns (docs/viscous.md).
  bool has_jacobian() const override { return viscous_ && !moving_; }
  Index implicit_unknowns() const override { return n_ * nvar; }
  void jacobian_implicit(Real t, const Real* y, CsrMatrix& J) override;

  // Diffusion preconditioner (preconditioner.cpp, docs/viscous.md): I - gamma J approximated by
  // one scalar one-ring matrix S = diag(V rho) - gamma K (the two-point part of the compact
  // viscous flux plus the wall penalty, with mu), factored (CHOLMOD Cholesky, or KLU when S is
  // not positive definite) once per setup and applied to
  // every momentum component and to the energy; mass rows are the identity.
  bool has_preconditioner() const override { return viscous_; }
  void preconditioner_setup(Real t, const Real* y, Real gamma) override;
  void preconditioner_solve(const Real* r, Real* z) override;
  // Scalar matrix of the last setup, and its factor: nonzeros (0 before any setup) and kind.
  const CsrMatrix& preconditioner_matrix() const { return prec_; }
  long preconditioner_factor_nnz() const;
  const char* preconditioner_factorisation() const {
    return prec_use_lu_ ? "LU (KLU)" : "Cholesky (CHOLMOD)";
  }

  void set_diffusion_treatment(DiffusionTreatment t) { treatment_ = t; }
  DiffusionTreatment diffusion_treatment() const { return treatment_; }
  // Advective/acoustic limit V_i^(1/d) / (|u - w| + c), minimised over particles.
  Real advective_stable_dt(const Real* y) const;
  // Explicit viscous limit min_i viscous_dt_coefficient * dx_i^2 / nu_eff,i, with nu_eff the
  // largest diffusivity of the system (longitudinal (4/3 + mu_v/mu) nu, thermal gamma nu / Pr).
  // +inf for inviscid flow.
  Real viscous_stable_dt(const Real* y) const;
  // dt * lambda_max of the MLS diffusion operator, lambda_max = nu_eff / (C dx^2), with the
  // margin of an ERK stability interval ~2: power iteration gave lambda_max ~ 5.5 nu_eff/dx^2
  // on a 10x10 lattice, compact flux, h = 1.3 dx (tests/test_viscous_jacobian.cpp).
  static constexpr Real viscous_dt_coefficient = 0.35;
  // Largest |eigenvalue| of d f_I / d y at y by power iteration (for measurements and tests).
  Real implicit_spectral_radius(const Real* y, int iterations = 60);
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
  // Moving clouds: w_ from prim_ (shifting off near walls, Geometry::near_wall).
  void transport_velocity();
  // scheme.volume_relaxation: volume_ratio_ from the current positions and volumes, and the
  // sound speeds its interface velocities read.
  void relax_volumes();
  void add_advective_fluxes(Real* ydot) const;
  void add_boundary_fluxes(Real* ydot) const;
  void add_motion(Real* ydot) const;
  // Diffusive part (diffusive_flux.cpp): velocity and temperature of every particle, their
  // gradients, and the pair and boundary sums of D.
  void prepare_diffusion(const Real* y);
  void add_diffusive_fluxes(Real* ydot) const;
  void add_boundary_diffusive_fluxes(Real* ydot) const;
  // Built on first use (jacobian_pattern, jacobian_implicit): an explicit run never pays for it.
  void build_jacobian_pattern() const;
  void build_ring() const;
  [[noreturn]] void fail_state(Real t, Index i, const std::string& what) const;

  Index n_ = 0;
  Index size_ = 0;
  bool moving_ = false;
  SchemeSettings scheme_;
  FlowPhysics<Dim> phys_;
  RiemannSolver riemann_;
  ParticleSet<Dim> p_;  // current positions, volumes, h; U is the conserved state of the RHS
  Geometry<Dim> geom_;
  mutable OperatorCounters counters_;  // statistics, also counted by the lazy pattern build
  bool viscous_ = false;
  DiffusionTreatment treatment_ = DiffusionTreatment::implicit;
  CsrMatrix prec_;                      // scalar preconditioner matrix (n_ x n_)
  std::vector<Index> prec_diag_;        // position of each row's diagonal in prec_
  std::vector<Real> prec_mass_;         // V_i rho_i of the last setup
  mutable std::vector<Real> prec_rhs_;  // nvar - 1 right-hand sides, column-major
  std::unique_ptr<SparseCholesky> prec_chol_;
  std::unique_ptr<SparseLu> prec_lu_;  // when S is not positive definite
  bool prec_use_lu_ = false;
  long prec_neighbor_builds_ = -1;  // neighbour build the pattern of prec_ belongs to
  void build_preconditioner_pattern();
  bool preconditioner_keeps(Index i, Index j, Real r) const;  // pruned pair (preconditioner.cpp)
  mutable CsrMatrix pattern_;
  mutable bool pattern_ready_ = false;
  mutable bool ring_ready_ = false;
  mutable std::vector<Index> ring_offsets_, ring_;  // two-ring (plus wall couplings) per particle
  mutable double lu_estimate_ = -1;  // estimated_direct_lu_nnz of the current ring (-1: none)
  Eigen::Matrix<Real, Dim, Eigen::Dynamic> self_coef_;  // -sum_{j != i} g_ij: weight of phi_i
  Eigen::Matrix<Real, Dim + 1, Eigen::Dynamic> wv_;     // (u, T) per particle
  Eigen::Matrix<Real, (Dim + 1) * Dim, Eigen::Dynamic> wgrad_;  // d w_v / d x_a at (v Dim + a)
  // add_diffusive_fluxes work arrays: D(w_i, grad w_i) per particle, and D_ij . A_ij per pair
  // (filled for j > i only; the pair (j, i) reads it with the opposite sign)
  mutable Eigen::Matrix<Real, nvar * Dim, Eigen::Dynamic> dflux_;
  mutable Eigen::Matrix<Real, nvar, Eigen::Dynamic> pair_dflux_;
  mutable Eigen::Matrix<Real, nvar, Eigen::Dynamic> pair_aflux_;  // |A_ij| G_ij, j > i

  // work arrays, sized once
  Eigen::Matrix<Real, nvar, Eigen::Dynamic> prim_;
  Eigen::Matrix<Real, nvar * Dim, Eigen::Dynamic> grad_;  // d q_v / d x_a at (v + nvar a)
  Eigen::Matrix<Real, nvar * Dim*(Dim + 1) / 2, Eigen::Dynamic> hess_;
  Eigen::Matrix<Real, nvar, Eigen::Dynamic> phi_;  // limiter factors
  Positions w_;                                    // transport velocities
  std::vector<Real> synced_;      // positions and volumes of the last sync_geometry
  Eigen::VectorXd volume_ratio_;  // scheme.volume_relaxation: V_i sum_j W_ij (0 near walls)
  Eigen::VectorXd relax_sound_;   // scheme.volume_relaxation: c_i of the current state
};

}  // namespace mlsale
