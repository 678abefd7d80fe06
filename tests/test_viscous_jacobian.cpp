// The implicit (diffusive) part of the operator: its exact Jacobian against central finite
// differences of rhs_implicit, the two-ring pattern, consistency and conservation, and that an
// inviscid operator builds nothing implicit.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "semidiscrete/operator.hpp"
#include "support/clouds.hpp"

using namespace mlsale;
using Model = Euler<2>;

namespace {

// Random smooth state: a few Fourier modes with random amplitudes and phases in every variable.
void random_smooth_state(ParticleSet<2>& p, const IdealGas& gas, unsigned seed) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<Real> U(-1, 1);
  Real a[4][3], ph[4][3];
  for (int v = 0; v < 4; ++v)
    for (int m = 0; m < 3; ++m) {
      a[v][m] = U(gen);
      ph[v][m] = 3 * U(gen);
    }
  auto f = [&](int v, Real x, Real y) {
    Real s = 0;
    for (int m = 0; m < 3; ++m)
      s += a[v][m] * std::sin(2 * M_PI * ((m + 1) * x + (m % 2) * y) + ph[v][m]);
    return s;
  };
  for (Index i = 0; i < p.size(); ++i) {
    const Real x = p.x(0, i), y = p.x(1, i);
    const auto q = Model::primitive(
        1 + 0.2 * f(0, x, y), Vec<2>(0.5 * f(1, x, y), 0.5 * f(2, x, y)), 1 + 0.2 * f(3, x, y));
    p.U.col(i) = Model::to_conserved(q, gas);
  }
}

struct JacobianCheck {
  Real worst_rel = 0;  // largest relative error among entries above the round-off floor
  Index outside = 0;   // FD nonzeros outside the pattern
  Index compared = 0;
  Index worst_row = -1, worst_col = -1;
  Real worst_fd = 0, worst_exact = 0;
  Real worst_abs = 0;  // largest |FD - exact| / max |J| over all entries
};

JacobianCheck check_jacobian(SemiDiscreteOperator<2>& op) {
  auto y = op.initial_state();
  const Index n = op.size();
  CsrMatrix J = op.jacobian_pattern();
  op.jacobian_implicit(0.0, y.data(), J);
  // Dense FD Jacobian by columns.
  std::vector<Real> fp(n), fm(n), fp2(n), fm2(n);
  Eigen::MatrixXd Jfd(n, n);
  for (Index c = 0; c < n; ++c) {
    const Real y0 = y[c];
    const Real eps = 1e-5 * std::max(std::abs(y0), 1e-2);
    y[c] = y0 + eps;
    op.rhs_implicit(0.0, y.data(), fp.data());
    y[c] = y0 - eps;
    op.rhs_implicit(0.0, y.data(), fm.data());
    y[c] = y0 + 0.5 * eps;
    op.rhs_implicit(0.0, y.data(), fp2.data());
    y[c] = y0 - 0.5 * eps;
    op.rhs_implicit(0.0, y.data(), fm2.data());
    y[c] = y0;
    // Richardson extrapolation of two central differences: truncation error O(eps^4).
    for (Index r = 0; r < n; ++r)
      Jfd(r, c) = (4 * (fp2[r] - fm2[r]) / eps - (fp[r] - fm[r]) / (2 * eps)) / 3;
  }
  Eigen::MatrixXd Jex = Eigen::MatrixXd::Zero(n, n);
  for (Index r = 0; r < n; ++r)
    for (Index k = J.row_ptr[r]; k < J.row_ptr[r + 1]; ++k) Jex(r, J.col[k]) = J.val[k];
  const Real scale = Jex.cwiseAbs().maxCoeff();
  // FD truncation (eps^4 f^(5)) and cancellation (1e-16 |f| / eps) set a floor near 1e-10
  // scale: entries below 1e-4 scale are compared in absolute terms only.
  const Real floor = 1e-4 * scale;
  JacobianCheck out;
  std::vector<char> in_pattern;
  for (Index r = 0; r < n; ++r) {
    in_pattern.assign(n, 0);
    for (Index k = J.row_ptr[r]; k < J.row_ptr[r + 1]; ++k) in_pattern[J.col[k]] = 1;
    for (Index c = 0; c < n; ++c) {
      if (std::abs(Jfd(r, c)) > 1e-9 * scale && !in_pattern[c]) ++out.outside;
      out.worst_abs = std::max(out.worst_abs, std::abs(Jfd(r, c) - Jex(r, c)) / scale);
      if (std::abs(Jex(r, c)) < floor && std::abs(Jfd(r, c)) < floor) continue;
      const Real rel = std::abs(Jfd(r, c) - Jex(r, c)) / std::max(std::abs(Jex(r, c)), floor);
      if (rel > out.worst_rel) {
        out.worst_rel = rel;
        out.worst_row = r;
        out.worst_col = c;
        out.worst_fd = Jfd(r, c);
        out.worst_exact = Jex(r, c);
      }
      ++out.compared;
    }
  }
  return out;
}

