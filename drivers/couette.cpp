// couette: start-up plane Couette flow between no-slip walls at y = 0 (at rest) and y = H = 1
// (moving with U = 1), periodic in x, from rest. Exact (incompressible) solution:
//   u(y, t) = y + sum_n 2 (-1)^n / (n pi) sin(n pi y) e^{-n^2 pi^2 nu t}
// Walls adiabatic unless wall_temperature > 0 (isothermal). Re = U H / nu (key `re`), Mach `mach`.
// t_end is given in diffusion times H^2 / nu (key `t_diffusion`).
// --check: velocity L2 error relative to the L2 norm of the exact profile below check.velocity_rel.
#include <cmath>

#include "driver/flow_case.hpp"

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
    const Real gamma = 1.4, nu = 1.0 / p.get_real("re");
    resolve_diffusion_time(p, 1.0 / nu);  // H = 1
    const Real p0 = 1.0 / (gamma * std::pow(p.get_real("mach"), 2));
    const Real dx = 1.0 / static_cast<Real>(p.get_int("resolution"));
    FlowCase<2> fc;
    fc.box.hi = Vec<2>(dx * static_cast<Real>(p.get_int("strip_width")), 1.0);
    fc.box.periodic = {true, false};
    fc.physics.gas = IdealGas(gamma);
    fc.physics.mu = nu;
    fc.physics.prandtl = p.get_real("prandtl");
    for (auto& s : fc.sides) {
      s.type = BoundaryType::no_slip_wall;
      s.temperature = p.get_real("wall_temperature");
    }
    fc.sides[3].velocity = Vec<2>(1.0, 0.0);
    auto field = [=](const Vec<2>& x, Real t) {
      Real u = x[1];
      if (t <= 0)
        u = 0;
      else
        for (int n = 1; n < 400; ++n) {
          const Real e = std::exp(-n * n * M_PI * M_PI * nu * t);
          if (e < 1e-17) break;
          u += 2 * (n % 2 ? -1.0 : 1.0) / (n * M_PI) * std::sin(n * M_PI * x[1]) * e;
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
