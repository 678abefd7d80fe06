// poiseuille: body-force-driven start-up channel flow between no-slip walls at rest at y = 0 and
// y = H = 1, periodic in x, from rest. The body force f = 8 nu / H^2 (along x) sets the steady
// centreline speed to U = 1. Exact (incompressible) solution of u_t = nu u_yy + f,
// u(0) = u(H) = 0, u(y, 0) = 0:
//   u(y, t) = f/(2 nu) y (H - y) - sum_{n odd} 4 f H^2 / (nu pi^3 n^3) sin(n pi y/H) e^{-n^2 pi^2
//   nu t/H^2}
// Walls adiabatic unless wall_temperature > 0 (isothermal). Re = U H / nu (key `re`), Mach `mach`.
// t_end is given in diffusion times H^2 / nu (key `t_diffusion`).
// --check: velocity L2 error relative to the L2 norm of the exact profile below check.velocity_rel.
#include <cmath>

#include "driver/flow_case.hpp"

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
    const Real gamma = 1.4, nu = 1.0 / p.get_real("re"), H = 1.0, f = 8 * nu / (H * H);
    resolve_diffusion_time(p, H * H / nu);
    const Real p0 = 1.0 / (gamma * std::pow(p.get_real("mach"), 2));
    const Real dx = H / static_cast<Real>(p.get_int("resolution"));
    FlowCase<2> fc;
    fc.box.hi = Vec<2>(dx * static_cast<Real>(p.get_int("strip_width")), H);
    fc.box.periodic = {true, false};
    fc.physics.gas = IdealGas(gamma);
    fc.physics.mu = nu;
    fc.physics.prandtl = p.get_real("prandtl");
    fc.physics.body_force = Vec<2>(f, 0.0);
    for (auto& s : fc.sides) {
      s.type = BoundaryType::no_slip_wall;
      s.temperature = p.get_real("wall_temperature");
    }
    auto field = [=](const Vec<2>& x, Real t) {
      const Real y = x[1];
      Real u = 0;
      if (t > 0) {
        u = f / (2 * nu) * y * (H - y);
        for (int n = 1; n < 800; n += 2) {
          const Real e = std::exp(-n * n * M_PI * M_PI * nu * t / (H * H));
          if (e < 1e-17) break;
          u -= 4 * f * H * H / (nu * std::pow(M_PI * n, 3)) * std::sin(n * M_PI * y / H) * e;
        }
      }
      return Euler<2>::primitive(1.0, Vec<2>(u, 0.0), p0);
    };
    fc.initial = [=](const Vec<2>& x) { return field(x, 0.0); };
    fc.exact = field;
    const FlowResult<2> r = run_flow_case<2>(ctx, fc);
    return check_relative_velocity_error<2>(ctx, fc, r);
  };
  return run_driver(argc, argv, spec);
}
