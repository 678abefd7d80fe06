// Weak walls on the planar faces of a 3D box (issue 20, item 1; Eq. 13): the face quadrature of
// make_box_boundary<3> (weights sum to the face areas, outward normals, exact for polynomials of
// degree 3 per direction on each face, the per-side conditions), and the operator with it in a
// closed box: a rest state is preserved, mass (and, inviscid, energy) is conserved.
#include <catch2/catch.hpp>
#include <cmath>

#include "semidiscrete/operator.hpp"
#include "support/clouds.hpp"

using namespace mlsale;

namespace {

// A box that is not a cube, so that a swapped tangential direction shows in the areas.
Box<3> brick(std::array<bool, 3> periodic = {false, false, false}) {
  Box<3> b;
  b.lo = Vec<3>(-0.5, 0.0, 1.0);
  b.hi = Vec<3>(0.5, 0.6, 2.4);
  for (int k = 0; k < 3; ++k) b.periodic[k] = periodic[k];
  return b;
}

// sides with a distinct wall velocity each, so that a side's condition can be recognised.
std::array<BoundaryCondition<3>, 6> tagged_sides() {
  std::array<BoundaryCondition<3>, 6> s{};
  for (int k = 0; k < 6; ++k) {
    s[k].type = k % 2 ? BoundaryType::no_slip_wall : BoundaryType::slip_wall;
    s[k].velocity = Vec<3>(0.1 * (k + 1), 0, 0);
  }
  return s;
}

// The lower (side 0) or upper (1) face index 2k + side of point q, from its normal.
int face_of(const Vec<3>& n) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(n[k]) > 0.5) return 2 * k + (n[k] > 0 ? 1 : 0);
  return -1;
}

SchemeSettings box_scheme(FluxForm flux) {
  SchemeSettings s = scheme_preset("mls-sph-ale");
  s.transport = Transport::eulerian;
  s.flux = flux;
  return s;
}

ParticleSet<3> box_cloud(const Box<3>& box, const std::array<Index, 3>& n, Real jitter) {
  LatticeSpec<3> spec;
  spec.box = box;
  for (int k = 0; k < 3; ++k) spec.n[k] = n[k];
  spec.h_over_dx = 1.3;
  spec.jitter = jitter;
  spec.seed = 11;
  return make_lattice(spec);
}

FlowPhysics<3> box_physics(bool viscous) {
  FlowPhysics<3> ph;
  if (viscous) {
    ph.mu = 0.05;
    ph.prandtl = 0.7;
  }
  return ph;
}

std::vector<Real> rhs(SemiDiscreteOperator<3>& op, bool implicit_too) {
  auto y = op.initial_state();
  std::vector<Real> f(y.size()), g(y.size());
  op.rhs_explicit(0.0, y.data(), f.data());
  if (implicit_too && op.has_implicit()) {
    op.rhs_implicit(0.0, y.data(), g.data());
    for (std::size_t k = 0; k < f.size(); ++k) f[k] += g[k];
  }
  return f;
}

}  // namespace

TEST_CASE("3D box faces: weights sum to the face areas, normals point out, points lie on the face",
          "[walls3d]") {
  const Box<3> box = brick();
  const Vec<3> L = box.length();
  const auto sides = tagged_sides();
  const Real spacing = 0.07;  // not a divisor of any side: cells of unequal aspect
  const auto b = make_box_boundary(box, spacing, 0.09, sides);
  REQUIRE(b.conditions.size() == 6);
  std::array<Real, 6> area{};
  std::array<Index, 6> count{};
  const Vec<3> centre = 0.5 * (box.lo + box.hi);
  for (Index q = 0; q < b.size(); ++q) {
    const int f = face_of(b.normal[q]);
    REQUIRE(f >= 0);
    const int k = f / 2;
    CHECK(b.normal[q].norm() == Approx(1.0).epsilon(1e-15));
    CHECK(b.normal[q].dot(b.point[q] - centre) > 0);  // outward
    CHECK(b.point[q][k] == (f % 2 ? box.hi[k] : box.lo[k]));
    for (int a = 0; a < 3; ++a) {
      CHECK(b.point[q][a] > box.lo[a] - 1e-15);
      CHECK(b.point[q][a] < box.hi[a] + 1e-15);
    }
    CHECK(b.h[q] == 0.09);
    // Each point carries its own side's condition (wall velocity per side).
    CHECK(b.velocity_at(q)[0] == Approx(0.1 * (f + 1)).epsilon(1e-15));
    CHECK(b.conditions[b.condition[q]].type == sides[f].type);
    area[f] += b.weight[q];
    ++count[f];
  }
  for (int f = 0; f < 6; ++f) {
    const int k = f / 2, t1 = (k + 1) % 3, t2 = (k + 2) % 3;
    INFO("face " << f);
    CHECK(area[f] == Approx(L[t1] * L[t2]).epsilon(1e-12));  // rounding of ~10^3 terms
    // 2 x 2 Gauss points per cell of side <= spacing
    const Index cells = static_cast<Index>(std::ceil(L[t1] / spacing - 1e-9)) *
                        static_cast<Index>(std::ceil(L[t2] / spacing - 1e-9));
    CHECK(count[f] == 4 * cells);
  }
  CHECK(b.total_measure() == Approx(2 * (L[0] * L[1] + L[1] * L[2] + L[0] * L[2])).epsilon(1e-12));
}