FlowPhysics<2> viscous_physics(bool sutherland) {
  FlowPhysics<2> ph;
  ph.mu = 0.05;
  ph.prandtl = 0.7;
  if (sutherland) {
    ph.viscosity_law = ViscosityLaw::sutherland;
    ph.T_ref = 1.0;
    ph.sutherland_S = 0.4;
    ph.bulk_ratio = 0.6;
  }
  return ph;
}

// A lattice channel strip n across holding the steady Poiseuille parabola u = 4 y (1 - y) at
// rest density and Mach 0.1 pressure.
testing::ChannelStrip parabola_channel(Index n) {
  auto c = testing::channel_strip(n);
  auto& p = c.particles;
  IdealGas gas;
  const Real pres = 100.0 / gas.gamma;
  for (Index i = 0; i < p.size(); ++i) {
    const Real y = p.x(1, i);
    p.U.col(i) =
        Model::to_conserved(Model::primitive(1.0, Vec<2>(4 * y * (1 - y), 0.0), pres), gas);
  }
  return c;
}

// Largest |viscous force / body force - 1| over the rows of the parabola channel: the parabola
// is steady under the body force 8 mu per unit volume, so every row's force should balance it.
Real worst_parabola_force(SemiDiscreteOperator<2>& op, const ParticleSet<2>& p) {
  const auto y = op.initial_state();
  std::vector<Real> f(y.size());
  op.rhs_implicit(0, y.data(), f.data());
  Real worst = 0;
  for (Index i = 0; i < p.size(); ++i)
    worst = std::max(worst, std::abs(-f[i * 4 + 1] / (8.0 * p.volume[i]) - 1));
  return worst;
}

}  // namespace

TEST_CASE("inviscid operator builds no implicit part", "[viscous]") {
  auto p = testing::unit_cloud<2>(10, 0.3, true, 1.3);
  random_smooth_state(p, IdealGas{}, 3);
  SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, SchemeSettings{},
                             FlowPhysics<2>{});
  CHECK_FALSE(op.has_implicit());
  CHECK(op.counters().pattern_builds == 0);
  CHECK_THROWS(op.jacobian_pattern());
  auto y = op.initial_state();
  CHECK(op.explicit_stable_dt(0, y.data()) == op.advective_stable_dt(y.data()));
}

TEST_CASE("viscous flow on moving particles: either treatment, no assembled Jacobian",
          "[viscous]") {
  // A moving cloud has no assembled Jacobian (IMEX runs with GMRES and J v in the conserved
  // unknowns only); the explicit treatment puts the viscous limit into the stable step.
  auto p = testing::unit_cloud<2>(8, 0.0, true, 1.3);
  random_smooth_state(p, IdealGas{}, 3);
  SchemeSettings s;
  s.transport = Transport::lagrangian;
  SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, s,
                             viscous_physics(false));
  CHECK(op.has_implicit());
  CHECK_FALSE(op.has_jacobian());
  CHECK(op.implicit_unknowns() == p.size() * 4);
  CHECK(op.size() == p.size() * 7);
  const auto y = op.initial_state();
  CHECK(op.explicit_stable_dt(0, y.data()) == op.advective_stable_dt(y.data()));
  op.set_diffusion_treatment(DiffusionTreatment::explicit_);
  CHECK(op.explicit_stable_dt(0, y.data()) ==
        std::min(op.advective_stable_dt(y.data()), op.viscous_stable_dt(y.data())));
  // f_I has no position or volume part: those unknowns' stage values are explicit.
  std::vector<Real> f(y.size());
  op.rhs_implicit(0, y.data(), f.data());
  for (Index k = op.implicit_unknowns(); k < op.size(); ++k) CHECK(f[k] == 0.0);
}

