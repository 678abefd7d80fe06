#pragma once
// SemiDiscreteOperator: the MLS-SPH-ALE semi-discrete system (Eq. 13, 15, 16, 20) as an
// OdeSystem. It only assembles the state and dispatches to the terms, each in its own files:
//   AdvectiveTerm      advective_term.*     Eq. 15, pair Riemann fluxes with reconstruction;
//                      advective_jacobian   with BoundaryTerm's, the Jacobian of the steady P
//   DiffusiveTerm      diffusive_term.*,    Eq. 15 with the diffusive flux D (Eq. 1), the
//                      diffusive_jacobian   implicit part, its exact Jacobian
//   DiffusionPreconditioner                 the diffusion preconditioner's matrix
//   BoundaryTerm       boundary_term.*      Eq. 13's boundary integral (weak boundary fluxes)
//   MotionTerm         motion_term.*        Eq. 16 (transport velocity, shifting), Eq. 20
//                                           (volume evolution, relaxation)
//   SourceTerm         source_term.*        body force and volumetric source of Eq. 1
//   AcousticTerm       acoustic_term.*      the advective pair sum split into convective (f_E)
//                                           and acoustic (f_I) parts (split = acoustic)
// The geometry (neighbours, shape functions, areas) is Geometry's (geometry.hpp); the ODE
// state's layout StateLayout's (state_layout.hpp).
#include <memory>
#include <optional>
#include <string>

#include "ode/ode_system.hpp"
#include "particles/particle_set.hpp"
#include "physics/euler.hpp"
#include "semidiscrete/acoustic_term.hpp"
#include "semidiscrete/advective_term.hpp"
#include "semidiscrete/boundary_term.hpp"
#include "semidiscrete/diffusion_preconditioner.hpp"
#include "semidiscrete/diffusive_term.hpp"
#include "semidiscrete/flow_physics.hpp"
#include "semidiscrete/geometry.hpp"
#include "semidiscrete/motion_term.hpp"
#include "semidiscrete/source_term.hpp"
#include "semidiscrete/state_layout.hpp"

namespace mlsale {

// Whether the diffusive part is integrated implicitly (IMEX) or explicitly; only the stable step
// of the explicit part depends on it (the integrator decides which RHS it calls).
enum class DiffusionTreatment { implicit, explicit_ };

// What f_I holds in an IMEX run (integrator.split, docs/all-speed.md). diffusive: the diffusive
// fluxes only (f_E = advective pair sum, boundary, motion, sources). acoustic: the acoustic part
// of the advective pair sum too (AcousticTerm; f_E keeps its convective part), so the explicit
// stable step is h/|u| instead of h/(|u| + c). Fixed clouds only.
enum class ImexSplit { diffusive, acoustic };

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

  Index size() const override { return layout_.size(); }
  Index particles() const { return layout_.n; }
  bool moving() const { return layout_.moving; }
  const StateLayout<Dim>& layout() const { return layout_; }

  void rhs_explicit(Real t, const Real* y, Real* ydot) override;
  Real explicit_stable_dt(Real t, const Real* y) const override;

  // Implicit part: exactly the diffusive fluxes D (Eq. 1 in Eq. 15) and their exact Jacobian
  // with respect to the ODE state, on the two-ring pattern built once (Eulerian clouds).
  // Under split = acoustic f_I is the acoustic pair sum plus D, and its "Jacobian" is P, the
  // first-order acoustic Jacobian (forward differences, AcousticTerm::add_jacobian) plus the
  // exact diffusive one, on the compact pattern of the pairs closer than
  // acoustic_prune_radius spacings (the others' off-diagonal blocks dropped, the diagonal
  // blocks whole): the preconditioner of GMRES (J v by differences of the full f_I), or an
  // approximate Newton matrix with linear_solver = direct.
  bool has_implicit() const override {
    return diffusive_.has_value() || split_ == ImexSplit::acoustic;
  }
  void rhs_implicit(Real t, const Real* y, Real* ydot) override;
  const CsrMatrix& jacobian_pattern() const override;
  double estimated_direct_lu_nnz() const override;
  std::uint64_t pattern_version() const override { return 0; }
  // A moving cloud has no assembled Jacobian (its pattern would follow the neighbour list, and
  // it would miss dg_ij/dx and dA_ij/dx); IMEX runs there with GMRES, the diffusion
  // preconditioner and J v in the conserved unknowns (docs/viscous.md).
  bool has_jacobian() const override { return has_implicit() && !moving(); }
  Index implicit_unknowns() const override { return layout_.conserved_size(); }
  void jacobian_implicit(Real t, const Real* y, CsrMatrix& J) override;

