// The explicit MLS-SPH-ALE operator: conservation, free-stream preservation, determinism across
// threads, what is (not) rebuilt, and consistency of truncated supports at walls.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>

#include "semidiscrete/operator.hpp"
#include "support/clouds.hpp"
#include "time/integrator.hpp"

using namespace mlsale;
using Model = Euler<2>;

namespace {

// What a default IntegratorSettings was before its defaults became the declared keys' (method
// auto, order 0 = 3, cfl 0.5): these tests were written against explicit, order 4, cfl 1.
IntegratorSettings base_settings() {
  IntegratorSettings s;
  s.method = IntegratorMethod::explicit_;
  s.order = 4;
  s.cfl_safety = 1;
  return s;
}

SchemeSettings scheme_with(FluxForm flux, Reconstruction r = Reconstruction::linear) {
  SchemeSettings s;
  s.flux = flux;
  s.reconstruction = r;
  return s;
}

// A smooth, non-trivial state: density, velocity and pressure all vary.
void smooth_state(ParticleSet<2>& p, const IdealGas& gas, bool periodic) {
  for (Index i = 0; i < p.size(); ++i) {
    const Real x = p.x(0, i), y = p.x(1, i);
    const Real k = periodic ? 2 * M_PI : 2.3;
    const auto q = Model::primitive(1 + 0.2 * std::sin(k * x) * std::cos(k * y),
                                    Vec<2>(0.3 * std::cos(k * y), -0.2 * std::sin(k * x)),
                                    1 + 0.1 * std::cos(k * (x + y)));
    p.U.col(i) = Model::to_conserved(q, gas);
  }
}

std::vector<Real> rhs_of(SemiDiscreteOperator<2>& op) {
  auto y = op.initial_state();
  std::vector<Real> f(y.size());
  op.rhs_explicit(0.0, y.data(), f.data());
  return f;
}

Model::State sum_rhs(const std::vector<Real>& f, Index n) {
  Model::State s = Model::State::Zero();
  for (Index i = 0; i < n; ++i)
    for (int v = 0; v < 4; ++v) s[v] += f[i * 4 + v];
  return s;
}

Real rhs_scale(const std::vector<Real>& f, Index n) {
  Real s = 0;
  for (Index i = 0; i < 4 * n; ++i) s += std::abs(f[i]);
  return s;
}

// A 14^2 jittered (0.25) periodic cloud carrying the uniform state rho = 1, u, p = 1.
ParticleSet<2> uniform_flow_cloud(const Vec<2>& u, const IdealGas& gas) {
  auto p = testing::unit_cloud<2>(14, 0.25, true, 1.3);
  for (Index i = 0; i < p.size(); ++i)
    p.U.col(i) = Model::to_conserved(Model::primitive(1.0, u, 1.0), gas);
  return p;
}

}  // namespace

TEST_CASE("plain G_ij conserves mass, momentum and energy to round-off", "[operator]") {
  IdealGas gas;
  for (auto preset : {"mls-sph-ale", "fvpm", "sph-ale", "gizmo-mfv"}) {
    for (Real jitter : {0.0, 0.3}) {
      auto p = testing::unit_cloud<2>(20, jitter, true, 1.3);
      smooth_state(p, gas, true);
      SchemeSettings s = scheme_preset(preset);
      s.flux = FluxForm::g;
      s.transport = Transport::eulerian;
      SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, s, {gas});
      const auto f = rhs_of(op);
      const auto total = sum_rhs(f, p.size());
      INFO(preset << " jitter " << jitter << " total " << total.transpose());
      CHECK(total.cwiseAbs().maxCoeff() < 1e-13 * rhs_scale(f, p.size()));
    }
  }
}

TEST_CASE("G_ij - F_i is not exactly conservative; its imbalance shrinks with resolution",
          "[operator]") {
  IdealGas gas;
  std::vector<Real> imbalance;
  for (Index n : {16, 32, 64}) {
    auto p = testing::unit_cloud<2>(n, 0.3, true, 1.3);
    smooth_state(p, gas, true);
    SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{},
                               scheme_with(FluxForm::g_minus_fi), {gas});
    const auto f = rhs_of(op);
    // rate of change of the totals relative to the total of |d(VU)/dt|
    imbalance.push_back(sum_rhs(f, p.size()).norm() / rhs_scale(f, p.size()));
  }
  INFO("relative imbalance " << imbalance[0] << " " << imbalance[1] << " " << imbalance[2]);
  CHECK(imbalance[0] > 1e-10);  // measurably non-conservative on a jittered cloud
  CHECK(imbalance[1] < 0.5 * imbalance[0]);
  CHECK(imbalance[2] < 0.5 * imbalance[1]);
}

