// The operator instantiated for Dim = 3 on small periodic cubes (issue 17, deliverable 8):
// MLS consistency of the 3D shape functions, free-stream preservation, conservation with and
// without viscosity, convergence of the right-hand side to -div F of a smooth field (next to the
// 2D operator on the same field), and the exact viscous Jacobian against finite differences.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "semidiscrete/operator.hpp"
#include "support/clouds.hpp"

using namespace mlsale;

namespace {

// The default scheme (HLLC, linear reconstruction, MLS degree 1) with the consistent areas of
// the mls-sph-ale preset, Eulerian.
SchemeSettings cube_scheme() {
  SchemeSettings s = scheme_preset("mls-sph-ale");
  s.transport = Transport::eulerian;
  return s;
}

FlowPhysics<3> viscous_physics() {
  FlowPhysics<3> ph;
  ph.mu = 0.05;
  ph.prandtl = 0.7;
  return ph;
}

// A smooth state with every primitive varying in all three directions (periodic on the unit
// cube).
void smooth_state(ParticleSet<3>& p, const IdealGas& gas) {
  using Model = Euler<3>;
  const Real k = 2 * M_PI;
  for (Index i = 0; i < p.size(); ++i) {
    const Real x = p.x(0, i), y = p.x(1, i), z = p.x(2, i);
    const auto q = Model::primitive(
        1 + 0.2 * std::sin(k * x) * std::cos(k * y) * std::cos(k * z),
        Vec<3>(0.3 * std::cos(k * y), -0.2 * std::sin(k * z), 0.25 * std::cos(k * x)),
        1 + 0.1 * std::cos(k * (x + y - z)));
    p.U.col(i) = Model::to_conserved(q, gas);
  }
}

std::vector<Real> explicit_rhs(SemiDiscreteOperator<3>& op) {
  auto y = op.initial_state();
  std::vector<Real> f(y.size());
  op.rhs_explicit(0.0, y.data(), f.data());
  return f;
}

std::vector<Real> implicit_rhs(SemiDiscreteOperator<3>& op) {
  auto y = op.initial_state();
  std::vector<Real> f(y.size());
  op.rhs_implicit(0.0, y.data(), f.data());
  return f;
}

// Sum over particles of the conserved rates, relative to the sum of their magnitudes.
Real relative_imbalance(const std::vector<Real>& f, Index n) {
  Euler<3>::State s = Euler<3>::State::Zero();
  Real scale = 0;
  for (Index i = 0; i < n; ++i)
    for (int v = 0; v < 5; ++v) {
      s[v] += f[i * 5 + v];
      scale += std::abs(f[i * 5 + v]);
    }
  return s.cwiseAbs().maxCoeff() / scale;
}

// The field of the convergence check: varies in x and y only, periodic on the unit square.
template <int Dim>
typename Euler<Dim>::Primitive planar_field(Real x, Real y) {
  const Real k = 2 * M_PI;
  typename Euler<Dim>::Primitive q = Euler<Dim>::Primitive::Zero();
  q[0] = 1 + 0.2 * std::sin(k * x) * std::cos(k * y);
  q[1] = 0.3 * std::cos(k * y);
  q[2] = -0.2 * std::sin(k * x);
  q[Dim + 1] = 1 + 0.1 * std::cos(k * (x + y));
  return q;
}

// -div F(U) of planar_field at (x, y) by a fourth-order central difference of the exact flux.
template <int Dim>
typename Euler<Dim>::State minus_div_flux(Real x, Real y, const IdealGas& gas) {
  using Model = Euler<Dim>;
  const Real e = 1e-3;
  auto F = [&](Real a, Real b, int dir) {
    Vec<Dim> n = Vec<Dim>::Zero();
    n[dir] = 1;
    return typename Model::State(
        Model::flux(Model::to_conserved(planar_field<Dim>(a, b), gas), n, gas));
  };
  typename Model::State d = Model::State::Zero();
  d -= (8 * (F(x + e, y, 0) - F(x - e, y, 0)) - (F(x + 2 * e, y, 0) - F(x - 2 * e, y, 0))) /
       (12 * e);
  d -= (8 * (F(x, y + e, 1) - F(x, y - e, 1)) - (F(x, y + 2 * e, 1) - F(x, y - 2 * e, 1))) /
       (12 * e);
  return d;
}

// Largest |d(VU)/dt / V + div F| over particles and variables, relative to max |div F|, for
// planar_field on an n x n (x nz in 3D) jittered periodic lattice of spacing 1/n.
template <int Dim>
Real planar_rhs_error(Index n, Index nz) {
  using Model = Euler<Dim>;
  const IdealGas gas;
  LatticeSpec<Dim> spec;
  for (int k = 0; k < Dim; ++k) {
    spec.box.periodic[k] = true;
    spec.n[k] = k < 2 ? n : nz;
    spec.box.hi[k] = k < 2 ? 1.0 : static_cast<Real>(nz) / n;
  }
  spec.h_over_dx = 1.3;
  spec.jitter = 0.2;
  spec.seed = 3;
  auto p = make_lattice(spec);
  for (Index i = 0; i < p.size(); ++i)
    p.U.col(i) = Model::to_conserved(planar_field<Dim>(p.x(0, i), p.x(1, i)), gas);
  SemiDiscreteOperator<Dim> op(p, spec.box, Boundary<Dim>{}, cube_scheme(), {gas});
  auto y = op.initial_state();
  std::vector<Real> f(y.size());
  op.rhs_explicit(0.0, y.data(), f.data());
  Real err = 0, scale = 0;
  for (Index i = 0; i < p.size(); ++i) {
    const auto exact = minus_div_flux<Dim>(p.x(0, i), p.x(1, i), gas);
    for (int v = 0; v < Model::nvar; ++v) {
      err = std::max(err, std::abs(f[op.layout().conserved(i, v)] / p.volume[i] - exact[v]));
      scale = std::max(scale, std::abs(exact[v]));
    }
  }
  return err / scale;
}

}  // namespace

