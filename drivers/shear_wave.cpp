// shear_wave: decaying transverse shear wave v = V sin(2 pi x) e^{-nu (2 pi)^2 t}, u = 0, on the
// periodic unit square (lib/analysis/shear_wave.hpp). Pressure and density are uniform, so only
// the viscous term acts on v: the case isolates the implicit (diffusive) part.
// nu = V L / Re with V = `amplitude`, L = 1; the background pressure p0 = rho0 V^2 / (gamma Ma^2).
// Viscous heating changes the pressure at O((gamma - 1) Ma^2) relative, the model floor of the
// comparison with the incompressible decay.
//
// --check: velocity L2 error relative to the exact amplitude's L2 norm below check.velocity_rel.
//   shear_wave --case cases/shear_wave/default.toml
//   temporal order: --set integrator.fixed_dt=...,integrator.order=3|4|5
#include "analysis/shear_wave.hpp"
#include "driver/flow_case.hpp"
#include "driver/flow_physics_params.hpp"

using namespace mlsale;

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "shear_wave";
  spec.description = "decaying shear wave on the periodic unit square (viscous part only)";
  spec.declare = [](Params& p) {
    declare_common_parameters(p, 24, 0.05);
    declare_viscous_parameters(p, 1.0, "Reynolds number V L / nu",
                               "Mach number of the wave amplitude", 1e-2);
    p.declare_real("amplitude", 1.0, "wave amplitude V", 0.0, 1e3);
  };

  spec.run = [](DriverContext& ctx) {
    const Params& p = ctx.params;
    const ReferenceFlow flow = reference_flow_from_parameters(p, p.get_real("amplitude"));
    FlowCase<2> fc;
    fc.box.periodic = {true, true};
    fc.physics = flow.physics<2>();  // rho0 = 1
    ShearWave<2> wave;
    wave.amplitude = flow.speed;
    wave.nu = flow.viscosity();
    wave.p0 = flow.pressure();
    fc.initial = [wave](const Vec<2>& x) { return wave.primitive(x, 0.0); };
    fc.exact = [wave](const Vec<2>& x, Real t) { return wave.primitive(x, t); };
    const FlowResult<2> r = run_flow_case<2>(ctx, fc);
    const Real norm = wave.velocity_rms(r.t_end);
    const Real rel = r.errors->velocity.l2 / norm, tol = p.get_real("check.velocity_rel");
    ctx.summary.set("velocity_rel_l2", rel);
    ctx.metrics.push_back({"velocity_rel_l2", rel});
    ctx.report() << "relative L2 velocity error " << rel << "\ncheck: " << rel
                 << (rel <= tol ? " <= " : " > ") << tol << "\n";
    return rel <= tol;
  };
  return run_driver(argc, argv, spec);
}
