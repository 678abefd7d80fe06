// scheme.area = consistent (semidiscrete/area_correction.hpp): the corrected areas are exactly
// antisymmetric, make the first moment sum_j A_ij (x_j - x_i)^T = 2 V_i I exact on rows without
// a boundary term, leave lattices untouched, and make the G_ij - F_i divergence of a linear flux
// exact on jittered clouds.
#include <catch2/catch.hpp>
#include <cmath>

#include "semidiscrete/geometry.hpp"
#include "semidiscrete/operator.hpp"
#include "support/clouds.hpp"

using namespace mlsale;
using Model = Euler<2>;

namespace {

SchemeSettings with_area(AreaForm a) {
  SchemeSettings s;
  s.area = a;
  return s;
}

// max over rows of |2 V_i I - sum_j A_ij r_ij^T| / V_i (rows with flagged = false skipped).
Real first_moment_defect(const Geometry<2>& g, const ParticleSet<2>& p,
                         const std::vector<char>& skip) {
  const auto& nl = g.neighbors();
  Real worst = 0;
  for (Index i = 0; i < p.size(); ++i) {
    if (skip[i]) continue;
    Eigen::Matrix2d M = Eigen::Matrix2d::Zero();
    for (Index k = nl.begin(i); k < nl.end(i); ++k)
      M += g.area(k) * g.box().displacement(p.x.col(i), p.x.col(nl.neighbor(k))).transpose();
    worst =
        std::max(worst, (2 * p.volume[i] * Eigen::Matrix2d::Identity() - M).norm() / p.volume[i]);
  }
  return worst;
}

Real antisymmetry_defect(const Geometry<2>& g) {
  const auto& nl = g.neighbors();
  Real worst = 0;
  for (Index k = 0; k < nl.pairs(); ++k)
    worst = std::max(worst, (g.area(k) + g.area(nl.reverse(k))).cwiseAbs().maxCoeff());
  return worst;
}

// A 20^2 cloud jittered by 0.25 in the unit box with walls on every side.
struct WalledCloud {
  ParticleSet<2> p;
  Box<2> box;
  Boundary<2> b;
  Geometry<2> geometry(AreaForm a) const {
    Geometry<2> g(box, b, with_area(a));
    g.update(p.x, p.volume, p.h);
    return g;
  }
};
WalledCloud walled_cloud() {
  WalledCloud w;
  w.p = testing::unit_cloud<2>(20, 0.25, false, 1.3);
  w.box = testing::unit_box<2>(false);
  std::array<BoundaryCondition<2>, 4> sides{};
  w.b = make_box_boundary(w.box, 1.0 / 20, w.p.h[0], sides);
  return w;
}

// An n^2 lattice in the same box.
WalledCloud lattice_box(Index n) {
  WalledCloud l;
  l.p = testing::unit_cloud<2>(n, 0.0, false, 1.3);
  l.box = testing::unit_box<2>(false);
  l.b = make_box_boundary(l.box, 1.0 / n, l.p.h[0], std::array<BoundaryCondition<2>, 4>{});
  return l;
}

// One cloud of a sweep over walled clouds.
struct CloudCase {
  const char* name;
  const ParticleSet<2>* p;
  Box<2> box;
  const Boundary<2>* b;
  bool lattice;
};

// A channel strip n across (no-slip walls) jittered by 0.25.
testing::ChannelStrip jittered_channel(Index n) {
  auto c = testing::channel_strip(n);
  c.spec.jitter = 0.25;
  c.spec.seed = 5;
  c.particles = make_lattice(c.spec);
  return c;
}

// The sweep of the moment tests: two lattices (channel, box) and two jittered clouds.
std::vector<CloudCase> four_clouds(const testing::ChannelStrip& channel, const WalledCloud& lattice,
                                   const testing::ChannelStrip& jchannel, const WalledCloud& w) {
  return {CloudCase{"channel 6 x 40", &channel.particles, channel.spec.box, &channel.walls, true},
          CloudCase{"box 16^2", &lattice.p, lattice.box, &lattice.b, true},
          CloudCase{"channel 6 x 20, jitter 0.25", &jchannel.particles, jchannel.spec.box,
                    &jchannel.walls, false},
          CloudCase{"box 20^2, jitter 0.25", &w.p, w.box, &w.b, false}};
}

// Rows in the support of a boundary quadrature point.
std::vector<char> wall_rows(const Geometry<2>& g, const Boundary<2>& b, Index n) {
  std::vector<char> wall(static_cast<std::size_t>(n), 0);
  for (Index q = 0; q < b.size(); ++q)
    for (Index a = g.bq_begin(q); a < g.bq_end(q); ++a) wall[g.bq_particle(a)] = 1;
  return wall;
}

// max over the rows flagged in `rows` of |2 V_i I - sum_j A_ij r_ij^T - 2 B_i| / V_i, with the
// boundary first moment B_i = sum_q w_q N_i(x_q) n_q (x_q - x_i)^T, from area (the geometry's
// areas, or another geometry's on the same cloud).
template <class AreaOf>
Real wall_first_moment_defect(const Geometry<2>& g, const ParticleSet<2>& p, const Boundary<2>& b,
                              const std::vector<char>& rows, const AreaOf& area) {
  std::vector<Eigen::Matrix2d> bm(static_cast<std::size_t>(p.size()), Eigen::Matrix2d::Zero());
  for (Index q = 0; q < b.size(); ++q)
    for (Index a = g.bq_begin(q); a < g.bq_end(q); ++a) {
      const Index i = g.bq_particle(a);
      bm[i] += b.weight[q] * g.bq_value(a) * b.normal[q] * (b.point[q] - p.x.col(i)).transpose();
    }
  Real worst = 0;
  const auto& nl = g.neighbors();
  for (Index i = 0; i < p.size(); ++i) {
    if (!rows[i]) continue;
    Eigen::Matrix2d M = 2 * bm[i];
    for (Index k = nl.begin(i); k < nl.end(i); ++k)
      M += area(k) * (p.x.col(nl.neighbor(k)) - p.x.col(i)).transpose();
    worst =
        std::max(worst, (2 * p.volume[i] * Eigen::Matrix2d::Identity() - M).norm() / p.volume[i]);
  }
  return worst;
}

// max over the flagged rows of |sum_j A_ij + sum_q w_q N_i(x_q) n_q| / V_i^(1/2).
Real zeroth_moment_defect(const Geometry<2>& g, const ParticleSet<2>& p, const Boundary<2>& b,
                          const std::vector<char>& rows) {
  std::vector<Vec<2>> s(static_cast<std::size_t>(p.size()), Vec<2>::Zero());
  const auto& nl = g.neighbors();
  for (Index i = 0; i < p.size(); ++i)
    for (Index k = nl.begin(i); k < nl.end(i); ++k) s[i] += g.area(k);
  for (Index q = 0; q < b.size(); ++q)
    for (Index a = g.bq_begin(q); a < g.bq_end(q); ++a)
      s[g.bq_particle(a)] += b.weight[q] * g.bq_value(a) * b.normal[q];
  Real worst = 0;
  for (Index i = 0; i < p.size(); ++i)
    if (rows[i]) worst = std::max(worst, s[i].norm() / std::sqrt(p.volume[i]));
  return worst;
}

}  // namespace

