// isentropic_vortex: Shu's isentropic vortex (strength beta = 5, gamma = 1.4) advected with
// velocity (1, 1) through the periodic box [0, 10]^2; after one period (t = 10) it is back at
// its start, so the exact solution is the initial field. Smooth flow: no limiter.
//
// resolution: particles along the box side (10 length units).
// dim = 3: the same vortex extruded along z (w = 0) in the periodic box [0, 10]^2 x [0, depth].
// --check: density L2 error below check.density_l2.
// Convergence ladder: isentropic_vortex --case cases/isentropic_vortex/ci.toml --ladder 20,40,80
#include "analysis/isentropic_vortex.hpp"
#include "driver/flow_case.hpp"

using namespace mlsale;

namespace {

// The vortex in the box [0, 10]^2 (× [0, depth] in 3D, the 2D field extruded along z, w = 0: still
// an exact Euler solution, the same code path with Dim = 3).
template <int Dim>
bool run_vortex(DriverContext& ctx) {
  const Params& p = ctx.params;
  FlowCase<Dim> fc;
  fc.box.hi = Vec<Dim>::Constant(10.0);
  if constexpr (Dim == 3) fc.box.hi[2] = p.get_real("depth");
  fc.box.periodic.fill(true);
  fc.physics.gas = IdealGas(1.4);
  fc.reference_length = 10.0;
  IsentropicVortex vortex;
  vortex.beta = p.get_real("beta");
  const Vec<2> lo = fc.box.lo.template head<2>(), hi = fc.box.hi.template head<2>();
  // (rho, u, v, p) in the plane, w = 0 in 3D
  auto exact = [vortex, lo, hi](const Vec<Dim>& x, Real t) {
    const IsentropicVortex::Primitive q = vortex.primitive(x.template head<2>(), t, lo, hi);
    typename Euler<Dim>::Primitive out = Euler<Dim>::Primitive::Zero();
    out.template head<3>() = q.template head<3>();
    out[Dim + 1] = q[3];
    return out;
  };
  fc.initial = [exact](const Vec<Dim>& x) { return exact(x, 0.0); };
  fc.exact = exact;
  const FlowResult<Dim> r = run_flow_case<Dim>(ctx, fc);
  const Real l2 = r.errors->density.l2, tol = p.get_real("check.density_l2");
  ctx.report() << "check: density L2 " << l2 << (l2 <= tol ? " <= " : " > ") << tol << "\n";
  return l2 <= tol;
}

}  // namespace

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "isentropic_vortex";
  spec.description = "Shu's isentropic vortex in a periodic box, against the exact solution";
  spec.declare = [](Params& p) {
    declare_common_parameters(p, 64, 10.0);
    p.declare_real("beta", 5.0, "vortex strength", 0.0, 10.0);
    p.declare_real("check.density_l2", 1e-2, "--check: largest density L2 error", 0.0, 1e3);
    p.declare_int("dim", 2, "dimension: 2, or 3 for the vortex extruded along z (w = 0)", 2, 3);
    p.declare_real("depth", 10.0,
                   "dim = 3: the periodic box's extent along z (resolution sets the spacing, "
                   "10 / resolution)",
                   1e-3, 1e3);
  };
  spec.run = [](DriverContext& ctx) {
    return ctx.params.get_int("dim") == 3 ? run_vortex<3>(ctx) : run_vortex<2>(ctx);
  };
  return run_driver(argc, argv, spec);
}