TEST_CASE("exact Jacobian of rhs_implicit matches central differences, periodic jittered clouds",
          "[viscous]") {
  for (auto vf : {ViscousFlux::average, ViscousFlux::compact})
    for (auto ff : {FluxForm::g_minus_fi, FluxForm::g})
      for (bool suth : {false, true}) {
        auto p = testing::unit_cloud<2>(9, 0.3, true, 1.3, 11);
        random_smooth_state(p, IdealGas{}, 5);
        SchemeSettings s;
        s.viscous_flux = vf;
        s.flux = ff;
        // Degree-2 viscous gradients under degree-1 areas: other weights, the same chain rule.
        s.viscous_degree = suth ? 2 : 0;
        SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, s,
                                   viscous_physics(suth));
        REQUIRE(op.has_implicit());
        const auto r = check_jacobian(op);
        INFO(to_string(vf) << " " << to_string(ff) << " sutherland " << suth << ": worst relative "
                           << r.worst_rel << " over " << r.compared << ", outside " << r.outside
                           << ", worst at (" << r.worst_row << ", " << r.worst_col << ") fd "
                           << r.worst_fd << " exact " << r.worst_exact << ", worst absolute/scale "
                           << r.worst_abs << ", viscous degree " << s.viscous_degree);
        CHECK(r.compared > 1000);
        CHECK(r.worst_abs < 1e-8);
        CHECK(r.worst_rel < 1e-6);
        CHECK(r.outside == 0);
      }
}

TEST_CASE("exact Jacobian with no-slip walls (moving, isothermal, adiabatic)", "[viscous]") {
  for (auto vf : {ViscousFlux::average, ViscousFlux::compact})
    for (int vdeg : {0, 2, -1, -2}) {  // -1, -2: mls-sph-ale, viscous_area = consistent_closed,
                                       // consistent_walls_conservative
      // Degree 2 needs six neighbours at the corner quadrature points: h = 1.6 dx, its default.
      // consistent_closed at h = 1.3 dx falls back to degree 1 at the corner points lacking them.
      auto p = testing::unit_cloud<2>(9, 0.3, false, vdeg == 2 ? 1.6 : 1.3, 13);
      random_smooth_state(p, IdealGas{}, 9);
      std::array<BoundaryCondition<2>, 4> sides{};
      for (auto& b : sides) b.type = BoundaryType::no_slip_wall;
      sides[3].velocity = Vec<2>(1.0, 0.0);  // moving lid
      sides[2].temperature = 1.2;            // isothermal bottom; the others adiabatic
      sides[0].temperature = 0.9;
      const Box<2> box = testing::unit_box<2>(false);
      const auto b = make_box_boundary(box, 1.0 / 9, p.h[0], sides);
      SchemeSettings s = vdeg < 0 ? scheme_preset("mls-sph-ale") : SchemeSettings{};
      if (vdeg < 0)
        s.viscous_area =
            vdeg == -1 ? AreaForm::consistent_closed : AreaForm::consistent_walls_conservative;
      s.viscous_flux = vf;
      s.viscous_degree = std::max(vdeg, 0);  // 2: the wall values and gradients from degree 2 too
      if (vdeg == 2) s.viscous_area = AreaForm::consistent_walls;  // its own areas in the pair sum
      SemiDiscreteOperator<2> op(p, box, b, s, viscous_physics(true));
      const auto r = check_jacobian(op);
      INFO(to_string(vf) << " viscous degree " << vdeg << ": worst relative " << r.worst_rel
                         << " over " << r.compared << ", outside " << r.outside << ", worst at ("
                         << r.worst_row << ", " << r.worst_col << ") fd " << r.worst_fd << " exact "
                         << r.worst_exact << ", worst absolute/scale " << r.worst_abs);
      CHECK(r.worst_abs < 1e-8);
      CHECK(r.worst_rel < 1e-6);
      CHECK(r.outside == 0);
    }
}