TEST_CASE("consistent areas: exact first moment, exact antisymmetry, small change", "[area]") {
  for (Index n : {16, 32}) {
    auto p = testing::unit_cloud<2>(n, 0.25, true, 1.3);
    const std::vector<char> none(static_cast<std::size_t>(p.size()), 0);
    Geometry<2> plain(testing::unit_box<2>(true), Boundary<2>{},
                      with_area(AreaForm::antisymmetric));
    Geometry<2> fixed(testing::unit_box<2>(true), Boundary<2>{}, with_area(AreaForm::consistent));
    plain.update(p.x, p.volume, p.h);
    fixed.update(p.x, p.volume, p.h);
    const Real before = first_moment_defect(plain, p, none);
    const Real after = first_moment_defect(fixed, p, none);
    INFO("n " << n << " defect " << before << " -> " << after << ", CG "
              << fixed.area_correction().iterations << ", change "
              << fixed.area_correction().max_relative_change);
    CHECK(before > 0.2);  // the O(1) nodal-quadrature defect of Eq. 81 on jittered clouds
    CHECK(after < 1e-10);
    CHECK(fixed.area_correction().defect_after < 1e-10);
    CHECK(antisymmetry_defect(fixed) == 0.0);  // bit-exact: conservation of plain G_ij holds
    CHECK(fixed.area_correction().max_relative_change < 0.15);
    CHECK(fixed.area_correction().iterations < 100);  // well conditioned: no growth with n
  }
}

