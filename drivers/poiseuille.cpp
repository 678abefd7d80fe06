// poiseuille: body-force-driven start-up channel flow between no-slip walls at rest at y = 0 and
// y = H = 1, periodic in x, from rest. The body force f = 8 nu / H^2 (along x) sets the steady
// centreline speed to U = 1. Exact (incompressible) solution of u_t = nu u_yy + f,
// u(0) = u(H) = 0, u(y, 0) = 0 (lib/analysis/poiseuille_startup.hpp):
//   u(y, t) = f/(2 nu) y (H - y) - sum_{n odd} 4 f H^2 / (nu pi^3 n^3) sin(n pi y/H) e^{-n^2 pi^2
//   nu t/H^2}
// Walls adiabatic unless wall_temperature > 0 (isothermal). Re = U H / nu (key `re`), Mach `mach`.
// t_end is given in diffusion times H^2 / nu (key `t_diffusion`).
// --check: velocity L2 error relative to the L2 norm of the exact profile below check.velocity_rel.
// dim = 3: the square duct (issue 20), periodic in x (strip_width particles along it), no-slip
// walls at y = ±H/2 and z = ±H/2, f = U ν / (c H²) with c = 0.07367 the duct's steady centreline
// coefficient, against the steady single series minus the double sine series of the start-up
// (lib/analysis/duct_startup.hpp). `resolution` particles across H in y and z.
#include "analysis/duct_startup.hpp"
#include "analysis/poiseuille_startup.hpp"
#include "driver/flow_case.hpp"
#include "driver/flow_physics_params.hpp"

using namespace mlsale;

namespace {

// The channel (2D: walls at y = 0, H) or the square duct (3D: walls at y, z = ±H/2), periodic
// along x, and its exact solution.
template <int Dim>
struct Channel;
template <>
struct Channel<2> {
  using Exact = PoiseuilleStartup<2>;
  static Box<2> box(Real length, Real H) {
    Box<2> b;
    b.hi = Vec<2>(length, H);
    b.periodic = {true, false};
    return b;
  }
};
template <>
struct Channel<3> {
  using Exact = DuctStartup;
  static Box<3> box(Real length, Real H) {
    Box<3> b;
    b.lo = Vec<3>(0.0, -0.5 * H, -0.5 * H);
    b.hi = Vec<3>(length, 0.5 * H, 0.5 * H);
    b.periodic = {true, false, false};
    return b;
  }
};

template <int Dim>
bool run(DriverContext& ctx) {
  Params& p = ctx.params;
  const ReferenceFlow flow = reference_flow_from_parameters(p);  // U = H = 1
  typename Channel<Dim>::Exact exact;
  exact.nu = flow.viscosity();
  exact.p0 = flow.pressure();
  const Real H = exact.height;
  resolve_diffusion_time(p, exact.diffusion_time());
  const Real dx = H / static_cast<Real>(p.get_int("resolution"));
  FlowCase<Dim> fc;
  fc.box = Channel<Dim>::box(dx * static_cast<Real>(p.get_int("strip_width")), H);
  fc.physics = flow.physics<Dim>();
  fc.physics.body_force = Vec<Dim>::Zero();
  fc.physics.body_force[0] = exact.body_force();
  for (auto& s : fc.sides) {
    s.type = BoundaryType::no_slip_wall;
    s.temperature = p.get_real("wall_temperature");
  }
  fc.initial = [exact](const Vec<Dim>& x) { return exact.primitive(x, 0.0); };
  fc.exact = [exact](const Vec<Dim>& x, Real t) { return exact.primitive(x, t); };
  const FlowResult<Dim> r = run_flow_case<Dim>(ctx, fc);
  return check_relative_velocity_error<Dim>(ctx, fc, r);
}

}  // namespace

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "poiseuille";
  spec.description =
      "body-force-driven start-up channel (or square-duct) flow between no-slip walls, against "
      "the Fourier series";
  spec.declare = [](Params& p) {
    declare_common_parameters(p, 20, 0.0);
    declare_viscous_parameters(p, 1.0, "Reynolds number U H / nu (U: steady centreline speed)",
                               "Mach number of the steady centreline speed", 1e-2);
    declare_channel_parameters(p);
    p.declare_int("dim", 2, "dimension: 2 (channel) or 3 (square duct)", 2, 3);
  };
  spec.run = [](DriverContext& ctx) {
    return ctx.params.get_int("dim") == 3 ? run<3>(ctx) : run<2>(ctx);
  };
  return run_driver(argc, argv, spec);
}
