// poiseuille: body-force-driven start-up channel flow between no-slip walls at rest at y = 0 and
// y = H = 1, periodic in x, from rest. The body force f = 8 nu / H^2 (along x) sets the steady
// centreline speed to U = 1. Exact (incompressible) solution of u_t = nu u_yy + f,
// u(0) = u(H) = 0, u(y, 0) = 0 (lib/analysis/poiseuille_startup.hpp):
//   u(y, t) = f/(2 nu) y (H - y) - sum_{n odd} 4 f H^2 / (nu pi^3 n^3) sin(n pi y/H) e^{-n^2 pi^2
//   nu t/H^2}
// Walls adiabatic unless wall_temperature > 0 (isothermal). Re = U H / nu (key `re`), Mach `mach`.
// t_end is given in diffusion times H^2 / nu (key `t_diffusion`).
// --check: velocity L2 error relative to the L2 norm of the exact profile below check.velocity_rel.
#include "analysis/poiseuille_startup.hpp"
#include "driver/flow_case.hpp"
#include "driver/flow_physics_params.hpp"

using namespace mlsale;

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "poiseuille";
  spec.description =
      "body-force-driven start-up channel flow between no-slip walls, against the Fourier series";
  spec.declare = [](Params& p) {
    declare_common_parameters(p, 20, 0.0);
    declare_viscous_parameters(p, 1.0, "Reynolds number U H / nu (U: steady centreline speed)",
                               "Mach number of the steady centreline speed", 1e-2);
    declare_channel_parameters(p);
  };
  spec.run = [](DriverContext& ctx) {
    Params& p = ctx.params;
    const ReferenceFlow flow = reference_flow_from_parameters(p);  // U = H = 1
    PoiseuilleStartup<2> exact;
    exact.nu = flow.viscosity();
    exact.p0 = flow.pressure();
    const Real H = exact.height;
    resolve_diffusion_time(p, exact.diffusion_time());
    const Real dx = H / static_cast<Real>(p.get_int("resolution"));
    FlowCase<2> fc;
    fc.box.hi = Vec<2>(dx * static_cast<Real>(p.get_int("strip_width")), H);
    fc.box.periodic = {true, false};
    fc.physics = flow.physics<2>();
    fc.physics.body_force = Vec<2>(exact.body_force(), 0.0);
    for (auto& s : fc.sides) {
      s.type = BoundaryType::no_slip_wall;
      s.temperature = p.get_real("wall_temperature");
    }
    fc.initial = [exact](const Vec<2>& x) { return exact.primitive(x, 0.0); };
    fc.exact = [exact](const Vec<2>& x, Real t) { return exact.primitive(x, t); };
    const FlowResult<2> r = run_flow_case<2>(ctx, fc);
    return check_relative_velocity_error<2>(ctx, fc, r);
  };
  return run_driver(argc, argv, spec);
}