TEST_CASE("diffusive part vanishes for uniform flow and conserves with plain G", "[viscous]") {
  IdealGas gas;
  auto p = testing::unit_cloud<2>(12, 0.3, true, 1.3);
  const auto q = Model::primitive(1.2, Vec<2>(0.3, -0.2), 0.8);
  for (Index i = 0; i < p.size(); ++i) p.U.col(i) = Model::to_conserved(q, gas);
  for (auto vf : {ViscousFlux::average, ViscousFlux::compact}) {
    SchemeSettings s;
    s.viscous_flux = vf;
    SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, s,
                               viscous_physics(false));
    auto y = op.initial_state();
    std::vector<Real> f(y.size());
    op.rhs_implicit(0, y.data(), f.data());
    Real worst = 0;
    for (Real v : f) worst = std::max(worst, std::abs(v));
    CHECK(worst < 1e-13);
  }
  random_smooth_state(p, gas, 21);
  for (auto vf : {ViscousFlux::average, ViscousFlux::compact}) {
    SchemeSettings s;
    s.viscous_flux = vf;
    s.flux = FluxForm::g;
    SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, s,
                               viscous_physics(false));
    auto y = op.initial_state();
    std::vector<Real> f(y.size());
    op.rhs_implicit(0, y.data(), f.data());
    Model::State tot = Model::State::Zero();
    Real sc = 0;
    for (Index i = 0; i < p.size(); ++i)
      for (int v = 0; v < 4; ++v) {
        tot[v] += f[i * 4 + v];
        sc += std::abs(f[i * 4 + v]);
      }
    INFO(to_string(vf) << " totals " << tot.transpose() << " scale " << sc);
    CHECK(tot.cwiseAbs().maxCoeff() < 1e-13 * sc);
    CHECK(std::abs(f[0]) == 0.0);  // no mass diffusion
  }
}

TEST_CASE("Jacobian and implicit RHS are bit-identical on 1 and 2 threads", "[viscous]") {
  auto p = testing::unit_cloud<2>(12, 0.3, true, 1.3);
  random_smooth_state(p, IdealGas{}, 4);
  SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, SchemeSettings{},
                             viscous_physics(true));
  auto y = op.initial_state();
  std::vector<std::vector<Real>> f(2, std::vector<Real>(y.size()));
  std::vector<CsrMatrix> J(2, op.jacobian_pattern());
  for (int t = 0; t < 2; ++t) {
    omp_set_num_threads(t + 1);
    op.rhs_implicit(0, y.data(), f[t].data());
    op.jacobian_implicit(0, y.data(), J[t]);
  }
  omp_set_num_threads(2);
  CHECK(f[0] == f[1]);
  CHECK(J[0].val == J[1].val);
}

TEST_CASE("explicit stable step includes the viscous limit only for explicit treatment",
          "[viscous]") {
  auto p = testing::unit_cloud<2>(10, 0.0, true, 1.3);
  random_smooth_state(p, IdealGas{}, 4);
  FlowPhysics<2> ph = viscous_physics(false);
  ph.mu = 10.0;  // viscous limit far below the acoustic one
  SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, SchemeSettings{}, ph);
  auto y = op.initial_state();
  const Real adv = op.advective_stable_dt(y.data()), visc = op.viscous_stable_dt(y.data());
  CHECK(visc < adv);
  CHECK(op.explicit_stable_dt(0, y.data()) == adv);
  op.set_diffusion_treatment(DiffusionTreatment::explicit_);
  CHECK(op.explicit_stable_dt(0, y.data()) == visc);
  // The limit must respect an ERK stability interval of about 2: dt * lambda_max <= 2.
  const Real lambda = op.implicit_spectral_radius(y.data());
  INFO("lambda_max " << lambda << " dt_visc " << visc << " product " << lambda * visc);
  CHECK(lambda * visc < 2.0);
  CHECK(lambda * visc > 0.5);  // not needlessly small
}