TEST_CASE("G_ij - F_i preserves a uniform flow on jittered clouds with walls", "[operator]") {
  IdealGas gas;
  for (auto recon : {Reconstruction::first_order, Reconstruction::linear}) {
    auto p = testing::unit_cloud<2>(16, 0.4, false, 1.3);
    const auto q = Model::primitive(1.3, Vec<2>(0.0, 0.0), 0.9);
    for (Index i = 0; i < p.size(); ++i) p.U.col(i) = Model::to_conserved(q, gas);
    std::array<BoundaryCondition<2>, 4> sides{};
    Box<2> box = testing::unit_box<2>(false);
    const auto b = make_box_boundary(box, 1.0 / 16, p.h[0], sides);
    SemiDiscreteOperator<2> op(p, box, b, scheme_with(FluxForm::g_minus_fi, recon), {gas});
    const auto f = rhs_of(op);
    Real worst = 0;
    for (Real v : f) worst = std::max(worst, std::abs(v));
    // scale: pressure flux through a particle's perimeter, p * dx
    CHECK(worst < 1e-12 * 0.9 / 16);
  }
}

TEST_CASE("boundary areas close the particle areas next to walls on lattices", "[operator]") {
  // With PN, sum_j A_ij = -sum_j V_j grad N_i(x_j), a nodal quadrature of -int grad N_i, and
  // B_i = sum_q w_q N_i(x_q) n_q approximates int grad N_i by the divergence theorem, so the sum
  // vanishes up to quadrature error. On a lattice that error is small; on jittered clouds the
  // nodal quadrature leaves an O(dx) defect everywhere, which is why the default flux form is
  // G_ij - F_i (exact for uniform states, test above) and plain G_ij is not free-stream
  // preserving there. Both facts are asserted.
  IdealGas gas;
  for (Real jitter : {0.0, 0.25}) {
    std::vector<Real> defect;
    for (Index n : {12, 24, 48}) {
      auto p = testing::unit_cloud<2>(n, jitter, false, 1.3);
      for (Index i = 0; i < p.size(); ++i)
        p.U.col(i) = Model::to_conserved(Model::primitive(1, Vec<2>::Zero(), 1), gas);
      Box<2> box = testing::unit_box<2>(false);
      const auto b = make_box_boundary(box, 1.0 / n, p.h[0], {});
      SchemeSettings s;
      SemiDiscreteOperator<2> op(p, box, b, s, {gas});
      const auto& g = op.geometry();
      std::vector<Vec<2>> total(p.size(), Vec<2>::Zero());
      for (Index i = 0; i < p.size(); ++i)
        for (Index k = g.neighbors().begin(i); k < g.neighbors().end(i); ++k) total[i] += g.area(k);
      Real without_b = 0;
      for (Index i = 0; i < p.size(); ++i) without_b = std::max(without_b, total[i].norm() * n);
      for (Index q = 0; q < b.size(); ++q)
        for (Index a = g.bq_begin(q); a < g.bq_end(q); ++a)
          total[g.bq_particle(a)] += b.weight[q] * g.bq_value(a) * b.normal[q];
      Real worst = 0;
      for (Index i = 0; i < p.size(); ++i) worst = std::max(worst, total[i].norm() * n);  // / dx
      INFO("jitter " << jitter << " n " << n << ": max |sum A| / dx " << without_b
                     << ", max |sum A + B| / dx " << worst);
      CHECK(worst < 0.5 * without_b);  // the boundary term closes most of the wall defect
      defect.push_back(worst);
    }
    if (jitter == 0.0)
      CHECK(defect[2] < 0.1);
    else
      CHECK(defect[2] > 0.1);  // nodal quadrature on jittered clouds: O(dx), does not vanish
  }
}

TEST_CASE("one and two threads give the same right-hand side bit for bit", "[operator]") {
  IdealGas gas;
  auto p = testing::unit_cloud<2>(24, 0.3, true, 1.3);
  smooth_state(p, gas, true);
  SchemeSettings s = scheme_with(FluxForm::g_minus_fi);
  s.limiter = Limiter::barth_jespersen;
  SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, s, {gas});
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto f1 = rhs_of(op);
  omp_set_num_threads(2);
  const auto f2 = rhs_of(op);
  omp_set_num_threads(saved);
  CHECK(f1 == f2);
}