TEST_CASE("consistent areas leave a lattice unchanged", "[area]") {
  auto p = testing::unit_cloud<2>(16, 0.0, true, 1.3);
  Geometry<2> plain(testing::unit_box<2>(true), Boundary<2>{}, with_area(AreaForm::antisymmetric));
  Geometry<2> fixed(testing::unit_box<2>(true), Boundary<2>{}, with_area(AreaForm::consistent));
  plain.update(p.x, p.volume, p.h);
  fixed.update(p.x, p.volume, p.h);
  Real diff = 0;
  for (Index k = 0; k < plain.neighbors().pairs(); ++k)
    diff = std::max(diff, (plain.area(k) - fixed.area(k)).cwiseAbs().maxCoeff());
  CHECK(diff == 0.0);
  CHECK(fixed.area_correction().iterations == 0);
}

TEST_CASE("consistent areas next to walls: interior rows exact, wall rows free", "[area]") {
  const WalledCloud w = walled_cloud();
  const auto& p = w.p;
  const Boundary<2>& b = w.b;
  const Geometry<2> fixed = w.geometry(AreaForm::consistent);
  const std::vector<char> wall_row = wall_rows(fixed, b, p.size());
  long interior = 0;
  for (char c : wall_row) interior += c ? 0 : 1;
  REQUIRE(interior > 50);
  CHECK(first_moment_defect(fixed, p, wall_row) < 1e-10);
  CHECK(antisymmetry_defect(fixed) == 0.0);

  // consistent_walls: the wall rows too, with their boundary first moment
  // 2 sum_q w_q N_i(x_q) n_q (x_q - x_i)^T on the left-hand side.
  const Geometry<2> walls = w.geometry(AreaForm::consistent_walls);
  const Real worst =
      wall_first_moment_defect(walls, p, b, wall_row, [&](Index k) { return walls.area(k); });
  const Real worst_plain =
      wall_first_moment_defect(walls, p, b, wall_row, [&](Index k) { return fixed.area(k); });
  INFO("wall rows: defect " << worst_plain << " (consistent) -> " << worst << " (walls)");
  CHECK(worst_plain > 0.1);
  CHECK(worst < 1e-10);
  CHECK(first_moment_defect(walls, p, wall_row) < 1e-10);
  CHECK(antisymmetry_defect(walls) == 0.0);
}

TEST_CASE("consistent areas: G_ij - F_i is exact for a linear flux on a jittered cloud", "[area]") {
  // Density linear in x, zero velocity, uniform pressure: the only flux is the pressure flux
  // (0, p n, 0), uniform, and the mass flux is zero; so use a pressure linear in x, p = 1 + 0.3 x
  // (the momentum flux p I is then linear), first-order states and the central flux, for which
  // G_ij is the exact midpoint flux and sum_j (G_ij - F_i) . A_ij = V_i div F needs exactly the
  // first moment.
  IdealGas gas;
  auto p = testing::unit_cloud<2>(24, 0.25, true, 1.3);
  // Periodic box, so a linear field cannot be periodic: evaluate on the interior rows whose
  // support does not wrap (x in [0.25, 0.75]).
  for (Index i = 0; i < p.size(); ++i)
    p.U.col(i) =
        Model::to_conserved(Model::primitive(1.0, Vec<2>::Zero(), 1 + 0.3 * p.x(0, i)), gas);
  for (AreaForm a : {AreaForm::antisymmetric, AreaForm::consistent}) {
    SchemeSettings s = with_area(a);
    s.riemann = RiemannSolver::central;
    s.reconstruction = Reconstruction::first_order;
    s.low_mach = LowMachFix::none;
    SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, s, {gas});
    auto y = op.initial_state();
    std::vector<Real> f(y.size());
    op.rhs_explicit(0.0, y.data(), f.data());
    Real worst = 0;
    for (Index i = 0; i < p.size(); ++i) {
      if (p.x(0, i) < 0.25 || p.x(0, i) > 0.75) continue;
      // d(V rho u)/dt = -V dp/dx = -0.3 V
      worst = std::max(worst, std::abs(f[i * 4 + 1] + 0.3 * p.volume[i]) / (0.3 * p.volume[i]));
    }
    INFO(to_string(a) << ": worst relative error of -V dp/dx " << worst);
    if (a == AreaForm::consistent)
      CHECK(worst < 1e-9);
    else
      CHECK(worst > 0.05);  // the defect the correction removes
  }
}