// Per-point wall velocities (a regularised cavity lid): the same values as the condition's
// velocity give bit-identical right-hand sides, a varying profile changes only rows next to the
// lid, and the exact Jacobian still matches finite differences.
TEST_CASE("per-point wall velocity: uniform profile is the condition, a profile is local",
          "[viscous][boundary]") {
  auto p = testing::unit_cloud<2>(10, 0.25, false, 1.3, 5);
  random_smooth_state(p, IdealGas{}, 17);
  std::array<BoundaryCondition<2>, 4> sides{};
  for (auto& b : sides) {
    b.type = BoundaryType::no_slip_wall;
    b.temperature = 1.0;
  }
  sides[3].velocity = Vec<2>(1.0, 0.0);
  const Box<2> box = testing::unit_box<2>(false);
  const auto plain = make_box_boundary(box, 0.1, p.h[0], sides);
  auto same = plain, profile = plain;
  for (Index q = 0; q < plain.size(); ++q) {
    same.velocity.push_back(plain.conditions[plain.condition[q]].velocity);
    const Real x = plain.point[q][0];
    const bool lid = plain.normal[q][1] > 0.5;
    profile.velocity.push_back(lid ? Vec<2>(16 * x * x * (1 - x) * (1 - x), 0.0) : Vec<2>::Zero());
  }
  auto rhs = [&](const Boundary<2>& b, bool implicit) {
    SemiDiscreteOperator<2> op(p, box, b, SchemeSettings{}, viscous_physics(false));
    op.set_diffusion_treatment(DiffusionTreatment::implicit);
    auto y = op.initial_state();
    std::vector<Real> f(y.size());
    if (implicit)
      op.rhs_implicit(0, y.data(), f.data());
    else
      op.rhs_explicit(0, y.data(), f.data());
    return f;
  };
  for (bool implicit : {false, true}) {
    const auto f0 = rhs(plain, implicit), f1 = rhs(same, implicit), f2 = rhs(profile, implicit);
    CHECK(f0 == f1);
    Real far = 0, near = 0;
    for (Index i = 0; i < p.size(); ++i)
      for (int v = 0; v < 4; ++v) {
        const Real d = std::abs(f2[i * 4 + v] - f0[i * 4 + v]);
        Real& worst = p.x(1, i) < 1 - 2.2 * p.h[0] ? far : near;  // two-ring reach of the lid
        worst = std::max(worst, d);
      }
    INFO((implicit ? "implicit" : "explicit")
         << ": change near the lid " << near << ", away " << far);
    CHECK(near > 1e-3);
    CHECK(far == 0.0);
  }
  SemiDiscreteOperator<2> op(p, box, profile, SchemeSettings{}, viscous_physics(false));
  const auto r = check_jacobian(op);
  INFO("worst relative " << r.worst_rel << ", worst absolute/scale " << r.worst_abs);
  CHECK(r.worst_rel < 1e-6);
  CHECK(r.outside == 0);
}

TEST_CASE("viscous force on the steady Poiseuille parabola: exact inside, measured at the walls",
          "[viscous]") {
  // u = 4 y (1 - y) between no-slip walls at y = 0 and 1, mu = 1: the viscous force balances the
  // body force 8 V_i exactly. Away from the walls (beyond the two-particle layer whose MLS
  // supports reach the wall) degree-1 MLS with the compact flux reproduces that to round-off on
  // a lattice. The first two layers do not: the row-averaged ratio is measured as 1.163 and
  // 0.592 (resolution-independent, 40 and 80 across), which is the source of the Poiseuille
  // start-up error of docs/viscous.md (a profile offset set up between rows 1 and 2).
  for (Index n : {40, 80}) {
    auto c = parabola_channel(n);
    auto& p = c.particles;
    FlowPhysics<2> ph;
    ph.mu = 1.0;
    SemiDiscreteOperator<2> op(p, c.spec.box, c.walls, SchemeSettings{}, ph);
    auto y = op.initial_state();
    std::vector<Real> f(y.size());
    op.rhs_implicit(0, y.data(), f.data());
    std::vector<Real> ratio(static_cast<std::size_t>(n), 0.0);
    for (Index i = 0; i < p.size(); ++i) {
      const auto row = static_cast<std::size_t>(std::floor(p.x(1, i) * n));
      ratio[row] += -f[i * 4 + 1] / (8.0 * p.volume[i]) / 6.0;
    }
    Real interior = 0;
    for (Index r = 3; r < n - 3; ++r)
      interior = std::max(interior, std::abs(ratio[static_cast<std::size_t>(r)] - 1));
    INFO(n << " across: rows 1, 2, 3: " << ratio[0] << ", " << ratio[1] << ", " << ratio[2]
           << "; largest interior deviation " << interior);
    CHECK(interior < 1e-4);
    CHECK(std::abs(ratio[0] - ratio[static_cast<std::size_t>(n - 1)]) < 1e-9);  // symmetric
    CHECK(std::abs(ratio[0] - 1.163) < 0.01);
    CHECK(std::abs(ratio[1] - 0.592) < 0.01);
  }
}