  // Diffusion preconditioner (DiffusionPreconditioner, docs/viscous.md).
  bool has_preconditioner() const override {
    return diffusive_.has_value() && split_ == ImexSplit::diffusive;
  }
  void preconditioner_setup(Real t, const Real* y, Real gamma) override;
  void preconditioner_solve(const Real* r, Real* z) override;
  // Scalar matrix of the last setup, and its factor: nonzeros (0 before any setup) and kind.
  const CsrMatrix& preconditioner_matrix() const { return preconditioner_.matrix(); }
  long preconditioner_factor_nnz() const { return preconditioner_.factor_nnz(); }
  const char* preconditioner_factorisation() const { return preconditioner_.factorisation(); }

  void set_diffusion_treatment(DiffusionTreatment t) { treatment_ = t; }
  DiffusionTreatment diffusion_treatment() const { return treatment_; }
  // ConfigError for split = acoustic on a moving cloud.
  void set_split(ImexSplit s);
  ImexSplit split() const { return split_; }
  // P's pairs under split = acoustic: those closer than this many local spacings
  // (h / h_over_dx; on a lattice the 8 nearest), the diffusion preconditioner's radius.
  static constexpr Real acoustic_prune_radius = 1.8;
  // The convective limit V_i^(1/d) / |u_i| (split = acoustic's explicit step).
  Real convective_stable_dt(const Real* y) const { return acoustic_.stable_dt(context(), y); }
  // Advective/acoustic limit V_i^(1/d) / (|u - w| + c), minimised over particles.
  Real advective_stable_dt(const Real* y) const { return advective_.stable_dt(context(), y); }
  // Explicit viscous limit (DiffusiveTerm::stable_dt); +inf for inviscid flow.
  Real viscous_stable_dt(const Real* y) const;
  static constexpr Real viscous_dt_coefficient = DiffusiveTerm<Dim>::viscous_dt_coefficient;
  // Largest |eigenvalue| of d f_I / d y at y by power iteration (for measurements and tests).
  Real implicit_spectral_radius(const Real* y, int iterations = 60);
  bool after_step(Real t, Real* y) override;
  void check_state(Real t, const Real* y) const override;

  // Steady states (OdeSystem's contract; fixed clouds only, the others throw Error on a moving
  // cloud). P = the Jacobian of the first-order (unreconstructed, unlimited) advective pair
  // fluxes of Eq. 15 and of the boundary fluxes of Eq. 13 (advective_jacobian.cpp: forward
  // differences of the Riemann fluxes, ~1e-8 relative), plus the sources' and the exact
  // diffusive Jacobian (viscous flow), on the union of the diffusive two-ring, the one-ring
  // blocks and the couplings within each boundary quadrature point's support, built on first
  // use. Costs ~9 rhs_explicit (64^2 cavity, inviscid; bench/bench_steady_jacobian.cpp).
  bool has_steady_jacobian() const override { return !moving(); }
  const CsrMatrix& steady_jacobian_pattern() const override;
  void steady_jacobian(const Real* y, CsrMatrix& J) override;
  // dtau_i = min(advective limit V_i^(1/d) / (|u_i| + c_i), viscous limit of particle i) in all
  // nvar entries of particle i: min_i dtau_i = min(advective_stable_dt, viscous_stable_dt).
  void local_time_steps(const Real* y, Real* dtau) const override;
  // A closed domain (closed_domain()) holds its total mass: the mass entries of dy lose their
  // mean. An open one holds nothing.
  void project_update(const Real* y, Real* dy) const override;
  int residual_components() const override { return nvar; }
  // No boundary condition of type inflow, outflow or far_field (periodic and walled domains).
  bool closed_domain() const;