TEST_CASE("closed areas: every row's zeroth moment closes with its boundary term", "[area]") {
  // Checked here from the geometry's own areas and boundary weights, not from the closure's
  // statistics: sum_j A_ij + sum_q w_q N_i(x_q) n_q, relative to V_i^(1/2).
  auto zeroth = [](const Geometry<2>& g, const ParticleSet<2>& p, const Boundary<2>& b) {
    return zeroth_moment_defect(g, p, b, std::vector<char>(static_cast<std::size_t>(p.size()), 1));
  };
  for (bool periodic : {true, false}) {
    auto p = testing::unit_cloud<2>(20, 0.25, periodic, 1.3);
    const Box<2> box = testing::unit_box<2>(periodic);
    Boundary<2> b;
    if (!periodic) {
      std::array<BoundaryCondition<2>, 4> sides{};
      b = make_box_boundary(box, 1.0 / 20, p.h[0], sides);
    }
    Geometry<2> plain(box, b, with_area(AreaForm::antisymmetric));
    Geometry<2> closed(box, b, with_area(AreaForm::closed));
    plain.update(p.x, p.volume, p.h);
    closed.update(p.x, p.volume, p.h);
    const Real before = zeroth(plain, p, b), after = zeroth(closed, p, b);
    INFO((periodic ? "periodic" : "walls") << ": defect " << before << " -> " << after << ", CG "
                                           << closed.area_correction().iterations << ", change "
                                           << closed.area_correction().max_relative_change);
    CHECK(before > 0.05);
    CHECK(after < 1e-10);
    CHECK(antisymmetry_defect(closed) == 0.0);
    CHECK(closed.area_correction().max_relative_change < 0.15);
  }
}

TEST_CASE("closed areas: G_ij - F_i conserves to round-off on a jittered cloud", "[area]") {
  // sum_j F_i . A_ij vanishes on every row, so the totals of the G_ij - F_i right-hand side are
  // zero, where Eq. 81 leaves the zeroth-moment defect times the fluxes.
  auto p = testing::unit_cloud<2>(16, 0.3, true, 1.3);
  const IdealGas gas(1.4);
  for (Index i = 0; i < p.size(); ++i) {
    const Vec<2> x = p.x.col(i);
    p.U.col(i) = Model::to_conserved(
        Model::primitive(1 + 0.2 * std::sin(2 * M_PI * x[0]),
                         Vec<2>(0.3 * std::cos(2 * M_PI * x[1]), 0.1), 1 + 0.1 * x[0] * x[1]),
        gas);
  }
  auto totals = [&](AreaForm a) {
    FlowPhysics<2> phys;
    phys.gas = gas;
    SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, with_area(a), phys);
    const auto y = op.initial_state();
    std::vector<Real> f(y.size());
    op.rhs_explicit(0, y.data(), f.data());
    return op.totals(f.data()).cwiseAbs().maxCoeff();
  };
  const Real eq81 = totals(AreaForm::antisymmetric), closed = totals(AreaForm::closed);
  INFO("max |sum_i d(V_i U_i)/dt|: Eq. 81 " << eq81 << ", closed " << closed);
  CHECK(eq81 > 1e-6);
  CHECK(closed < 1e-12);
}

TEST_CASE("closed areas on a cloud torn into two parts close each part", "[area]") {
  // A strip with walls at x = 0 and 1, periodic in y, whose cloud has a gap wider than the
  // support at 0.4 < x < 0.6: the pair graph
  // has two components, and each one's areas plus boundary terms sum to -(the missing face),
  // not to zero, so the Laplacian must be solved on each component with its own mean removed
  // (the ALE Sod tube's rarefaction tore its cloud this way, and CG diverged before).
  auto full = testing::unit_cloud<2>(20, 0.25, false, 1.3);
  std::vector<Index> keep;
  for (Index i = 0; i < full.size(); ++i)
    if (full.x(0, i) < 0.4 || full.x(0, i) > 0.6) keep.push_back(i);
  ParticleSet<2> p(static_cast<Index>(keep.size()));
  for (std::size_t a = 0; a < keep.size(); ++a) {
    p.x.col(a) = full.x.col(keep[a]);
    p.volume[a] = full.volume[keep[a]];
    p.h[a] = full.h[keep[a]];
  }
  Box<2> box = testing::unit_box<2>(false);
  box.periodic = {false, true};
  std::array<BoundaryCondition<2>, 4> sides{};
  const auto b = make_box_boundary(box, 1.0 / 20, p.h[0], sides);
  REQUIRE(b.size() > 0);
  Geometry<2> closed(box, b, with_area(AreaForm::closed));
  closed.update(p.x, p.volume, p.h);
  const auto& st = closed.area_correction();
  INFO("components " << st.components << ", defect " << st.defect_before << " -> "
                     << st.defect_after << ", CG " << st.iterations);
  // Each part lacks the face across the gap, so its net defect (about one unit of normal per
  // unit length) cannot be closed; it is spread evenly over the part's rows: 1 / (8 x 20 rows),
  // 0.125 in units of V^(1/2). The solve must converge to that, not diverge.
  CHECK(st.components == 2);
  CHECK(st.defect_after < 0.15);
  CHECK(st.defect_after < st.defect_before / 10);
  CHECK(antisymmetry_defect(closed) == 0.0);
}

