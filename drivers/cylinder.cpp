// cylinder: uniform flow (U = 1, +x) past a circular cylinder of diameter D = 1 at the origin,
// Re = U D / nu (key `re`), free-stream Mach `mach` (at most 0.3). Body-fitted graded cloud of
// staggered polar rings: `resolution` particles across the diameter sets the spacing at the body
// (pi * resolution particles around it), every ring is as thick as it is wide along the ring
// (r_{k+1/2} = r_{k-1/2} (1 + dtheta)), out to `far_field_radius` (in D) where a characteristic
// far-field boundary holds the free stream. Volumes are the exact annular sectors, h is
// h_over_dx times the local spacing. The body is an isothermal no-slip wall, weakly imposed on two
// Gauss points per arc segment.
//
// Forces on the body per unit span, from the final or current state with the run's MLS shape
// functions at the body's quadrature points: pressure part  sum_q w_q p_q n_q  and viscous part
// -sum_q w_q tau_q . n_q (n_q points from the fluid into the body; tau from the MLS velocity
// gradient with the same wall correction as the viscous wall flux, docs/viscous.md), as
// cd = F_x / (rho U^2 D / 2), cl = F_y / (...), every `forces.interval` (series `forces`).
// Steady runs (steady.tolerance > 0, for Re <= 40): cd, cd_pressure, cd_viscous, the
// recirculation length behind the body (first zero of u on the axis, in D) and the separation
// angle (sign change of the wall shear on the upper surface, degrees from the rear stagnation
// point). Unsteady runs: strouhal (lift zero crossings over the second half of the run), mean cd
// and cl_amplitude over the same window.
// --check: cd within check.cd_tolerance of check.cd_expected (when expected > 0), and a steady
// solve (integrator.method = steady) converged.
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>

#include "analysis/body_forces.hpp"
#include "analysis/probe.hpp"
#include "core/errors.hpp"
#include "driver/flow_case.hpp"
#include "driver/flow_physics_params.hpp"
#include "io/snapshot.hpp"
#include "particles/ring_cloud.hpp"
#include "scheme/scheme_settings.hpp"

using namespace mlsale;