TEST_CASE("viscous force on the Poiseuille parabola with degree-2 viscous gradients", "[viscous]") {
  // Degree-2 gradients are exact for the parabola, so the compact interface flux is the exact
  // linear stress at each pair midpoint and at each wall point. What is left is the first moment
  // of the areas: exact on every row with consistent_walls (to the tolerance of its CG), so every
  // row balances the body force to 3e-6; the default areas leave the wall rows free, and those
  // rows stay off.
  for (Index n : {20, 40}) {
    auto c = parabola_channel(n);
    auto& p = c.particles;
    FlowPhysics<2> ph;
    ph.mu = 1.0;
    for (AreaForm area : {AreaForm::consistent_walls, AreaForm::consistent}) {
      SchemeSettings s;
      s.area = area;
      s.viscous_degree = 2;
      SemiDiscreteOperator<2> op(p, c.spec.box, c.walls, s, ph);
      const Real worst = worst_parabola_force(op, p);
      INFO(n << " across, " << to_string(area) << ": largest |force / body force - 1| " << worst);
      if (area == AreaForm::consistent_walls)
        CHECK(worst < 1e-5);
      else
        CHECK(worst > 0.05);
    }
  }
}

TEST_CASE("energy input of a quadratic shear: the default areas conserve, wall-row moments leak",
          "[viscous]") {
  // u = y^2 between adiabatic walls, the upper one moving at 1 (u = 1 there), mu = 0.05:
  // degree-2 gradients are exact, the wall stress is 2 mu, and a conservative diffusive part
  // adds up to the wall work 2 mu L_x. The default areas nearly close every row (measured
  // 5.8e-5). Making the wall rows' first moments exact opens those rows, and the -D_i of
  // G_ij - F_i, which holds tau_i . u_i, then leaks: measured 6.8e-3 with consistent_walls and
  // 4.7e-3 with consistent_walls_closed, whose wall rows close but whose next rows open
  // (docs/viscous.md).
  auto c = testing::channel_strip(20);
  auto& p = c.particles;
  IdealGas gas;
  for (Index i = 0; i < p.size(); ++i)
    p.U.col(i) = Model::to_conserved(
        Model::primitive(1.0, Vec<2>(std::pow(p.x(1, i), 2), 0.0), 100.0 / gas.gamma), gas);
  std::array<BoundaryCondition<2>, 4> sides{};
  for (auto& b : sides) b.type = BoundaryType::no_slip_wall;
  sides[3].velocity = Vec<2>(1.0, 0.0);
  const auto walls = make_box_boundary(c.spec.box, 1.0 / 20, p.h[0], sides);
  const FlowPhysics<2> ph = viscous_physics(false);
  const Real expected = 2 * ph.mu * c.spec.box.length()[0];
  auto input_error = [&](AreaForm va) {
    SchemeSettings s;
    s.viscous_area = va;
    s.viscous_degree = 2;
    SemiDiscreteOperator<2> op(p, c.spec.box, walls, s, ph);
    auto y = op.initial_state();
    std::vector<Real> f(y.size());
    op.rhs_implicit(0, y.data(), f.data());
    Real total = 0;
    for (Index i = 0; i < p.size(); ++i) total += f[i * 4 + 3];
    return std::abs(total / expected - 1);
  };
  const Real e_default = input_error(AreaForm::consistent);
  const Real e_walls = input_error(AreaForm::consistent_walls);
  const Real e_closed = input_error(AreaForm::consistent_walls_closed);
  INFO("relative error of the energy input: consistent " << e_default << ", consistent_walls "
                                                         << e_walls << ", consistent_walls_closed "
                                                         << e_closed);
  CHECK(e_default < 2e-4);
  CHECK(e_walls > 10 * e_default);
  CHECK(e_closed < e_walls);
}

