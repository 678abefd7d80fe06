// sod: Sod's shock tube (rho, u, p = 1, 0, 1 | 0.125, 0, 0.1; gamma = 1.4; interface at x = 0.5
// of a unit tube; t_end = 0.2) as a thin 2D strip, periodic in y, with slip walls at x = 0 and 1.
// The error is measured against the exact Riemann solution (Toro 2009, ch. 4).
//
// resolution: particles along the tube (the strip is `strip_width` particles wide).
// The case files set the Barth-Jespersen limiter; without one the preset's limiter applies (none
// for every preset): scheme fields come from the preset and from case files or --set only.
// --check: density L1 error (volume-weighted over the tube) below check.density_l1.
//
//   sod --case cases/sod/default.toml
#include "analysis/shock_tube.hpp"
#include "driver/flow_case.hpp"

using namespace mlsale;

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "sod";
  spec.description = "Sod's shock tube on a periodic strip, against the exact Riemann solution";
  spec.declare = [](Params& p) {
    declare_common_parameters(p, 400, 0.2);
    p.declare_int("strip_width", 8, "particles across the periodic strip", 6, 64);
    p.declare_real("check.density_l1", 3.0e-3, "--check: largest density L1 error", 0.0, 1e3);
  };
  spec.run = [](DriverContext& ctx) {
    const Params& p = ctx.params;
    const Real dx = 1.0 / static_cast<Real>(p.get_int("resolution"));
    const ShockTube<2> tube = ShockTube<2>::sod();
    FlowCase<2> fc;
    fc.box.hi = Vec<2>(1.0, dx * static_cast<Real>(p.get_int("strip_width")));
    fc.box.periodic = {false, true};
    fc.physics.gas = IdealGas(tube.gamma());
    fc.reference_length = 1.0;
    for (auto& s : fc.sides) s.type = BoundaryType::slip_wall;
    fc.initial = [tube](const Vec<2>& x) { return tube.primitive(x, 0.0); };
    fc.exact = [tube](const Vec<2>& x, Real t) { return tube.primitive(x, t); };
    const FlowResult<2> r = run_flow_case<2>(ctx, fc);
    const Real l1 = r.errors->density.l1, tol = p.get_real("check.density_l1");
    ctx.report() << "check: density L1 " << l1 << (l1 <= tol ? " <= " : " > ") << tol << "\n";
    return l1 <= tol;
  };
  return run_driver(argc, argv, spec);
}