TEST_CASE("an Eulerian inviscid run builds the geometry once and no linear solver", "[operator]") {
  IdealGas gas;
  auto p = testing::unit_cloud<2>(12, 0.2, true, 1.3);
  smooth_state(p, gas, true);
  SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{},
                             scheme_with(FluxForm::g_minus_fi), {gas});
  CHECK_FALSE(op.has_implicit());
  IntegratorSettings is = base_settings();
  is.method = IntegratorMethod::explicit_;
  is.order = 3;
  Integrator integ(op, 0.0, op.initial_state(), is);
  integ.advance_to(0.05);
  const auto st = integ.stats();
  CHECK(st.steps > 3);
  CHECK(st.jac_evals == 0);
  CHECK(st.linear_setups == 0);
  CHECK(op.geometry().neighbor_builds() == 1);
  CHECK(op.geometry().shape_builds() == 1);
  CHECK(op.counters().rhs_explicit >= st.steps);
}

TEST_CASE("Lagrangian particles carry a uniform flow: state unchanged, cloud translated",
          "[operator]") {
  IdealGas gas;
  const Vec<2> u(0.7, -0.4);
  const auto p = uniform_flow_cloud(u, gas);
  SchemeSettings s = scheme_with(FluxForm::g_minus_fi);
  s.transport = Transport::lagrangian;
  SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, s, {gas});
  IntegratorSettings is = base_settings();
  is.method = IntegratorMethod::explicit_;
  Integrator integ(op, 0.0, op.initial_state(), is);
  integ.advance_to(0.3);
  const auto q = op.particles_of(integ.state().data());
  Real du = 0, dx = 0, dv = 0;
  for (Index i = 0; i < p.size(); ++i) {
    const auto prim = Model::to_primitive(Model::State(q.U.col(i)), gas);
    du = std::max(du, (prim.segment<2>(1) - u).norm());
    const Vec<2> moved = testing::unit_box<2>(true).displacement(p.x.col(i), q.x.col(i));
    dx = std::max(dx, (moved - 0.3 * u).norm());
    dv = std::max(dv, std::abs(q.volume[i] - p.volume[i]) / p.volume[i]);
  }
  CHECK(du < 1e-12);
  CHECK(dx < 1e-12);
  CHECK(dv < 1e-12);
  CHECK(op.geometry().shape_builds() > 1);  // moving clouds recompute shape functions
}

TEST_CASE("volume relaxation moves volume between particles and keeps a uniform flow uniform",
          "[operator]") {
  // scheme.volume_relaxation enters only through the interface velocities w_ij, which Eq. 20
  // and the moving-interface flux share: a uniform state must stay uniform to round-off while
  // the volumes change.
  IdealGas gas;
  const Vec<2> u(0.7, -0.4);
  const auto p = uniform_flow_cloud(u, gas);
  for (AreaForm area : {AreaForm::antisymmetric, AreaForm::closed}) {
    SchemeSettings s = scheme_with(FluxForm::g_minus_fi);
    s.transport = Transport::ale;
    s.area = area;
    s.volume_relaxation = 0.2;
    SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, s, {gas});
    IntegratorSettings is = base_settings();
    is.method = IntegratorMethod::explicit_;
    Integrator integ(op, 0.0, op.initial_state(), is);
    integ.advance_to(0.1);
    const auto q = op.particles_of(integ.state().data());
    Real du = 0, dv = 0;
    for (Index i = 0; i < p.size(); ++i) {
      const auto prim = Model::to_primitive(Model::State(q.U.col(i)), gas);
      du = std::max(du, (prim.segment<2>(1) - u).norm() + std::abs(prim[0] - 1.0));
      dv = std::max(dv, std::abs(q.volume[i] - p.volume[i]) / p.volume[i]);
    }
    const Real dtotal = std::abs(q.volume.sum() - p.volume.sum()) / p.volume.sum();
    INFO(to_string(area) << ": max state change " << du << ", max volume change " << dv
                         << ", total volume change " << dtotal);
    CHECK(du < 1e-11);
    CHECK(dv > 1e-3);  // the relaxation did act
    // Eq. 20 sums to -sum_i w_i . sum_j A_ij: zero for closed areas only (w_i carries the
    // shifting velocity, which differs between particles on a jittered cloud).
    if (area == AreaForm::closed) CHECK(dtotal < 1e-12);
  }
}