TEST_CASE("consistent_walls_closed: every first moment exact and the wall rows closed", "[area]") {
  const WalledCloud w = walled_cloud();
  const auto& p = w.p;
  const Boundary<2>& b = w.b;
  const Geometry<2> walls = w.geometry(AreaForm::consistent_walls);
  const Geometry<2> closed = w.geometry(AreaForm::consistent_walls_closed);
  const std::vector<char> wall_row = wall_rows(closed, b, p.size());
  const Real zeroth_walls = zeroth_moment_defect(walls, p, b, wall_row);
  const Real zeroth_closed = zeroth_moment_defect(closed, p, b, wall_row);
  const Real first_closed =
      wall_first_moment_defect(closed, p, b, wall_row, [&](Index k) { return closed.area(k); });
  INFO("wall rows: zeroth-moment defect "
       << zeroth_walls << " (consistent_walls) -> " << zeroth_closed << "; first moment "
       << first_closed << "; CG " << closed.area_correction().iterations << ", change "
       << closed.area_correction().max_relative_change);
  CHECK(zeroth_walls > 1e-3);
  CHECK(zeroth_closed < 1e-10);
  CHECK(first_closed < 1e-10);
  CHECK(first_moment_defect(closed, p, wall_row) < 1e-10);  // interior rows
  CHECK(antisymmetry_defect(closed) == 0.0);
}

TEST_CASE("consistent_closed: both moments exact on every row, walled and periodic", "[area]") {
  // Closure and first moment on every row together need the discrete divergence theorem for
  // linear and quadratic functions (area_correction.hpp). The lattices have it to round-off (cell
  // volumes at the cell centres, two-point Gauss quadrature on straight walls, symmetric wall
  // rows), so the targets stay 2 V_i I. Jittered clouds miss it by a little, and the targets
  // shift by D_i (measured 6.2e-3 and 8.0e-3 below) so that CG converges on the singular system.
  // The channel is periodic in x: its wrapping pairs carry that column.
  auto channel = testing::channel_strip(40);
  auto jchannel = jittered_channel(20);
  const WalledCloud w = walled_cloud();
  const WalledCloud lattice = lattice_box(16);
  for (const CloudCase& c : four_clouds(channel, lattice, jchannel, w)) {
    const ParticleSet<2>& p = *c.p;
    Geometry<2> g(c.box, *c.b, with_area(AreaForm::consistent_closed));
    g.update(p.x, p.volume, p.h);
    const std::vector<char> all(static_cast<std::size_t>(p.size()), 1);
    const Real zeroth = zeroth_moment_defect(g, p, *c.b, all);
    const auto& st = g.area_correction();
    INFO(c.name << ": zeroth " << zeroth << ", first " << st.defect_after << ", target shift "
                << st.compatibility << ", CG " << st.iterations << ", change "
                << st.max_relative_change << ", reversed " << st.reversed_before << " -> "
                << st.reversed_after);
    CHECK(zeroth < 1e-9);
    CHECK(st.defect_after < 1e-9);  // against the shifted targets
    CHECK(antisymmetry_defect(g) == 0.0);
    if (c.lattice) {
      CHECK(st.compatibility < 1e-12);
      // the plain targets, by the test's own sum (box displacements: the channel wraps)
      const auto& nl = g.neighbors();
      Real first = 0;
      std::vector<Eigen::Matrix2d> bm(static_cast<std::size_t>(p.size()), Eigen::Matrix2d::Zero());
      for (Index q = 0; q < c.b->size(); ++q)
        for (Index a = g.bq_begin(q); a < g.bq_end(q); ++a)
          bm[g.bq_particle(a)] +=
              c.b->weight[q] * g.bq_value(a) * c.b->normal[q] *
              c.box.displacement(p.x.col(g.bq_particle(a)), c.b->point[q]).transpose();
      for (Index i = 0; i < p.size(); ++i) {
        Eigen::Matrix2d M = 2 * bm[i];
        for (Index k = nl.begin(i); k < nl.end(i); ++k)
          M += g.area(k) * c.box.displacement(p.x.col(i), p.x.col(nl.neighbor(k))).transpose();
        first = std::max(first,
                         (2 * p.volume[i] * Eigen::Matrix2d::Identity() - M).norm() / p.volume[i]);
      }
      INFO("first moment against 2 V_i I: " << first);
      CHECK(first < 1e-9);
    } else {
      CHECK(st.compatibility > 1e-4);  // the jittered volumes miss the theorem
      CHECK(st.compatibility < 2e-2);
    }
  }
}