TEST_CASE("3D face quadrature integrates cubics in each tangential direction exactly",
          "[walls3d]") {
  // The tensor two-point Gauss rule is exact for x^a y^b with a, b <= 3 on every cell; the sum
  // of w_q n_q f(x_q) over the closed box is the divergence theorem's int div (f e_k) dV.
  const Box<3> box = brick();
  const auto b = make_box_boundary(box, 0.1, 0.13, tagged_sides());
  auto f = [](const Vec<3>& x) {
    return x[0] * x[0] * x[0] * x[1] * x[1] * x[1] + x[2] * x[2] * x[2] * x[1] -
           2 * x[0] * x[2] * x[2] * x[2];
  };
  // int over the box of df/dx_k, by the antiderivatives in closed form
  auto integral = [&](int k) {
    auto I = [](Real lo, Real hi, int p) {
      return (std::pow(hi, p + 1) - std::pow(lo, p + 1)) / (p + 1);
    };
    const Vec<3>&lo = box.lo, &hi = box.hi;
    if (k == 0)
      return 3 * I(lo[0], hi[0], 2) * I(lo[1], hi[1], 3) * I(lo[2], hi[2], 0) -
             2 * I(lo[0], hi[0], 0) * I(lo[1], hi[1], 0) * I(lo[2], hi[2], 3);
    if (k == 1)
      return 3 * I(lo[0], hi[0], 3) * I(lo[1], hi[1], 2) * I(lo[2], hi[2], 0) +
             I(lo[0], hi[0], 0) * I(lo[1], hi[1], 0) * I(lo[2], hi[2], 3);
    return 3 * I(lo[0], hi[0], 0) * I(lo[1], hi[1], 1) * I(lo[2], hi[2], 2) -
           6 * I(lo[0], hi[0], 1) * I(lo[1], hi[1], 0) * I(lo[2], hi[2], 2);
  };
  Vec<3> flux = Vec<3>::Zero();
  for (Index q = 0; q < b.size(); ++q) flux += b.weight[q] * f(b.point[q]) * b.normal[q];
  for (int k = 0; k < 3; ++k) {
    INFO("direction " << k << ": quadrature " << flux[k] << ", exact " << integral(k));
    CHECK(flux[k] == Approx(integral(k)).epsilon(1e-13));
  }
}

TEST_CASE("3D box: periodic directions carry no faces; the 2D rule is the same function",
          "[walls3d]") {
  const auto b = make_box_boundary(brick({true, false, true}), 0.1, 0.13, tagged_sides());
  REQUIRE(b.conditions.size() == 2);  // the y faces only
  for (Index q = 0; q < b.size(); ++q) CHECK(std::abs(b.normal[q][1]) == 1.0);
  CHECK(b.total_measure() == Approx(2 * 1.0 * 1.4).epsilon(1e-12));
  // A 2D box: segments of two Gauss points each, the weights summing to the perimeter.
  Box<2> sq;
  sq.hi = Vec<2>(2.0, 1.0);
  const auto b2 = make_box_boundary(sq, 0.25, 0.3, {});
  CHECK(b2.size() == 2 * 2 * (8 + 4));
  CHECK(b2.total_measure() == Approx(6.0).epsilon(1e-14));
}

