// taylor_green: 2D decaying Taylor-Green vortex on the periodic unit square, U = 1, L = 1:
//   u =  U sin(2 pi x) cos(2 pi y) e^{-8 pi^2 t / Re},  v = -U cos(2 pi x) sin(2 pi y) e^{-8 pi^2 t
//   / Re} p = p0 + rho0 U^2 / 4 (cos 4 pi x + cos 4 pi y) e^{-16 pi^2 t / Re},  p0 = rho0 U^2 /
//   (gamma Ma^2)
// the exact incompressible solution (lib/analysis/taylor_green.hpp); the compressible run carries
// an O(Ma^2) modelling floor.
// Keys: re (Re = U L / nu), mach (default 0.1), prandtl.
//
// Reported: relative L2 velocity error ||u - u_exact|| / ||u_exact||.
// --check: that relative error below check.velocity_rel.
//   taylor_green --case cases/taylor_green/default.toml
//   taylor_green --case cases/taylor_green/ci.toml --ladder 16,24,32
#include "analysis/taylor_green.hpp"
#include "driver/flow_case.hpp"
#include "driver/flow_physics_params.hpp"

using namespace mlsale;

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "taylor_green";
  spec.description = "2D Taylor-Green vortex decay on the periodic unit square";
  spec.declare = [](Params& p) {
    declare_common_parameters(p, 32, 0.5);
    declare_viscous_parameters(p, 100.0, "Reynolds number U L / nu", "Mach number U / c0", 5e-2);
  };

  spec.run = [](DriverContext& ctx) {
    const Params& p = ctx.params;
    const ReferenceFlow flow = reference_flow_from_parameters(p);  // rho0 = U = L = 1
    FlowCase<2> fc;
    fc.box.periodic = {true, true};
    fc.physics = flow.physics<2>();
    TaylorGreenVortex<2> tg;
    tg.re = flow.re;
    tg.p0 = flow.pressure();
    fc.initial = [tg](const Vec<2>& x) { return tg.primitive(x, 0.0); };
    fc.exact = [tg](const Vec<2>& x, Real t) { return tg.primitive(x, t); };
    const FlowResult<2> r = run_flow_case<2>(ctx, fc);
    const Real norm = tg.velocity_rms(r.t_end);
    const Real rel = r.errors->velocity.l2 / norm, tol = p.get_real("check.velocity_rel");
    ctx.summary.set("velocity_rel_l2", rel);
    ctx.metrics.push_back({"velocity_rel_l2", rel});
    ctx.report() << "relative L2 velocity error " << rel << "\ncheck: " << rel
                 << (rel <= tol ? " <= " : " > ") << tol << "\n";
    return rel <= tol;
  };
  return run_driver(argc, argv, spec);
}
