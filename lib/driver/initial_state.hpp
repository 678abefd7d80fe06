#pragma once
// Where a flow run starts: the cloud and its boundary, the initial state (the case's initial
// condition, a restart point, or grid sequencing from another run's last snapshot) and the
// integrator settings of a resumed run.
#include <ostream>

#include "approx/cloud_regularity.hpp"
#include "driver/flow_case.hpp"
#include "driver/restart.hpp"
#include "observers/checkpoint.hpp"

namespace mlsale {

template <int Dim>
struct InitialCloud {
  ParticleSet<Dim> cloud;  // U set: initial condition, restart point or initial_from
  Boundary<Dim> boundary;
  Real dx = 0;  // lattice spacing: reference_length / resolution
  // The scheme for this cloud: the given one, with its MLS degree raised where the cloud is
  // irregular (SchemeSettings::for_cloud), and the cloud's measured irregularity.
  SchemeSettings scheme;
  CloudRegularity regularity;
};

// The cloud of the restart point when there is one; otherwise the case's cloud (make_cloud, or a
// lattice of `resolution` particles across reference_length, jittered by `jitter`) with the
// initial condition, replaced by the interpolated state of `initial_from` when that is set.
// A fixed cloud is measured first (approx/cloud_regularity.hpp): when scheme.irregular_degree
// applies, the degree and (for the default h_over_dx) h follow it; a restart keeps its h.
template <int Dim>
InitialCloud<Dim> initial_cloud(const DriverContext& ctx, const FlowCase<Dim>& fc,
                                const SchemeSettings& scheme, const RestartPoint<Dim>* restart);

// A resumed run continues with the step size it had (unless fixed_dt) and the steps it has
// left; reports where it resumes.
template <int Dim>
void resume_settings(IntegratorSettings& is, const RestartPoint<Dim>& restart, std::ostream& out);

}  // namespace mlsale