TEST_CASE("3D MLS shape functions of degree 1 and 2 reproduce gradients and Hessians exactly",
          "[operator3d]") {
  for (int degree : {1, 2}) {
    auto p = testing::unit_cloud<3>(7, 0.3, true, 1.3, 5);
    const IdealGas gas;
    for (Index i = 0; i < p.size(); ++i)
      p.U.col(i) = Euler<3>::to_conserved(Euler<3>::primitive(1.0, Vec<3>::Zero(), 1.0), gas);
    SchemeSettings s = cube_scheme();
    s.approx.degree = degree;
    s.approx.hessian = degree == 2;
    SemiDiscreteOperator<3> op(p, testing::unit_box<3>(true), Boundary<3>{}, s, {gas});
    const auto& nl = op.geometry().neighbors();
    const auto& sf = op.geometry().shape();
    const Box<3>& box = op.geometry().box();
    // f(d) = c . d + 1/2 d^T H d about each particle (displacements through the periodic box):
    // degree 1 must return c when H = 0, degree 2 both c and H.
    const Vec<3> c(0.7, -1.1, 0.4);
    Mat<3> H;
    H << 1.3, 0.2, -0.5, 0.2, -0.8, 0.6, -0.5, 0.6, 2.1;
    if (degree == 1) H.setZero();
    Real gerr = 0, herr = 0;
    for (Index i = 0; i < p.size(); ++i) {
      Vec<3> g = Vec<3>::Zero();
      Eigen::Matrix<Real, 6, 1> hs = Eigen::Matrix<Real, 6, 1>::Zero();
      for (Index k = nl.begin(i); k < nl.end(i); ++k) {
        const Vec<3> d = box.displacement(p.x.col(i), p.x.col(nl.neighbor(k)));
        const Real f = c.dot(d) + 0.5 * d.dot(H * d);
        g += f * sf.grad.col(k);
        if (degree == 2) hs += f * sf.hess.col(k);
      }
      gerr = std::max(gerr, (g - c).norm() / c.norm());
      if (degree == 2) {
        // packed xx, xy, xz, yy, yz, zz
        const Eigen::Matrix<Real, 6, 1> Hp =
            (Eigen::Matrix<Real, 6, 1>() << H(0, 0), H(0, 1), H(0, 2), H(1, 1), H(1, 2), H(2, 2))
                .finished();
        herr = std::max(herr, (hs - Hp).norm() / Hp.norm());
      }
    }
    INFO("degree " << degree << ": gradient error " << gerr << ", Hessian error " << herr);
    CHECK(gerr < 1e-10);
    CHECK(herr < 1e-9);
  }
}

