// beltrami: the decaying Arnold–Beltrami–Childress (ABC) flow in the periodic unit cube, U = 1,
// L = 1, k = 2π, ν = 1 / Re (lib/analysis/beltrami.hpp):
//   u = e^{−ν k² t} (A sin kz + C cos ky,  B sin kx + A cos kz,  C sin ky + B cos kx),
//   p = p0 − ρ0 |u|² / 2,  p0 = ρ0 U² / (γ Ma²),
// an exact solution of the incompressible Navier–Stokes equations (u × ω = 0); the compressible
// run carries an O(Ma²) modelling floor. One e-folding time of the velocity is 1 / (ν k²) =
// Re / (4π²).
// Keys: resolution (particles per side), jitter, re, mach (default 0.1), prandtl, a, b, c.
//
// Reported: relative L2 velocity error ||u − u_exact|| / ||u_exact|| (velocity_rel_l2).
// --check: that relative error below check.velocity_rel.
//   beltrami --case cases/beltrami/default.toml
//   beltrami --case cases/beltrami/ci.toml --ladder 8,12
#include <algorithm>

#include "analysis/beltrami.hpp"
#include "driver/flow_case.hpp"
#include "driver/flow_physics_params.hpp"

using namespace mlsale;

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "beltrami";
  spec.description = "3D decaying Beltrami (ABC) flow in the periodic unit cube";
  spec.declare = [](Params& p) {
    declare_common_parameters(p, 16, 0.1);
    declare_viscous_parameters(p, 10.0, "Reynolds number U L / nu", "Mach number U / c0", 5e-2);
    p.declare_real("a", 1.0, "ABC amplitude A (of sin kz in u, cos kz in v)", -10.0, 10.0);
    p.declare_real("b", 1.0, "ABC amplitude B (of sin kx in v, cos kx in w)", -10.0, 10.0);
    p.declare_real("c", 1.0, "ABC amplitude C (of sin ky in w, cos ky in u)", -10.0, 10.0);
  };

  spec.run = [](DriverContext& ctx) {
    const Params& p = ctx.params;
    const ReferenceFlow flow = reference_flow_from_parameters(p);  // rho0 = U = L = 1
    FlowCase<3> fc;
    fc.box.periodic = {true, true, true};
    fc.physics = flow.physics<3>();
    BeltramiFlow bf;
    bf.re = flow.re;
    bf.p0 = flow.pressure();
    bf.a = p.get_real("a");
    bf.b = p.get_real("b");
    bf.c = p.get_real("c");
    fc.initial = [bf](const Vec<3>& x) { return bf.primitive(x, 0.0); };
    fc.exact = [bf](const Vec<3>& x, Real t) { return bf.primitive(x, t); };
    ctx.report() << "beltrami: e-folding time 1/(nu k^2) = " << bf.efolding_time() << "\n";
    const FlowResult<3> r = run_flow_case<3>(ctx, fc);
    // The ladder's measures (--ladder, check.min_order) are the velocity's only. The reference is
    // incompressible: the compressible run's density and pressure differ from it by the viscous
    // heating (and O(Ma^2)), a model error that does not fall with the resolution (density L2
    // 1.31e-3 at 16^3, 1.33e-3 at 24^3, jitter 0.25). The summary keeps every norm.
    auto& m = ctx.metrics;
    m.erase(std::remove_if(m.begin(), m.end(),
                           [](const auto& e) {
                             return e.first.rfind("density_", 0) == 0 ||
                                    e.first.rfind("pressure_", 0) == 0;
                           }),
            m.end());
    return check_relative_velocity_error<3>(ctx, fc, r);
  };
  return run_driver(argc, argv, spec);
}