namespace {

// The body's points for BodyForces: the same as the body in make_boundary.
BodyForces body_forces(const RingLayout& rc, Real R, const Box<2>& box,
                       const SchemeSettings& scheme, const IdealGas& gas, Real mu) {
  Boundary<2> body;
  add_ring_circle(body, rc, R, true, 0, 0.0);
  return BodyForces(std::move(body), box, scheme.approx.kernel, scheme.approx.degree,
                    scheme.effective_h_over_dx(), gas, mu);
}

// Recirculation length behind the body (in D): u on the axis, first sign change from negative
// to positive. Right behind the body u is ~0 (no slip) and its sign there is noise: the bubble
// starts at the first reversed point within 0.5 D and ends where u turns positive again.
Real recirculation_length(const BodyForces& bf, const ParticleSet<2>& s, Real R, Real D,
                          Real r_out) {
  std::vector<Vec<2>> axis;
  for (Real x = R + 0.005 * D; x < std::min(R + 10 * D, r_out); x += 0.005 * D)
    axis.emplace_back(x, 0.0);
  Eigen::MatrixXd vel(2, s.size());
  for (Index i = 0; i < s.size(); ++i) vel.col(i) = s.U.col(i).segment<2>(1) / s.U(0, i);
  Eigen::MatrixXd ua, ga;
  std::vector<Real> ha;
  for (const auto& x : axis) ha.push_back(s.h[0] * std::max(1.0, x.norm() / R));
  interpolate_with_gradient_at<2>(s.x, s.h, bf.box(), bf.kernel(), bf.degree(), vel, axis, ha, ua,
                                  ga);
  Index first = -1;
  for (Index k = 0; k < ua.cols() && axis[k][0] < R + 0.5 * D; ++k)
    if (ua(0, k) < 0) {
      first = k;
      break;
    }
  if (first >= 0)
    for (Index k = first + 1; k < ua.cols(); ++k)
      if (ua(0, k) >= 0) {
        const Real x0 = axis[k - 1][0], x1 = axis[k][0];
        const Real xz = x0 + (x1 - x0) * ua(0, k - 1) / (ua(0, k - 1) - ua(0, k));
        return (xz - R) / D;
      }
  return 0;
}

// Separation: on the upper surface (0 < theta < pi) the wall shear changes sign where the
// attached boundary layer leaves; the angle is measured from the rear (theta = 0), in degrees.
Real separation_angle(const std::vector<Vec<2>>& bp, const std::vector<Real>& shear) {
  for (std::size_t q = 1; q < bp.size() / 2; ++q)
    if ((shear[q - 1] < 0) != (shear[q] < 0)) {
      const Real t0 = std::atan2(bp[q - 1][1], bp[q - 1][0]), t1 = std::atan2(bp[q][1], bp[q][0]);
      return (t0 + (t1 - t0) * shear[q - 1] / (shear[q - 1] - shear[q])) * 180 / M_PI;
    }
  return 0;
}

// The forces every forces.interval (series `forces`), and at the end of the run the final
// forces, recirculation, separation and, over the second half of the history, the unsteady
// measures (see the top of this file).
class CylinderForces : public SampledObserver<2> {
 public:
  struct Setup {
    Real re, D, U, R, r_out, q_ref;  // q_ref = rho U^2 D / 2
    int n_theta;
    std::size_t rings;
  };
  // make_forces: BodyForces for the scheme the run resolved for its cloud, built at the first
  // sample (the MLS degree of the force evaluation is the run's).
  using MakeForces = std::function<BodyForces(const SchemeSettings&)>;
  CylinderForces(Real interval, MakeForces make_forces, Setup s)
      : SampledObserver<2>(interval), make_forces_(std::move(make_forces)), s_(s) {}
  void write_results(const RunView<2>& end, RunOutputs& out) override;
  Real cd() const { return cd_final_; }  // after the run

 protected:
  void sample(const RunView<2>& v) override {
    const Forces f = forces(v)(v.particles(), nullptr);
    const Vec<2> tot = f.pressure + f.viscous;
    const Real q = s_.q_ref;
    history_.push_back({v.t, tot[0] / q, f.pressure[0] / q, f.viscous[0] / q, tot[1] / q});
  }