TEST_CASE("3D operator preserves a uniform flow on periodic cubes", "[operator3d]") {
  const IdealGas gas;
  for (Real jitter : {0.0, 0.3}) {
    const Index n = jitter > 0 ? 8 : 6;
    auto p = testing::unit_cloud<3>(n, jitter, true, 1.3, 9);
    const auto q = Euler<3>::primitive(1.2, Vec<3>(0.3, -0.2, 0.15), 0.9);
    for (Index i = 0; i < p.size(); ++i) p.U.col(i) = Euler<3>::to_conserved(q, gas);
    SemiDiscreteOperator<3> op(p, testing::unit_box<3>(true), Boundary<3>{}, cube_scheme(), {gas});
    const auto f = explicit_rhs(op);
    Real worst = 0;
    for (Real v : f) worst = std::max(worst, std::abs(v));
    // scale: pressure flux through one face of a particle, p dx^2
    const Real scale = 0.9 / (n * n);
    INFO("jitter " << jitter << ": max |d(VU)/dt| / (p dx^2) = " << worst / scale);
    CHECK(worst < 1e-12 * scale);
  }
}

TEST_CASE("3D operator conserves mass, momentum and energy, inviscid and viscous", "[operator3d]") {
  const IdealGas gas;
  for (Real jitter : {0.0, 0.3}) {
    auto p = testing::unit_cloud<3>(8, jitter, true, 1.3, 13);
    smooth_state(p, gas);
    SchemeSettings s = cube_scheme();
    s.flux = FluxForm::g;  // G_ij - F_i is conservative only to truncation error
    SemiDiscreteOperator<3> inviscid(p, testing::unit_box<3>(true), Boundary<3>{}, s, {gas});
    const Real explicit_only = relative_imbalance(explicit_rhs(inviscid), p.size());
    SemiDiscreteOperator<3> viscous(p, testing::unit_box<3>(true), Boundary<3>{}, s,
                                    viscous_physics());
    REQUIRE(viscous.has_implicit());
    const auto fe = explicit_rhs(viscous);
    const auto fi = implicit_rhs(viscous);
    const Real implicit_only = relative_imbalance(fi, p.size());
    std::vector<Real> sum(fe.size());
    for (std::size_t k = 0; k < fe.size(); ++k) sum[k] = fe[k] + fi[k];
    const Real both = relative_imbalance(sum, p.size());
    INFO("jitter " << jitter << ": relative imbalance explicit " << explicit_only << ", implicit "
                   << implicit_only << ", explicit + implicit " << both);
    CHECK(explicit_only < 1e-13);
    CHECK(implicit_only < 1e-13);
    CHECK(both < 1e-13);
  }
}

TEST_CASE("3D right-hand side of a planar field converges to -div F like the 2D one",
          "[operator3d]") {
  // The 3D kernel and its support differ from the 2D ones, so the extruded 3D operator is not
  // the 2D one particle by particle; both must converge to the exact -div F.
  const Index nz = 6;
  std::vector<Real> e3, e2;
  for (Index n : {8, 16, 32}) {
    e3.push_back(planar_rhs_error<3>(n, nz));
    e2.push_back(planar_rhs_error<2>(n, 1));
  }
  INFO("max relative error at n = 8, 16, 32: 3D " << e3[0] << " " << e3[1] << " " << e3[2]
                                                  << "; 2D " << e2[0] << " " << e2[1] << " "
                                                  << e2[2]);
  // Pointwise, on jittered clouds, the upwind dissipation of the linearly reconstructed pair
  // fluxes makes the error first order (halving per doubling): require order > 0.7 (2^-0.7).
  for (int k = 0; k < 2; ++k) {
    CHECK(e3[k + 1] < 0.6 * e3[k]);
    CHECK(e2[k + 1] < 0.6 * e2[k]);
  }
  // Same order of accuracy: the 3D error is within a factor 3 of the 2D error at n = 32.
  CHECK(e3[2] < 3 * e2[2]);
  CHECK(e3[2] > e2[2] / 3);
}

