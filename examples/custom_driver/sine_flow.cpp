// sine_flow: a custom driver built against an installed mlsale (examples/custom_driver/).
// The case is described here, not in the library: a decaying sine flow on the periodic unit
// square, u = V sin(k y) e^{-nu k^2 t}, v = 0, k = 2 pi, rho and p uniform. u depends on y
// only, so div u = 0 and (u . grad) u = 0 and the momentum equation reduces to u_t = nu u_yy,
// which this satisfies exactly (up to the O((gamma - 1) Ma^2) viscous heating of the
// compressible equations). nu = V L / Re, p0 = rho0 V^2 / (gamma Ma^2) (reference_flow).
//
//   sine_flow [--case FILE] [--set key=value,...] [--out DIR] [--check]   (see --help)
// --check: exit code 0 when the relative L2 velocity error at t_end is below check.velocity_rel.
#include <cmath>

#include "driver/flow_case.hpp"
#include "driver/flow_physics_params.hpp"

using namespace mlsale;

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "sine_flow";
  spec.description =
      "decaying sine flow u = V sin(2 pi y) e^{-nu 4 pi^2 t} (custom driver example)";
  spec.declare = [](Params& p) {
    // Defaults sized for a test: 16^2 particles, a few implicit steps.
    declare_common_parameters(p, 16, 0.02);
    declare_viscous_parameters(p, 1.0, "Reynolds number V L / nu", "Mach number of V", 1.2e-2);
  };
  spec.run = [](DriverContext& ctx) {
    const ReferenceFlow flow = reference_flow_from_parameters(ctx.params);  // V = L = 1
    const Real k = 2 * M_PI, nu = flow.viscosity(), V = flow.speed, p0 = flow.pressure();
    FlowCase<2> fc;
    fc.box.periodic = {true, true};
    fc.physics = flow.physics<2>();  // rho0 = 1
    fc.exact = [=](const Vec<2>& x, Real t) {
      return Euler<2>::primitive(1.0, Vec<2>(V * std::sin(k * x[1]) * std::exp(-nu * k * k * t), 0),
                                 p0);
    };
    fc.initial = [exact = fc.exact](const Vec<2>& x) { return exact(x, 0.0); };
    const FlowResult<2> r = run_flow_case<2>(ctx, fc);
    return check_relative_velocity_error<2>(ctx, fc, r);
  };
  return run_driver(argc, argv, spec);
}
