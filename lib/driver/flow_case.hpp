#pragma once
// run_flow_case(): the pipeline every flow driver shares (design §2): parameters -> cloud and
// boundary -> scheme -> semidiscretization -> integrator -> observers -> run -> error report.
// A driver only describes its case (domain, boundary conditions, initial and exact solution).
#include <array>
#include <functional>
#include <optional>
#include <string>

#include "driver/driver.hpp"
#include "semidiscrete/operator.hpp"

namespace mlsale {

class SnapshotWriter;

template <int Dim>
struct FlowCase {
  using Prim = typename Euler<Dim>::Primitive;
  Box<Dim> box;
  // Conditions on the non-periodic sides: [2k] lower and [2k+1] upper side in direction k.
  std::array<BoundaryCondition<Dim>, 2 * Dim> sides{};
  FlowPhysics<Dim> physics;
  Real reference_length = 1;  // `resolution` particles across this length
  std::function<Prim(const Vec<Dim>&)> initial;
  std::function<Prim(const Vec<Dim>&, Real)> exact;  // empty when no exact solution exists
  // Clouds and boundaries other than a lattice in a box (a body-fitted cloud around a cylinder):
  // make_cloud(dx, h_over_dx) returns the particles (volumes and h set; U is then filled from
  // `initial`), make_boundary(cloud) the boundary quadrature. Empty: lattice and box sides.
  std::function<ParticleSet<Dim>(Real dx, Real h_over_dx)> make_cloud;
  std::function<Boundary<Dim>(const ParticleSet<Dim>& cloud)> make_boundary;
  // Called every observe_interval (soft stops, never shortening a step) and at the end with the
  // current time and particles: force histories and other time series.
  Real observe_interval = 0;
  std::function<void(Real t, const ParticleSet<Dim>& state)> observe;
  // Wall velocity varying along a side (side index as in `sides`); empty: sides[k].velocity.
  std::function<Vec<Dim>(const Vec<Dim>& x, int side)> wall_velocity;
  // Driver-specific results from the final state (profiles, forces), called once after the run
  // and before the summary is written; writer is null when the run writes no files.
  std::function<void(const ParticleSet<Dim>& final_state, SnapshotWriter* writer)> finish;
};

struct ErrorNorms {
  Real l1 = 0, l2 = 0, linf = 0;
};

struct FlowErrors {
  ErrorNorms density, velocity, pressure;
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
  ParticleSet<Dim> final_state;  // particles at t_end (for driver-specific error measures)
};

// Volume-weighted norms (L1, L2 normalised by the total volume) of the primitive-variable
// errors against the exact solution at time t.
template <int Dim>
FlowErrors flow_errors(
    const ParticleSet<Dim>& p, const IdealGas& gas,
    const std::function<typename Euler<Dim>::Primitive(const Vec<Dim>&, Real)>& exact, Real t);

template <int Dim>
FlowResult<Dim> run_flow_case(DriverContext& ctx, const FlowCase<Dim>& fc);

// Relative L2 velocity error ||u - u_exact|| / ||u_exact|| at the end of run r, with both norms
// volume-weighted over the final cloud; stored as `velocity_rel_l2` (summary and --ladder
// metric), printed with the check against the key check.velocity_rel, whose result it returns.
template <int Dim>
bool check_relative_velocity_error(DriverContext& ctx, const FlowCase<Dim>& fc,
                                   const FlowResult<Dim>& r);

}  // namespace mlsale