TEST_CASE("3D exact viscous Jacobian matches central differences of rhs_implicit", "[operator3d]") {
  auto p = testing::unit_cloud<3>(6, 0.2, true, 1.3, 17);
  const IdealGas gas;
  std::mt19937_64 gen(21);
  std::uniform_real_distribution<Real> U(-1, 1);
  Real a[5][3], ph[5][3];
  for (int v = 0; v < 5; ++v)
    for (int m = 0; m < 3; ++m) {
      a[v][m] = U(gen);
      ph[v][m] = 3 * U(gen);
    }
  auto mode = [&](int v, const Vec<3>& x) {
    Real s = 0;
    for (int m = 0; m < 3; ++m)
      s += a[v][m] *
           std::sin(2 * M_PI * ((m + 1) * x[0] + (m % 2) * x[1] + (m / 2) * x[2]) + ph[v][m]);
    return s;
  };
  for (Index i = 0; i < p.size(); ++i) {
    const Vec<3> x = p.x.col(i);
    const auto q =
        Euler<3>::primitive(1 + 0.2 * mode(0, x), 0.5 * Vec<3>(mode(1, x), mode(2, x), mode(3, x)),
                            1 + 0.2 * mode(4, x));
    p.U.col(i) = Euler<3>::to_conserved(q, gas);
  }
  SchemeSettings s = cube_scheme();
  s.viscous_flux = ViscousFlux::compact;
  SemiDiscreteOperator<3> op(p, testing::unit_box<3>(true), Boundary<3>{}, s, viscous_physics());
  REQUIRE(op.has_jacobian());
  auto y = op.initial_state();
  const Index n = op.size();
  CsrMatrix J = op.jacobian_pattern();
  op.jacobian_implicit(0.0, y.data(), J);
  Real scale = 0;
  for (Real v : J.val) scale = std::max(scale, std::abs(v));
  // Column by column: Richardson-extrapolated central differences (truncation O(eps^4)).
  std::vector<Real> fp(n), fm(n), fp2(n), fm2(n), exact(n);
  Real worst_abs = 0, worst_rel = 0;
  Index outside = 0, compared = 0;
  const Real floor = 1e-4 * scale;
  std::vector<std::vector<std::pair<Index, Real>>> by_col(static_cast<std::size_t>(n));
  for (Index r = 0; r < n; ++r)
    for (Index k = J.row_ptr[r]; k < J.row_ptr[r + 1]; ++k)
      by_col[J.col[k]].push_back({r, J.val[k]});
  std::vector<char> in_pattern(n);
  // The columns of every fifth particle (all their variables): 4 rhs_implicit calls per column.
  for (Index c = 0; c < n; ++c) {
    if ((c / 5) % 5 != 0) continue;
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
    std::fill(exact.begin(), exact.end(), 0.0);
    std::fill(in_pattern.begin(), in_pattern.end(), 0);
    for (const auto& [r, v] : by_col[c]) {
      exact[r] = v;
      in_pattern[r] = 1;
    }
    for (Index r = 0; r < n; ++r) {
      const Real fd = (4 * (fp2[r] - fm2[r]) / eps - (fp[r] - fm[r]) / (2 * eps)) / 3;
      if (std::abs(fd) > 1e-9 * scale && !in_pattern[r]) ++outside;
      worst_abs = std::max(worst_abs, std::abs(fd - exact[r]) / scale);
      if (std::abs(exact[r]) < floor && std::abs(fd) < floor) continue;
      worst_rel =
          std::max(worst_rel, std::abs(fd - exact[r]) / std::max(std::abs(exact[r]), floor));
      ++compared;
    }
  }
  INFO("unknowns " << n << ", compared " << compared << ", worst relative " << worst_rel
                   << ", worst absolute/scale " << worst_abs << ", outside pattern " << outside);
  CHECK(compared > 1000);
  CHECK(worst_abs < 1e-8);
  CHECK(worst_rel < 1e-6);
  CHECK(outside == 0);
}