namespace {

// A closed box with no-slip adiabatic walls (the cavity's, with its lid moving at u = 1 when
// `lid`) and a smooth state that moves through every row.
struct ClosedBox {
  ParticleSet<2> p;
  Box<2> box = testing::unit_box<2>(false);
  Boundary<2> b;
  FlowPhysics<2> phys;
};
ClosedBox closed_box(Index n, Real jitter, bool lid) {
  ClosedBox c;
  c.p = testing::unit_cloud<2>(n, jitter, false, 1.3);
  std::array<BoundaryCondition<2>, 4> sides{};
  for (auto& s : sides) s.type = BoundaryType::no_slip_wall;
  if (lid) sides[3].velocity = Vec<2>(1, 0);
  c.b = make_box_boundary(c.box, 1.0 / n, c.p.h[0], sides);
  c.phys.mu = 1e-2;
  for (Index i = 0; i < c.p.size(); ++i) {
    const Vec<2> x = c.p.x.col(i);
    c.p.U.col(i) = Model::to_conserved(
        Model::primitive(1 + 0.2 * std::sin(2 * M_PI * x[0]) * x[1],
                         Vec<2>(0.3 * std::cos(M_PI * x[1]) + 0.1, 0.2 * std::sin(M_PI * x[0])),
                         1 + 0.1 * x[0] * x[1]),
        c.phys.gas);
  }
  return c;
}

struct Rates {
  Model::State total;        // sum_i d(V_i U_i)/dt
  Model::State scale;        // sum_i |d(V_i U_i)/dt|
  Real leak = 0;             // sum_i (rho u)_i . c_i, c_i = sum_j A_ij + B_i
  Real wall_rows_share = 0;  // the part of `leak` from rows in a boundary point's support
};
Rates closed_box_rates(const ClosedBox& c, const SchemeSettings& s) {
  SemiDiscreteOperator<2> op(c.p, c.box, c.b, s, c.phys);
  const auto y = op.initial_state();
  std::vector<Real> f(y.size());
  op.rhs_explicit(0, y.data(), f.data());
  Rates r;
  r.total = op.totals(f.data());
  r.scale.setZero();
  for (Index i = 0; i < c.p.size(); ++i)
    for (int v = 0; v < Model::nvar; ++v)
      r.scale[v] += std::abs(f[static_cast<std::size_t>(i * Model::nvar + v)]);
  const Geometry<2>& g = op.geometry();
  std::vector<Vec<2>> cs(static_cast<std::size_t>(c.p.size()), Vec<2>::Zero());
  const auto& nl = g.neighbors();
  for (Index i = 0; i < c.p.size(); ++i)
    for (Index k = nl.begin(i); k < nl.end(i); ++k) cs[i] += g.area(k);
  for (Index q = 0; q < c.b.size(); ++q)
    for (Index a = g.bq_begin(q); a < g.bq_end(q); ++a)
      cs[g.bq_particle(a)] += c.b.weight[q] * g.bq_value(a) * c.b.normal[q];
  const std::vector<char> wall = wall_rows(g, c.b, c.p.size());
  for (Index i = 0; i < c.p.size(); ++i) {
    const Real l = Vec<2>(c.p.U.block<2, 1>(1, i)).dot(cs[i]);
    r.leak += l;
    if (wall[i]) r.wall_rows_share += l;
  }
  return r;
}

}  // namespace

