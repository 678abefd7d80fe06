// couette: start-up plane Couette flow between no-slip walls at y = 0 (at rest) and y = H = 1
// (moving with U = 1), periodic in x, from rest. Exact (incompressible) solution
// (lib/analysis/couette_startup.hpp):
//   u(y, t) = y + sum_n 2 (-1)^n / (n pi) sin(n pi y) e^{-n^2 pi^2 nu t}
// Walls adiabatic unless wall_temperature > 0 (isothermal). Re = U H / nu (key `re`), Mach `mach`.
// t_end is given in diffusion times H^2 / nu (key `t_diffusion`).
// --check: velocity L2 error relative to the L2 norm of the exact profile below check.velocity_rel.
#include "analysis/couette_startup.hpp"
#include "driver/flow_case.hpp"
#include "driver/flow_physics_params.hpp"

using namespace mlsale;

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "couette";
  spec.description = "start-up Couette flow between no-slip walls, against the Fourier series";
  spec.declare = [](Params& p) {
    declare_common_parameters(p, 20, 0.0);
    declare_viscous_parameters(p, 1.0, "Reynolds number U H / nu", "Mach number of the wall speed",
                               1e-2);
    declare_channel_parameters(p);
  };
  spec.run = [](DriverContext& ctx) {
    Params& p = ctx.params;
    const ReferenceFlow flow = reference_flow_from_parameters(p);  // U = H = 1
    CouetteStartup<2> exact;
    exact.nu = flow.viscosity();
    exact.p0 = flow.pressure();
    resolve_diffusion_time(p, exact.diffusion_time());
    const Real dx = 1.0 / static_cast<Real>(p.get_int("resolution"));
    FlowCase<2> fc;
    fc.box.hi = Vec<2>(dx * static_cast<Real>(p.get_int("strip_width")), exact.height);
    fc.box.periodic = {true, false};
    fc.physics = flow.physics<2>();
    for (auto& s : fc.sides) {
      s.type = BoundaryType::no_slip_wall;
      s.temperature = p.get_real("wall_temperature");
    }
    fc.sides[3].velocity = Vec<2>(exact.wall_speed, 0.0);
    fc.initial = [exact](const Vec<2>& x) { return exact.primitive(x, 0.0); };
    fc.exact = [exact](const Vec<2>& x, Real t) { return exact.primitive(x, t); };
    const FlowResult<2> r = run_flow_case<2>(ctx, fc);
    return check_relative_velocity_error<2>(ctx, fc, r);
  };
  return run_driver(argc, argv, spec);
}
