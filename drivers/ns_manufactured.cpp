// ns_manufactured: a manufactured solution of the full compressible Navier–Stokes system on the
// periodic unit square (lib/analysis/manufactured.hpp): density, velocity and temperature are
// travelling sinusoids with different wave vectors and frequencies, kept exact by the source
// S = dU/dt + div F - div D added to the explicit part. Mean flow (0.4, -0.3) with amplitudes
// 0.3 and 0.25 (reference speed U = 1), density 1 +- 0.2, temperature T0 (1 +- 0.1) with T0 set
// by the Mach number of U. Re = U L / nu (key `re`, L = 1), constant mu, Stokes hypothesis
// unless bulk_ratio > 0, heat flux from the Prandtl number.
// --check: relative L2 velocity error below check.velocity_rel (density, velocity and pressure
// norms are all reported; --ladder gives the observed order of each).
// dim = 3: the same on the periodic unit cube (ManufacturedNS3: mean flow (0.4, -0.3, 0.2),
// every field varying in two or three directions; issue 20).
#include <cmath>
#include <memory>
#include <type_traits>

#include "analysis/manufactured.hpp"
#include "driver/flow_case.hpp"
#include "driver/flow_physics_params.hpp"

using namespace mlsale;

namespace {

// The manufactured solution of each dimension (lib/analysis/manufactured.hpp).
template <int Dim>
using Manufactured = std::conditional_t<Dim == 2, ManufacturedNS2, ManufacturedNS3>;

template <int Dim>
bool run(DriverContext& ctx, const ReferenceFlow& flow) {
  Params& p = ctx.params;
  FlowCase<Dim> fc;
  fc.box.periodic.fill(true);
  fc.physics = flow.physics<Dim>();  // rho ~ 1
  fc.physics.bulk_ratio = p.get_real("bulk_ratio");
  // c(T0) = U / mach: flow.temperature() up to rounding, kept in this order (bitwise runs).
  const Real T0 = 1.0 / (flow.gamma * fc.physics.gas.R * flow.mach * flow.mach);
  const auto ms = std::make_shared<Manufactured<Dim>>(fc.physics.gas, T0, fc.physics.mu,
                                                      fc.physics.bulk_ratio, fc.physics.prandtl);
  fc.physics.source = [ms](const Vec<Dim>& x, Real t, Real* S) { ms->source(x, t, S); };
  fc.exact = [ms](const Vec<Dim>& x, Real t) {
    const auto q = ms->primitive(x, t);  // rho, velocity, p
    Vec<Dim> u;
    for (int a = 0; a < Dim; ++a) u[a] = q[1 + a];
    return Euler<Dim>::primitive(q[0], u, q[Dim + 1]);
  };
  fc.initial = [exact = fc.exact](const Vec<Dim>& x) { return exact(x, 0.0); };
  const FlowResult<Dim> r = run_flow_case<Dim>(ctx, fc);
  return check_relative_velocity_error<Dim>(ctx, fc, r);
}

}  // namespace

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "ns_manufactured";
  spec.description =
      "manufactured compressible Navier-Stokes solution on the periodic unit square (or cube)";
  spec.declare = [](Params& p) {
    declare_common_parameters(p, 32, 0.2);
    declare_viscous_parameters(p, 10.0, "Reynolds number U L / nu (U = 1, L = 1)",
                               "Mach number of U at the mean temperature", 1e-2);
    p.declare_real("bulk_ratio", 0.0, "bulk viscosity / mu (0: Stokes hypothesis)", 0.0, 100.0);
    p.declare_int("dim", 2, "dimension: 2 (unit square) or 3 (unit cube)", 2, 3);
  };
  spec.run = [](DriverContext& ctx) {
    const ReferenceFlow flow = reference_flow_from_parameters(ctx.params);  // U = L = 1
    return ctx.params.get_int("dim") == 3 ? run<3>(ctx, flow) : run<2>(ctx, flow);
  };
  return run_driver(argc, argv, spec);
}