 private:
  void unsteady_measures(RunOutputs& out) const;
  const BodyForces& forces(const RunView<2>& v) {
    if (!forces_) forces_.emplace(make_forces_(v.op().scheme()));
    return *forces_;
  }
  MakeForces make_forces_;
  std::optional<BodyForces> forces_;
  Setup s_;
  std::vector<std::vector<double>> history_;  // t, cd, cd_p, cd_v, cl
  Real cd_final_ = 0;
};

void CylinderForces::unsteady_measures(RunOutputs& out) const {
  if (history_.size() <= 8) return;
  const auto& history = history_;
  const Real t_half = 0.5 * history.back()[0];
  std::vector<Real> crossings;
  Real cd_sum = 0, cl_min = 1e300, cl_max = -1e300;
  int count = 0;
  for (std::size_t k = 1; k < history.size(); ++k) {
    if (history[k][0] < t_half) continue;
    cd_sum += history[k][1];
    ++count;
    cl_min = std::min(cl_min, history[k][4]);
    cl_max = std::max(cl_max, history[k][4]);
    const Real a = history[k - 1][4], b = history[k][4];
    if ((a < 0) != (b < 0))
      crossings.push_back(history[k - 1][0] + (history[k][0] - history[k - 1][0]) * a / (a - b));
  }
  out.summary.set("cd_mean", cd_sum / std::max(1, count));
  out.summary.set("cl_amplitude", 0.5 * (cl_max - cl_min));
  // A symmetric steady wake has a lift at round-off whose sign flips at random: those zero
  // crossings are not shedding (the CI cylinder at Re 20 gave a "Strouhal 2.5" from cl ~ 1e-17).
  const bool shedding = 0.5 * (cl_max - cl_min) > 1e-6 * std::abs(cd_sum / std::max(1, count));
  if (shedding && crossings.size() >= 3) {
    const Real period = 2 * (crossings.back() - crossings.front()) / (crossings.size() - 1.0);
    out.summary.set("strouhal", s_.D / (s_.U * period));
    char line[200];
    std::snprintf(line, sizeof line,
                  "second half: mean cd %.4f, cl amplitude %.4f, Strouhal %.4f (%zu lift "
                  "zero crossings)\n",
                  cd_sum / std::max(1, count), 0.5 * (cl_max - cl_min), s_.D / (s_.U * period),
                  crossings.size());
    out.report << line;
  }
}

void CylinderForces::write_results(const RunView<2>& end, RunOutputs& out) {
  const ParticleSet<2>& s = end.particles();
  const Real q_ref = s_.q_ref;
  std::vector<Real> shear;
  const BodyForces& bf = forces(end);
  const Forces f = bf(s, &shear);
  cd_final_ = (f.pressure[0] + f.viscous[0]) / q_ref;
  out.summary.set("cd", cd_final_);
  out.summary.set("cd_pressure", f.pressure[0] / q_ref);
  out.summary.set("cd_viscous", f.viscous[0] / q_ref);
  out.summary.set("cl", (f.pressure[1] + f.viscous[1]) / q_ref);
  char line[200];
  std::snprintf(line, sizeof line,
                "\ncylinder at Re %g, %ld particles (%d around the body, %zu rings, far field "
                "at %.1f D)\ncd %.4f (pressure %.4f, viscous %.4f), cl %.4f\n",
                s_.re, static_cast<long>(s.size()), s_.n_theta, s_.rings, s_.r_out / s_.D,
                cd_final_, f.pressure[0] / q_ref, f.viscous[0] / q_ref,
                (f.pressure[1] + f.viscous[1]) / q_ref);
  out.report << line;
  const Real L = recirculation_length(bf, s, s_.R, s_.D, s_.r_out);
  const std::vector<Vec<2>>& bp = bf.body().point;
  const Real sep = separation_angle(bp, shear);
  out.summary.set("recirculation_length", L);
  out.summary.set("separation_angle_deg", sep);
  std::snprintf(line, sizeof line,
                "recirculation length %.4f D, separation angle %.2f deg from the rear\n", L, sep);
  out.report << line;
  unsteady_measures(out);
  if (out.writer) {
    out.writer->write_series("forces", {"time", "cd", "cd_pressure", "cd_viscous", "cl"}, history_);
    std::vector<std::vector<double>> wall;
    for (std::size_t q = 0; q < bp.size(); ++q)
      wall.push_back({std::atan2(bp[q][1], bp[q][0]) * 180 / M_PI, shear[q]});
    out.writer->write_series("wall_shear", {"theta_deg", "tau_w"}, wall);
    out.writer->write_summary(
        {{"cd", cd_final_}, {"recirculation_length", L}, {"separation_angle_deg", sep}});
  }
}

}  // namespace

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "cylinder";
  spec.description = "flow past a circular cylinder: drag, lift, recirculation, Strouhal number";
  spec.declare = [](Params& p) {
    declare_common_parameters(p, 20, 60.0);
    declare_flow_physics_parameters(p, {20.0, "Reynolds number U D / nu", 1e-3, 1e5, 0.2,
                                        "free-stream Mach number", 1e-3, 0.3});
    p.declare_real("far_field_radius", 20.0, "radius of the far-field boundary, in D", 2.0, 1e3);
    p.declare_real("perturbation", 0.0,
                   "initial transverse velocity blob behind the body, in U (starts shedding)", 0.0,
                   1.0);
    p.declare_real("forces.interval", 0.1, "time between force samples (series forces)", 1e-6, 1e6);
    p.declare_real("check.cd_expected", 0.0, "--check: expected drag coefficient (0: no check)",
                   0.0, 100.0);
    p.declare_real("check.cd_tolerance", 0.05, "--check: allowed |cd - cd_expected|", 0.0, 100.0);
    declare_steady_parameters(p, 1e-4, 0.5);
  };
  spec.run = [](DriverContext& ctx) {
    Params& p = ctx.params;
    const Real D = 1, R = 0.5 * D, U = 1;
    const ReferenceFlow flow = reference_flow_from_parameters(p, U, D);
    const Real re = flow.re, nu = flow.viscosity(), p0 = flow.pressure();
    const int n_theta = std::max(
        16, static_cast<int>(std::lround(M_PI * D * static_cast<Real>(p.get_int("resolution")))));
    const RingLayout rc = ring_layout(R, p.get_real("far_field_radius") * D, n_theta);
    const Real r_out = rc.r_face.back();

    FlowCase<2> fc;
    fc.box.lo = Vec<2>(-r_out - 1, -r_out - 1);
    fc.box.hi = Vec<2>(r_out + 1, r_out + 1);
    fc.box.periodic = {false, false};
    fc.reference_length = D;
    fc.physics = flow.physics<2>();
    const Real T0 = flow.temperature();
    const auto free_stream = Euler<2>::primitive(1.0, Vec<2>(U, 0.0), p0);
    // A symmetric cloud keeps a symmetric wake for a long time: `perturbation` adds a transverse
    // velocity blob eps U exp(-|x - (D, 0)|^2 / (D/2)^2) behind the body to start the shedding.
    const Real eps = p.get_real("perturbation");
    fc.initial = [=](const Vec<2>& x) {
      auto q = free_stream;
      q[2] += eps * U * std::exp(-(x - Vec<2>(D, 0.0)).squaredNorm() / (0.25 * D * D));
      return q;
    };
    fc.make_cloud = [rc](Real, Real h_over_dx) { return make_ring_cloud(rc, h_over_dx); };
    // Body (condition 0, no-slip isothermal) and far field (condition 1), two Gauss points per arc.
    fc.make_boundary = [=](const ParticleSet<2>& c) {
      Boundary<2> b;
      BoundaryCondition<2> wall;
      wall.type = BoundaryType::no_slip_wall;
      wall.temperature = T0;
      BoundaryCondition<2> far;
      far.type = BoundaryType::far_field;
      far.density = 1.0;
      far.velocity = Vec<2>(U, 0.0);
      far.pressure = p0;
      b.conditions = {wall, far};
      add_ring_circle(b, rc, R, true, 0, c.h[0]);
      add_ring_circle(b, rc, r_out, false, 1, c.h[c.size() - 1]);
      return b;
    };

    const auto forces = std::make_shared<CylinderForces>(
        p.get_real("forces.interval"),
        [rc, R, box = fc.box, gas = fc.physics.gas, nu](const SchemeSettings& scheme) {
          return body_forces(rc, R, box, scheme, gas, nu);
        },
        CylinderForces::Setup{re, D, U, R, r_out, 0.5 * 1.0 * U * U * D, rc.n_theta,
                              rc.r_face.size() - 1});
    fc.observers.push_back(forces);
    const FlowResult<2> r = run_flow_case<2>(ctx, fc);
    // A steady solve (integrator.method = steady) passes only when it converged.
    const bool solved = !r.steady_solve || r.steady;
    if (!solved) ctx.report() << "check: the steady solve did not converge\n";
    const Real expected = p.get_real("check.cd_expected"), tol = p.get_real("check.cd_tolerance");
    if (expected <= 0) return solved;
    const Real cd_final = forces->cd();
    const bool ok = solved && std::abs(cd_final - expected) <= tol;
    ctx.report() << "check: cd " << cd_final << (ok ? " within " : " not within ") << tol << " of "
                 << expected << "\n";
    return ok;
  };
  return run_driver(argc, argv, spec);
}