TEST_CASE("far-field, inflow and outflow boundaries preserve a matching uniform stream",
          "[operator]") {
  IdealGas gas;
  const Vec<2> u(0.3, 0.1);
  const Real rho = 1.1, pres = 0.8;
  for (auto types : {std::array<BoundaryType, 4>{BoundaryType::far_field, BoundaryType::far_field,
                                                 BoundaryType::far_field, BoundaryType::far_field},
                     std::array<BoundaryType, 4>{BoundaryType::inflow, BoundaryType::outflow,
                                                 BoundaryType::inflow, BoundaryType::outflow}}) {
    auto p = testing::unit_cloud<2>(16, 0.3, false, 1.3);
    for (Index i = 0; i < p.size(); ++i)
      p.U.col(i) = Model::to_conserved(Model::primitive(rho, u, pres), gas);
    std::array<BoundaryCondition<2>, 4> sides{};
    for (int s = 0; s < 4; ++s) {
      sides[s].type = types[s];
      sides[s].density = rho;
      sides[s].velocity = u;
      sides[s].pressure = pres;
    }
    Box<2> box = testing::unit_box<2>(false);
    const auto b = make_box_boundary(box, 1.0 / 16, p.h[0], sides);
    SemiDiscreteOperator<2> op(p, box, b, scheme_with(FluxForm::g_minus_fi), {gas});
    const auto f = rhs_of(op);
    Real worst = 0;
    for (Real v : f) worst = std::max(worst, std::abs(v));
    INFO(to_string(types[0]) << " / " << to_string(types[1]) << ": max |rhs| " << worst);
    CHECK(worst < 1e-12);
    // a different far-field state drives the boundary particles: the test can fail
    if (types[0] == BoundaryType::far_field) {
      for (auto& c : sides) c.pressure = 1.2;
      const auto b2 = make_box_boundary(box, 1.0 / 16, p.h[0], sides);
      SemiDiscreteOperator<2> op2(p, box, b2, scheme_with(FluxForm::g_minus_fi), {gas});
      const auto f2 = rhs_of(op2);
      Real w2 = 0;
      for (Real v : f2) w2 = std::max(w2, std::abs(v));
      CHECK(w2 > 1e-4);
    }
  }
}

TEST_CASE("low_mach = thornber_pairs: the pair fluxes of thornber, the wall fluxes of none",
          "[operator][low_mach]") {
  // A 12 x 12 cloud in a box of slip and no-slip walls with a smooth low-Mach state: the three
  // settings give three right-hand sides; thornber_pairs must equal thornber away from the
  // walls' quadrature supports and differ from it next to the walls (the wall flux of none).
  const Index n = 12;
  LatticeSpec<2> spec;
  spec.n = {n, n};
  spec.h_over_dx = 1.3;
  auto p = make_lattice(spec);
  IdealGas gas;
  for (Index i = 0; i < p.size(); ++i) {
    const Real x = p.x(0, i), y = p.x(1, i);
    p.U.col(i) = Model::to_conserved(
        Model::primitive(1.0, Vec<2>(std::sin(M_PI * x) * 0.3, 0.2 * std::cos(M_PI * y)),
                         100.0 / gas.gamma),
        gas);
  }
  std::array<BoundaryCondition<2>, 4> sides{};
  sides[0].type = sides[1].type = BoundaryType::no_slip_wall;
  sides[2].type = sides[3].type = BoundaryType::slip_wall;
  const auto b = make_box_boundary(spec.box, 1.0 / n, p.h[0], sides);
  auto rhs = [&](LowMachFix fix) {
    SchemeSettings s;
    s.low_mach = fix;
    SemiDiscreteOperator<2> op(p, spec.box, b, s, FlowPhysics<2>{});
    const auto y = op.initial_state();
    std::vector<Real> f(y.size());
    op.rhs_explicit(0, y.data(), f.data());
    std::vector<char> near(static_cast<std::size_t>(p.size()), 0);
    const auto& g = op.geometry();
    for (Index q = 0; q < b.size(); ++q)
      for (Index a = g.bq_begin(q); a < g.bq_end(q); ++a) near[g.bq_particle(a)] = 1;
    return std::make_pair(f, near);
  };
  const auto [fp, near] = rhs(LowMachFix::thornber_pairs);
  const auto ft = rhs(LowMachFix::thornber).first, fn = rhs(LowMachFix::none).first;
  Real away = 0, at_walls = 0, pairs_differ = 0;
  for (Index i = 0; i < p.size(); ++i)
    for (int v = 0; v < 4; ++v) {
      const std::size_t k = static_cast<std::size_t>(i * 4 + v);
      if (near[i])
        at_walls = std::max(at_walls, std::abs(fp[k] - ft[k]));
      else
        away = std::max(away, std::abs(fp[k] - ft[k]));
      pairs_differ = std::max(pairs_differ, std::abs(fp[k] - fn[k]));
    }
  INFO("max |thornber_pairs - thornber| away from walls " << away << ", at walls " << at_walls
                                                          << "; vs none " << pairs_differ);
  CHECK(away == 0);
  CHECK(at_walls > 1e-3);
  CHECK(pairs_differ > 1e-3);
}