TEST_CASE("3D operator preserves a rest state in a closed box with slip and no-slip walls",
          "[walls3d]") {
  // G_ij - F_i (the default flux form) keeps a uniform state to rounding, walls included (the
  // wall flux of a fluid at rest is F_i . n). The plain G_ij keeps it only as far as
  // sum_j A_ij + B_i vanishes: the face quadrature B_i must close most of the particle areas'
  // defect next to the walls (Eq. 13; the 2D test is "boundary areas close the particle areas").
  const IdealGas gas;
  for (FluxForm form : {FluxForm::g_minus_fi, FluxForm::g})
    for (Real jitter : {0.0, 0.3})
      for (bool viscous : {false, true}) {
        const Box<3> box = brick();
        auto p = box_cloud(box, {7, 5, 10}, jitter);
        const auto q = Euler<3>::primitive(1.3, Vec<3>::Zero(), 0.9);
        for (Index i = 0; i < p.size(); ++i) p.U.col(i) = Euler<3>::to_conserved(q, gas);
        auto sides = tagged_sides();
        for (auto& s : sides) s.velocity.setZero();  // walls at rest
        const auto b = make_box_boundary(box, 0.14, p.h[0], sides);
        const FlowPhysics<3> ph = box_physics(viscous);
        auto worst_rate = [&](const Boundary<3>& walls) {
          SemiDiscreteOperator<3> op(p, box, walls, box_scheme(form), ph);
          Real worst = 0;
          for (Real v : rhs(op, true)) worst = std::max(worst, std::abs(v));
          return worst;
        };
        const Real scale = 0.9 * 0.14 * 0.14;  // pressure flux through one face of a particle
        const Real with_walls = worst_rate(b), without = worst_rate(Boundary<3>{});
        INFO("flux " << static_cast<int>(form) << " jitter " << jitter << " viscous " << viscous
                     << ": max |d(VU)/dt| / (p dx^2) " << with_walls / scale << " (without walls "
                     << without / scale << ")");
        if (form == FluxForm::g_minus_fi) {
          CHECK(with_walls < 1e-12 * scale);
        } else {
          // Measured 0.115 against 2.04 without walls (lattice), 1.23 against 2.99 (jitter 0.3:
          // the nodal quadrature of the areas leaves an O(dx) defect, as in 2D).
          CHECK(with_walls < 0.5 * without);
        }
      }
}

TEST_CASE("3D operator conserves mass in a closed box, and energy behind slip walls", "[walls3d]") {
  const IdealGas gas;
  for (Real jitter : {0.0, 0.3})
    for (bool viscous : {false, true}) {
      const Box<3> box = brick();
      auto p = box_cloud(box, {7, 5, 10}, jitter);
      const Real k = 2 * M_PI;
      for (Index i = 0; i < p.size(); ++i) {
        const Real x = p.x(0, i), y = p.x(1, i), z = p.x(2, i);
        const auto q = Euler<3>::primitive(
            1 + 0.2 * std::sin(k * x) * std::cos(k * y) * std::cos(k * z),
            Vec<3>(0.3 * std::cos(k * y), -0.2 * std::sin(k * z), 0.25 * std::cos(k * x)),
            1 + 0.1 * std::cos(k * (x + y - z)));
        p.U.col(i) = Euler<3>::to_conserved(q, gas);
      }
      std::array<BoundaryCondition<3>, 6> sides{};  // slip walls at rest
      if (viscous)
        for (auto& s : sides) s.type = BoundaryType::no_slip_wall;  // adiabatic, at rest
      const auto b = make_box_boundary(box, 0.14, p.h[0], sides);
      const FlowPhysics<3> ph = box_physics(viscous);
      SemiDiscreteOperator<3> op(p, box, b, box_scheme(FluxForm::g), ph);
      const auto f = rhs(op, true);
      Real mass = 0, energy = 0, mscale = 0, escale = 0;
      for (Index i = 0; i < p.size(); ++i) {
        mass += f[i * 5];
        energy += f[i * 5 + 4];
        mscale += std::abs(f[i * 5]);
        escale += std::abs(f[i * 5 + 4]);
      }
      INFO("jitter " << jitter << " viscous " << viscous << ": relative mass imbalance "
                     << std::abs(mass) / mscale << ", energy " << std::abs(energy) / escale);
      REQUIRE(mscale > 0);
      CHECK(std::abs(mass) < 1e-13 * mscale);
      // Walls at rest do no work, slip or no-slip, and adiabatic ones carry no heat.
      CHECK(std::abs(energy) < 1e-13 * escale);
    }
}