TEST_CASE("the default areas conserve mass and energy in a closed box (issue 25)", "[area]") {
  // With G_ij - F_i (Eq. 15) the totals of the right-hand side are the wall fluxes minus
  // sum_i F_i . c_i. The wall fluxes carry no mass (mirror states), nor energy at fixed adiabatic
  // walls; the consistent areas leave c_i != 0 and the mass rate is exactly that leak.
  // consistent_conservative (the mls-sph-ale default on fixed clouds) closes every row.
  for (const Real jitter : {0.0, 0.25})
    for (const bool lid : {false, true}) {
      const ClosedBox c = closed_box(jitter > 0 ? 20 : 16, jitter, lid);
      const SchemeSettings dflt = scheme_preset("mls-sph-ale");
      REQUIRE(dflt.area == AreaForm::consistent_conservative);
      SchemeSettings old = dflt;
      old.area = AreaForm::consistent;
      const Rates r = closed_box_rates(c, dflt), o = closed_box_rates(c, old);
      const int e = Model::nvar - 1;
      INFO("jitter " << jitter << (lid ? ", lid" : ", fixed walls") << ": mass rate / sum |rate| "
                     << r.total[0] / r.scale[0] << " (consistent " << o.total[0] / o.scale[0]
                     << ", of which sum F_i . c_i " << o.leak / o.scale[0] << ", wall rows "
                     << o.wall_rows_share / o.scale[0] << "); energy " << r.total[e] / r.scale[e]
                     << " (consistent " << o.total[e] / o.scale[e] << ")");
      CHECK(std::abs(r.total[0]) <= 1e-13 * r.scale[0]);
      CHECK(std::abs(o.total[0]) > 1e-6 * o.scale[0]);  // the leak the default had
      // ... and it is the zeroth-moment defects' leak, to round-off
      CHECK(std::abs(o.total[0] - o.leak) <= 1e-13 * o.scale[0]);
      if (!lid) {  // no wall work: the energy total is round-off too
        CHECK(std::abs(r.total[e]) <= 1e-13 * r.scale[e]);
      }
    }
}

TEST_CASE("consistent_conservative: every row closed, interior first moments kept", "[area]") {
  // The second pass changes only the pairs among the rows the consistent areas leave open and
  // their neighbours (on these small clouds every row; on larger lattices a band along the
  // walls, in the channel strip one per wall, each of which must carry a zero net defect).
  auto channel = testing::channel_strip(40);
  const WalledCloud w = walled_cloud();
  const WalledCloud lattice = lattice_box(16);
  for (const CloudCase& c :
       {CloudCase{"channel 6 x 40", &channel.particles, channel.spec.box, &channel.walls, true},
        CloudCase{"box 16^2", &lattice.p, lattice.box, &lattice.b, true},
        CloudCase{"box 20^2, jitter 0.25", &w.p, w.box, &w.b, false}}) {
    const ParticleSet<2>& p = *c.p;
    Geometry<2> g0(c.box, *c.b, with_area(AreaForm::consistent));
    g0.update(p.x, p.volume, p.h);
    Geometry<2> g(c.box, *c.b, with_area(AreaForm::consistent_conservative));
    g.update(p.x, p.volume, p.h);
    const std::vector<char> all(static_cast<std::size_t>(p.size()), 1);
    const std::vector<char> wall = wall_rows(g, *c.b, p.size());
    const auto& st = g.area_correction();
    const auto& nl = g.neighbors();
    long rows_changed = 0;
    for (Index i = 0; i < p.size(); ++i) {
      bool same = true;
      for (Index k = nl.begin(i); k < nl.end(i); ++k) same = same && g.area(k) == g0.area(k);
      rows_changed += !same;
    }
    const Real zeroth0 = zeroth_moment_defect(g0, p, *c.b, all);
    const Real zeroth = zeroth_moment_defect(g, p, *c.b, all);
    INFO(c.name << ": zeroth-moment defect " << zeroth0 << " (consistent) -> " << zeroth
                << "; closed rows " << st.closed_rows << " of " << p.size() << " in "
                << st.components << " parts, rows changed " << rows_changed << "; CG "
                << st.iterations << ", change " << st.max_relative_change << " (consistent "
                << g0.area_correction().max_relative_change << "), reversed " << st.reversed_before
                << " -> " << st.reversed_after << "; closure after " << st.closure_after);
    CHECK(zeroth0 > 1e-4);
    CHECK(zeroth < 1e-10);
    CHECK(st.closure_after < 1e-10);
    CHECK(first_moment_defect(g, p, wall) < 1e-10);  // the rows without a boundary term
    CHECK(antisymmetry_defect(g) == 0.0);
    CHECK(rows_changed <= st.closed_rows);
  }
}