  // Initial ODE state from the particle set.
  std::vector<Real> initial_state() const;
  // Particle data (positions, volumes, conserved variables) of an ODE state.
  ParticleSet<Dim> particles_of(const Real* y) const;
  // Sum over particles of V_i U_i: mass, momentum, energy.
  State totals(const Real* y) const;

  const Geometry<Dim>& geometry() const { return geom_; }
  // MPI runs: the areas of the operator on the whole cloud (Geometry::adopt_areas).
  void adopt_areas(const SemiDiscreteOperator& whole, const std::vector<Index>& local_to_global) {
    geom_.adopt_areas(whole.geom_, local_to_global);
  }
  const SchemeSettings& scheme() const { return scheme_; }
  const FlowPhysics<Dim>& physics() const { return phys_; }
  const OperatorCounters& counters() const;
  // h_i / V_i^(1/Dim) that h follows under scheme.smoothing_length = volume on a moving cloud
  // (what a restart must carry); empty otherwise.
  const Eigen::VectorXd& smoothing_length_ratio() const { return h_ratio_; }

 private:
  TermContext<Dim> context() const {
    return {scheme_, phys_, geom_, p_, prim_, motion_.velocities(), layout_};
  }
  // Unpacks positions and volumes (moving clouds) and refreshes the geometry.
  void sync_geometry(const Real* y);
  // Primitive variables from V U, then the terms' per-state data (motion, reconstruction).
  void prepare_states(Real t, const Real* y);
  // Only the first step of prepare_states: U and the primitive variables of every particle.
  void unpack_states(Real t, const Real* y);
  void require_fixed(const char* what) const;
  // J += the exact diffusive Jacobian at y, J on steady_jacobian_pattern().
  void add_diffusive_jacobian(const Real* y, CsrMatrix& J);
  // split = acoustic: the particle ring of P (pairs closer than acoustic_prune_radius local
  // spacings), its block pattern and where each diffusive Jacobian entry goes (-1: dropped).
  const CsrMatrix& acoustic_pattern() const;
  [[noreturn]] void fail_state(Real t, Index i, const std::string& what) const;

  StateLayout<Dim> layout_;
  SchemeSettings scheme_;
  FlowPhysics<Dim> phys_;
  ParticleSet<Dim> p_;  // current positions, volumes, h; U is the conserved state of the RHS
  Geometry<Dim> geom_;
  mutable OperatorCounters counters_;  // statistics (pattern builds are DiffusiveTerm's)
  DiffusionTreatment treatment_ = DiffusionTreatment::implicit;
  ImexSplit split_ = ImexSplit::diffusive;
  Eigen::Matrix<Real, nvar, Eigen::Dynamic> prim_;  // primitive variables of the current state
  std::vector<Real> synced_;  // positions and volumes of the last sync_geometry
  // scheme.smoothing_length = volume on a moving cloud: h_i / V_i^(1/Dim) of the cloud the
  // operator was built on (per particle, so a graded cloud stays graded); empty otherwise.
  Eigen::VectorXd h_ratio_;

  MotionTerm<Dim> motion_;
  AdvectiveTerm<Dim> advective_;
  AcousticTerm<Dim> acoustic_;
  BoundaryTerm<Dim> boundary_;
  SourceTerm<Dim> source_;
  std::optional<DiffusiveTerm<Dim>> diffusive_;  // viscous flow only
  DiffusionPreconditioner<Dim> preconditioner_;

  // Steady Jacobian (built on first use): its particle ring, its pattern, the diffusive
  // Jacobian's values and where each of them goes in the pattern.
  mutable CsrMatrix steady_ring_;
  mutable CsrMatrix steady_pattern_;
  mutable std::vector<Index> steady_diffusive_slot_;
  CsrMatrix steady_diffusive_;
  mutable CsrMatrix acoustic_ring_;
  mutable CsrMatrix acoustic_pattern_;
  mutable std::vector<Index> acoustic_diffusive_slot_;
};

}  // namespace mlsale
