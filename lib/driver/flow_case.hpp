#pragma once
// run_flow_case(): the pipeline every flow driver shares (design §3): build (cloud, boundary,
// operator) -> choose the method -> integrate, calling the observers -> summarise. A driver only
// describes its case (domain, boundary conditions, initial and exact solution) and adds its own
// observers; the pieces: initial_state.hpp, method_choice.hpp, run_summary.hpp, observers/.
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "driver/driver.hpp"
#include "observers/error_history.hpp"
#include "semidiscrete/operator.hpp"

namespace mlsale {

template <int Dim>
struct FlowCase {
  using Prim = typename Euler<Dim>::Primitive;
  Box<Dim> box;
  // Conditions on the non-periodic sides: [2k] lower and [2k+1] upper side in direction k.
  std::array<BoundaryCondition<Dim>, 2 * Dim> sides{};
  FlowPhysics<Dim> physics;
  Real reference_length = 1;  // `resolution` particles across this length
  std::function<Prim(const Vec<Dim>&)> initial;
  ExactSolution<Dim> exact;  // empty when no exact solution exists
  // Clouds and boundaries other than a lattice in a box (a body-fitted cloud around a cylinder):
  // make_cloud(dx, h_over_dx) returns the particles (volumes and h set; U is then filled from
  // `initial`), make_boundary(cloud) the boundary quadrature. Empty: lattice and box sides.
  std::function<ParticleSet<Dim>(Real dx, Real h_over_dx)> make_cloud;
  std::function<Boundary<Dim>(const ParticleSet<Dim>& cloud)> make_boundary;
  // Boundary pieces inside the box (a body), appended to the box sides' quadrature when
  // make_boundary is empty: add_boundary(cloud, boundary).
  std::function<void(const ParticleSet<Dim>& cloud, Boundary<Dim>& boundary)> add_boundary;
  // The case's own observers (force histories, profiles of the final state), called after the
  // run's progress and steady-state observers and before its snapshots (observers/observer.hpp).
  std::vector<std::shared_ptr<Observer<Dim>>> observers;
  // Wall velocity varying along a side (side index as in `sides`); empty: sides[k].velocity.
  std::function<Vec<Dim>(const Vec<Dim>& x, int side)> wall_velocity;
};

template <int Dim>
struct FlowResult {
  Real t_end = 0;
  std::optional<FlowErrors> errors;
  std::vector<Real> conservation_drift;  // |total(t_end) - total(0)| / max(|total(0)|, scale)
  long steps = 0;
  // Steady-state runs (steady.tolerance > 0): whether the criterion was met before t_end, and
  // when; the run stops there.
  bool steady = false;
  Real steady_time = 0;
  bool steady_solve = false;     // integrator.method resolved to steady; then steady = converged
  ParticleSet<Dim> final_state;  // particles at t_end (for driver-specific error measures)
};

template <int Dim>
FlowResult<Dim> run_flow_case(DriverContext& ctx, const FlowCase<Dim>& fc);

// Relative L2 velocity error ||u - u_exact|| / ||u_exact|| at the end of run r, with both norms
// volume-weighted over the final cloud; stored as `velocity_rel_l2` (summary and --ladder
// metric), printed with the check against the key check.velocity_rel, whose result it returns.
template <int Dim>
bool check_relative_velocity_error(DriverContext& ctx, const FlowCase<Dim>& fc,
                                   const FlowResult<Dim>& r);

}  // namespace mlsale
