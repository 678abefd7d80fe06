// isentropic_vortex: Shu's isentropic vortex (strength beta = 5, gamma = 1.4) advected with
// velocity (1, 1) through the periodic box [0, 10]^2; after one period (t = 10) it is back at
// its start, so the exact solution is the initial field. Smooth flow: no limiter.
//
// resolution: particles along the box side (10 length units).
// --check: density L2 error below check.density_l2.
// Convergence ladder: isentropic_vortex --case cases/isentropic_vortex/ci.toml --ladder 20,40,80
#include "analysis/isentropic_vortex.hpp"
#include "driver/flow_case.hpp"

using namespace mlsale;

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "isentropic_vortex";
  spec.description = "Shu's isentropic vortex in a periodic box, against the exact solution";
  spec.declare = [](Params& p) {
    declare_common_parameters(p, 64, 10.0);
    p.declare_real("beta", 5.0, "vortex strength", 0.0, 10.0);
    p.declare_real("check.density_l2", 1e-2, "--check: largest density L2 error", 0.0, 1e3);
  };
  spec.run = [](DriverContext& ctx) {
    const Params& p = ctx.params;
    FlowCase<2> fc;
    fc.box.hi = Vec<2>(10.0, 10.0);
    fc.box.periodic = {true, true};
    fc.physics.gas = IdealGas(1.4);
    fc.reference_length = 10.0;
    IsentropicVortex vortex;
    vortex.beta = p.get_real("beta");
    const Box<2> box = fc.box;
    fc.initial = [vortex, box](const Vec<2>& x) {
      return vortex.primitive(x, 0.0, box.lo, box.hi);
    };
    fc.exact = [vortex, box](const Vec<2>& x, Real t) {
      return vortex.primitive(x, t, box.lo, box.hi);
    };
    const FlowResult r = run_flow_case<2>(ctx, fc);
    const Real l2 = r.errors->density.l2, tol = p.get_real("check.density_l2");
    ctx.report() << "check: density L2 " << l2 << (l2 <= tol ? " <= " : " > ") << tol << "\n";
    return l2 <= tol;
  };
  return run_driver(argc, argv, spec);
}