TEST_CASE("consistent_walls_conservative: the wall band closes and has exact first moments",
          "[area]") {
  // The diffusive areas of scheme.viscous_area = consistent_walls_conservative
  // (WallSpreadCorrection): with the spreading weights beta_iq of the viscous wall flux, every row
  // closes, sum_j A_ij + sum_q w_q beta_iq n_q = 0, every row in a no-slip point's support has
  // the first moment 2 V_i I with its wall term, and sum_i beta_iq = 1 at every point, so the
  // diffusive sum is exact for linear fluxes and adds exactly the wall fluxes. The pairs with a
  // row off the band keep consistent_conservative's areas bit for bit. On the lattices (the
  // discrete divergence theorem exact) the first moments are exact; on jittered clouds only the
  // part of the targets in the band system's null space is left (the least-squares moments).
  std::array<BoundaryCondition<2>, 4> no_slip{};
  for (auto& b : no_slip) b.type = BoundaryType::no_slip_wall;
  auto channel = testing::channel_strip(40);  // its walls are no-slip
  auto jchannel = jittered_channel(20);
  WalledCloud w = walled_cloud();
  w.b = make_box_boundary(w.box, 1.0 / 20, w.p.h[0], no_slip);
  WalledCloud lattice = lattice_box(16);
  lattice.b = make_box_boundary(lattice.box, 1.0 / 16, lattice.p.h[0], no_slip);
  SchemeSettings s = scheme_preset("mls-sph-ale");
  s.viscous_area = AreaForm::consistent_walls_conservative;
  for (const CloudCase& c : four_clouds(channel, lattice, jchannel, w)) {
    const ParticleSet<2>& p = *c.p;
    const Boundary<2>& b = *c.b;
    Geometry<2> g(c.box, b, s);
    g.update(p.x, p.volume, p.h);
    REQUIRE(g.separate_viscous_area());
    const auto& nl = g.neighbors();
    const Index n = p.size();
    std::vector<Vec<2>> zeroth(static_cast<std::size_t>(n), Vec<2>::Zero());
    std::vector<Eigen::Matrix2d> first(static_cast<std::size_t>(n), Eigen::Matrix2d::Zero());
    Real unity = 0, spread_change = 0;
    for (Index q = 0; q < b.size(); ++q) {
      Real sum = 0;
      for (Index a = g.bq_begin(q); a < g.bq_end(q); ++a) {
        const Index i = g.bq_particle(a);
        const Vec<2> wn = b.weight[q] * g.bq_viscous_spread(a) * b.normal[q];
        zeroth[i] += wn;
        first[i] += 2 * wn * c.box.displacement(p.x.col(i), b.point[q]).transpose();
        sum += g.bq_viscous_spread(a);
        spread_change = std::max(spread_change, std::abs(g.bq_viscous_spread(a) - g.bq_value(a)));
      }
      unity = std::max(unity, std::abs(sum - 1));
    }
    const std::vector<char> wall = wall_rows(g, b, n);
    std::vector<char> band = wall;
    for (Index i = 0; i < n; ++i)
      if (wall[i])
        for (Index k = nl.begin(i); k < nl.end(i); ++k) band[nl.neighbor(k)] = 1;
    Real z = 0, f = 0, anti = 0;
    long off_band_changed = 0;
    for (Index i = 0; i < n; ++i) {
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        const Index j = nl.neighbor(k);
        zeroth[i] += g.viscous_area(k);
        first[i] += g.viscous_area(k) * c.box.displacement(p.x.col(i), p.x.col(j)).transpose();
        anti = std::max(anti, (g.viscous_area(k) + g.viscous_area(nl.reverse(k))).norm());
        if (!(band[i] && band[j]) && g.viscous_area(k) != g.area(k)) ++off_band_changed;
      }
      z = std::max(z, zeroth[i].norm() / std::sqrt(p.volume[i]));
      if (wall[i])
        f = std::max(
            f, (2 * p.volume[i] * Eigen::Matrix2d::Identity() - first[i]).norm() / p.volume[i]);
    }
    const auto& st = g.viscous_area_correction();
    INFO(c.name << ": zeroth " << z << ", wall rows' first moment " << f << " (before "
                << st.defect_before << "), sum of beta - 1 " << unity << ", largest beta - N "
                << spread_change << ", area change " << st.max_relative_change
                << ", incompatible share " << st.incompatible << ", band rows " << st.closed_rows);
    CHECK(z < 1e-11);      // round-off of the band solve: measured up to 9.3e-13
    CHECK(unity < 1e-11);  // measured up to 1.7e-12
    CHECK(anti == 0.0);
    CHECK(off_band_changed == 0);
    CHECK(spread_change > 1e-3);  // the weights do move
    CHECK(st.defect_before > 0.5);
    if (c.lattice) {
      CHECK(f < 1e-10);
      CHECK(st.incompatible < 1e-10);
    } else {
      // the jittered box meets the linear divergence theorem as well (measured 9.1e-12); the
      // jittered channel misses it a little (incompatible share 3.6e-3): 1.14e-2 from 3.26
      CHECK(f < 0.01 * st.defect_before);
    }
  }
}
