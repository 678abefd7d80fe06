// ns_manufactured: a manufactured solution of the full compressible Navier–Stokes system on the
// periodic unit square (lib/analysis/manufactured.hpp): density, velocity and temperature are
// travelling sinusoids with different wave vectors and frequencies, kept exact by the source
// S = dU/dt + div F - div D added to the explicit part. Mean flow (0.4, -0.3) with amplitudes
// 0.3 and 0.25 (reference speed U = 1), density 1 +- 0.2, temperature T0 (1 +- 0.1) with T0 set
// by the Mach number of U. Re = U L / nu (key `re`, L = 1), constant mu, Stokes hypothesis
// unless bulk_ratio > 0, heat flux from the Prandtl number.
// --check: relative L2 velocity error below check.velocity_rel (density, velocity and pressure
// norms are all reported; --ladder gives the observed order of each).
#include <cmath>
#include <memory>

#include "analysis/manufactured.hpp"
#include "driver/flow_case.hpp"
#include "driver/flow_physics_params.hpp"

using namespace mlsale;

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "ns_manufactured";
  spec.description = "manufactured compressible Navier-Stokes solution on the periodic unit square";
  spec.declare = [](Params& p) {
    declare_common_parameters(p, 32, 0.2);
    declare_viscous_parameters(p, 10.0, "Reynolds number U L / nu (U = 1, L = 1)",
                               "Mach number of U at the mean temperature", 1e-2);
    p.declare_real("bulk_ratio", 0.0, "bulk viscosity / mu (0: Stokes hypothesis)", 0.0, 100.0);
  };
  spec.run = [](DriverContext& ctx) {
    Params& p = ctx.params;
    const ReferenceFlow flow = reference_flow_from_parameters(p);  // U = L = 1
    FlowCase<2> fc;
    fc.box.periodic = {true, true};
    fc.physics = flow.physics<2>();  // rho ~ 1
    fc.physics.bulk_ratio = p.get_real("bulk_ratio");
    // c(T0) = U / mach: flow.temperature() up to rounding, kept in this order (bitwise runs).
    const Real T0 = 1.0 / (flow.gamma * fc.physics.gas.R * flow.mach * flow.mach);
    const auto ms = std::make_shared<ManufacturedNS2>(fc.physics.gas, T0, fc.physics.mu,
                                                      fc.physics.bulk_ratio, fc.physics.prandtl);
    fc.physics.source = [ms](const Vec<2>& x, Real t, Real* S) { ms->source(x, t, S); };
    fc.exact = [ms](const Vec<2>& x, Real t) {
      const auto q = ms->primitive(x, t);
      return Euler<2>::primitive(q[0], Vec<2>(q[1], q[2]), q[3]);
    };
    fc.initial = [exact = fc.exact](const Vec<2>& x) { return exact(x, 0.0); };
    const FlowResult<2> r = run_flow_case<2>(ctx, fc);
    return check_relative_velocity_error<2>(ctx, fc, r);
  };
  return run_driver(argc, argv, spec);
}