TEST_CASE("consistent and conservative walls: the parabola balances, adiabatic walls conserve",
          "[viscous]") {
  // Two forms: consistent_closed and consistent_walls_conservative.
  // consistent_walls_conservative: the same two properties from the wall band alone, with the
  // wall flux's spreading weights as unknowns beside the areas (WallSpreadCorrection); every
  // other row keeps consistent_conservative's areas.
  for (AreaForm form : {AreaForm::consistent_closed, AreaForm::consistent_walls_conservative}) {
    INFO(to_string(form));
    // The mls-sph-ale preset with scheme.viscous_area = consistent_closed (both moments of every
    // row, the wall term included), which brings degree-2 viscous gradients on the wall rows and
    // wall points and leaves degree 1 elsewhere. The compact flux is then exact for the parabola on
    // every row of a lattice channel, where the defaults leave the first two rows at 1.163 and
    // 0.592.
    SchemeSettings defaults = scheme_preset("mls-sph-ale");
    defaults.viscous_area = form;
    for (Index n : {20, 40}) {
      auto c = parabola_channel(n);
      auto& p = c.particles;
      FlowPhysics<2> ph;
      ph.mu = 1.0;
      SemiDiscreteOperator<2> op(p, c.spec.box, c.walls, defaults, ph);
      const Real worst = worst_parabola_force(op, p);
      const auto& st = op.geometry().viscous_area_correction();
      INFO(n << " across: largest |force / body force - 1| " << worst << "; CG " << st.iterations
             << ", change " << st.max_relative_change << ", reversed " << st.reversed_after);
      CHECK(worst < 1e-5);  // measured 1.9e-6 and 2.6e-6 (the degree-2 MLS at the wall points)
    }
    // Adiabatic walls: the diffusive part's energy input is exactly the wall work
    // sum_q w_q (tau_q n_q) . u_b, because every row closes. With u_b = (U, 0) on both walls that
    // is U times the x-momentum input, to round-off, for any state: checked on a random smooth
    // state, lattice and jittered. And with u = y^2 (the upper wall at 1, the lower at rest) the
    // input is the exact wall work 2 mu L_x up to the degree-2 MLS wall gradient (measured 2.4e-7
    // on the lattice, 9e-12 jittered); with consistent_walls it was off by 6.8e-3.
    for (Real jitter : {0.0, 0.25}) {
      auto c = testing::channel_strip(20);
      c.spec.jitter = jitter;
      c.spec.seed = 11;
      auto& p = c.particles;
      p = make_lattice(c.spec);
      const FlowPhysics<2> ph = viscous_physics(false);
      IdealGas gas;
      for (int state = 0; state < 2; ++state) {
        std::array<BoundaryCondition<2>, 4> sides{};
        for (auto& b : sides) b.type = BoundaryType::no_slip_wall;
        if (state == 0) {
          random_smooth_state(p, gas, 3);
          sides[2].velocity = sides[3].velocity = Vec<2>(0.7, 0.0);
        } else {
          for (Index i = 0; i < p.size(); ++i)
            p.U.col(i) = Model::to_conserved(
                Model::primitive(1.0, Vec<2>(std::pow(p.x(1, i), 2), 0.0), 100.0 / gas.gamma), gas);
          sides[3].velocity = Vec<2>(1.0, 0.0);
        }
        const auto walls = make_box_boundary(c.spec.box, 1.0 / 20, p.h[0], sides);
        SemiDiscreteOperator<2> op(p, c.spec.box, walls, defaults, ph);
        auto y = op.initial_state();
        std::vector<Real> f(y.size());
        op.rhs_implicit(0, y.data(), f.data());
        Real energy = 0, momentum = 0, scale = 0;
        for (Index i = 0; i < p.size(); ++i) {
          energy += f[i * 4 + 3];
          momentum += f[i * 4 + 1];
          scale = std::max(scale, std::abs(f[i * 4 + 3]));
        }
        if (state == 0) {
          INFO("jitter " << jitter << ", random state: energy input " << energy
                         << ", U x momentum input " << 0.7 * momentum << ", difference "
                         << energy - 0.7 * momentum << ", largest row " << scale);
          // round-off and the CG tolerance of the closure (1e-12 of its right-hand side)
          CHECK(std::abs(energy - 0.7 * momentum) < 1e-12 * scale);  // measured 1e-13
        } else {
          const Real expected = 2 * ph.mu * c.spec.box.length()[0];
          INFO("jitter " << jitter << ", u = y^2: relative error of the energy input "
                         << std::abs(energy / expected - 1));
          CHECK(std::abs(energy / expected - 1) < 1e-6);
        }
      }
    }
  }
}
