// sod: Sod's shock tube (rho, u, p = 1, 0, 1 | 0.125, 0, 0.1; gamma = 1.4; interface at x = 0.5
// of a unit tube; t_end = 0.2) as a thin 2D strip, periodic in y, with slip walls at x = 0 and 1.
// The error is measured against the exact Riemann solution (Toro 2009, ch. 4).
// dim = 3: the tube extruded, a box strip_width x strip_width particles across, periodic in y and
// z, with the 3D box walls (face quadrature) at x = 0 and 1 (issue 20).
//
// resolution: particles along the tube (the strip is `strip_width` particles wide).
// The case files set the Barth-Jespersen limiter; without one the preset's limiter applies (none
// for every preset): scheme fields come from the preset and from case files or --set only.
// --check: density L1 error (volume-weighted over the tube) below check.density_l1; with
// check.plateau > 0 also the mean density of each star plateau and the mean velocity over both
// within that relative deviation of the exact star state; and every particle inside the tube.
// The plateaus are the particles whose exact state is the star state over +-check.plateau_margin
// particle spacings (away from the waves that bound them).
//
//   sod --case cases/sod/default.toml
#include <algorithm>
#include <cmath>

#include "analysis/shock_tube.hpp"
#include "driver/flow_case.hpp"

using namespace mlsale;

namespace {

struct Plateaus {
  Real rho_left = 0, rho_right = 0, u = 0, p = 0;  // means over the plateau particles
  Index n_left = 0, n_right = 0, outside = 0;
};

template <int Dim>
Plateaus measure_plateaus(const ShockTube<Dim>& tube, const ParticleSet<Dim>& s,
                          const IdealGas& gas, Real t, Real margin) {
  const ExactRiemann& R = tube.riemann();
  Plateaus m;
  auto in_star = [&](Real x, Real rho_star) {
    for (Real d : {-margin, 0.0, margin})
      if (std::abs(tube.primitive(Vec<Dim>::Unit(0) * (x + d), t)[0] - rho_star) > 1e-12 * rho_star)
        return false;
    return true;
  };
  for (Index i = 0; i < s.size(); ++i) {
    const Real x = s.x(0, i);
    if (x < 0 || x > 1) ++m.outside;
    const auto q = Euler<Dim>::to_primitive(s.U.col(i), gas);
    const bool left = in_star(x, R.rho_star_left()), right = in_star(x, R.rho_star_right());
    if (!left && !right) continue;
    (left ? m.rho_left : m.rho_right) += q[0];
    ++(left ? m.n_left : m.n_right);
    m.u += q[1];
    m.p += q[Dim + 1];
  }
  const Index n = m.n_left + m.n_right;
  if (m.n_left) m.rho_left /= static_cast<Real>(m.n_left);
  if (m.n_right) m.rho_right /= static_cast<Real>(m.n_right);
  if (n) {
    m.u /= static_cast<Real>(n);
    m.p /= static_cast<Real>(n);
  }
  return m;
}

template <int Dim>
bool run(DriverContext& ctx) {
  const Params& p = ctx.params;
  const Real dx = 1.0 / static_cast<Real>(p.get_int("resolution"));
  const ShockTube<Dim> tube = ShockTube<Dim>::sod();
  FlowCase<Dim> fc;
  fc.box.hi = Vec<Dim>::Constant(dx * static_cast<Real>(p.get_int("strip_width")));
  fc.box.hi[0] = 1.0;
  fc.box.periodic.fill(true);
  fc.box.periodic[0] = false;
  fc.physics.gas = IdealGas(tube.gamma());
  fc.reference_length = 1.0;
  for (auto& s : fc.sides) s.type = BoundaryType::slip_wall;
  fc.initial = [tube](const Vec<Dim>& x) { return tube.primitive(x, 0.0); };
  fc.exact = [tube](const Vec<Dim>& x, Real t) { return tube.primitive(x, t); };
  const FlowResult<Dim> r = run_flow_case<Dim>(ctx, fc);
  const Real l1 = r.errors->density.l1, tol = p.get_real("check.density_l1");
  ctx.report() << "check: density L1 " << l1 << (l1 <= tol ? " <= " : " > ") << tol << "\n";

  const ExactRiemann& R = tube.riemann();
  const Plateaus m = measure_plateaus(tube, r.final_state, fc.physics.gas, r.t_end,
                                      p.get_real("check.plateau_margin") * dx);
  auto dev = [](Real v, Real exact) { return v / exact - 1; };
  const Real d_left = dev(m.rho_left, R.rho_star_left()),
             d_right = dev(m.rho_right, R.rho_star_right()), d_u = dev(m.u, R.u_star()),
             d_p = dev(m.p, R.p_star());
  ctx.summary.set("particles_outside", static_cast<Real>(m.outside));
  const bool found = m.n_left > 0 && m.n_right > 0;
  if (found) {
    ctx.summary.set("plateau_density_left", m.rho_left);
    ctx.summary.set("plateau_density_right", m.rho_right);
    ctx.summary.set("plateau_velocity", m.u);
    ctx.summary.set("plateau_pressure", m.p);
    ctx.report() << "star plateaus (" << m.n_left << " | " << m.n_right << " particles): density "
                 << m.rho_left << " (exact " << R.rho_star_left() << ", " << 100 * d_left
                 << " %) | " << m.rho_right << " (exact " << R.rho_star_right() << ", "
                 << 100 * d_right << " %), velocity " << m.u << " (exact " << R.u_star() << ", "
                 << 100 * d_u << " %), pressure " << m.p << " (exact " << R.p_star() << ", "
                 << 100 * d_p << " %)\n";
  } else {
    // At coarse resolution the margin leaves no particle of a plateau to average over.
    ctx.report() << "star plateaus: " << m.n_left << " | " << m.n_right
                 << " particles farther than check.plateau_margin from the waves (none "
                    "measured)\n";
  }
  ctx.report() << "particles outside the tube: " << m.outside << "\n";
  bool ok = l1 <= tol && m.outside == 0;
  const Real ptol = p.get_real("check.plateau");
  if (ptol > 0) {
    const Real worst = std::max({std::abs(d_left), std::abs(d_right), std::abs(d_u)});
    ctx.report() << "check: plateau deviation " << worst
                 << (worst <= ptol && found ? " <= " : " > ") << ptol
                 << (found ? "" : " (a plateau has no particles)") << "\n";
    ok = ok && found && worst <= ptol;
  }
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "sod";
  spec.description = "Sod's shock tube on a periodic strip, against the exact Riemann solution";
  spec.declare = [](Params& p) {
    declare_common_parameters(p, 400, 0.2);
    p.declare_int("strip_width", 8, "particles across the periodic strip", 6, 64);
    p.declare_real("check.density_l1", 3.0e-3, "--check: largest density L1 error", 0.0, 1e3);
    p.declare_real("check.plateau", 0.0,
                   "--check: largest relative deviation of the mean star-plateau density (each "
                   "side) and velocity from the exact star state (0: not checked)",
                   0.0, 1.0);
    p.declare_real("check.plateau_margin", 10.0,
                   "plateau particles: exact star state over +- this many spacings", 0.0, 100.0);
    p.declare_int("dim", 2, "dimension: 2 (strip), or 3 (the tube extruded, periodic in y, z)", 2,
                  3);
  };
  spec.run = [](DriverContext& ctx) {
    return ctx.params.get_int("dim") == 3 ? run<3>(ctx) : run<2>(ctx);
  };
  return run_driver(argc, argv, spec);
}
