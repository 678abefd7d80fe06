#include <catch2/catch.hpp>
#include <cmath>

#include "approx/mls.hpp"
#include "core/errors.hpp"
#include "support/clouds.hpp"

using namespace mlsale;
using testing::unit_cloud;

namespace {

Real h_over_dx_for(int degree) { return degree <= 1 ? 1.3 : (degree == 2 ? 1.6 : 2.0); }

struct Cloud2 {
  ParticleSet<2> p;
  NeighborList<2> nl;
  ShapeFunctions<2> sf;
};

Cloud2 make(Index n, Real jitter, bool periodic, const ApproxSettings& s, Real hdx) {
  Cloud2 c;
  c.p = unit_cloud<2>(n, jitter, periodic, hdx);
  Kernel W(s.kernel, 2);
  c.nl.build(testing::unit_box<2>(periodic), c.p.x, c.p.h, W.kappa(), 0.0);
  compute_shape_functions<2>(c.p.x, c.p.volume, c.p.h, c.nl, W, s, c.sf);
  return c;
}

// A polynomial of total degree p with all monomials present, and its gradient.
Real poly(int p, const Vec<2>& x) {
  Real v = 0.7;
  if (p >= 1) v += 1.3 * x[0] - 0.4 * x[1];
  if (p >= 2) v += 0.9 * x[0] * x[0] - 1.1 * x[0] * x[1] + 0.5 * x[1] * x[1];
  if (p >= 3)
    v += 0.6 * x[0] * x[0] * x[0] - 0.8 * x[0] * x[0] * x[1] + 0.3 * x[0] * x[1] * x[1] -
         1.2 * x[1] * x[1] * x[1];
  return v;
}
Vec<2> poly_grad(int p, const Vec<2>& x) {
  Vec<2> g(0, 0);
  if (p >= 1) g += Vec<2>(1.3, -0.4);
  if (p >= 2) g += Vec<2>(1.8 * x[0] - 1.1 * x[1], -1.1 * x[0] + 1.0 * x[1]);
  if (p >= 3)
    g += Vec<2>(1.8 * x[0] * x[0] - 1.6 * x[0] * x[1] + 0.3 * x[1] * x[1],
                -0.8 * x[0] * x[0] + 0.6 * x[0] * x[1] - 3.6 * x[1] * x[1]);
  return g;
}

}  // namespace

TEST_CASE("partition of unity and nullity on lattices, jittered clouds and truncated supports",
          "[mls]") {
  for (int degree : {0, 1, 2, 3})
    for (Real jitter : {0.0, 0.25, 0.45})
      for (bool periodic : {true, false}) {
        ApproxSettings s;
        s.degree = degree;
        s.gradient = degree == 0 ? GradientStrategy::shepard : GradientStrategy::mls;
        auto c = make(14, jitter, periodic, s, h_over_dx_for(degree));
        Real pu = 0, pn = 0;
        for (Index i = 0; i < c.p.size(); ++i) {
          Real sum = 0;
          Vec<2> g = Vec<2>::Zero();
          for (Index k = c.nl.begin(i); k < c.nl.end(i); ++k) {
            sum += c.sf.value[k];
            g += c.sf.grad.col(k);
          }
          pu = std::max(pu, std::abs(sum - 1));
          pn = std::max(pn, g.norm() * c.p.h[i]);  // dimensionless: gradients scale as 1/h
        }
        INFO("degree " << degree << " jitter " << jitter << " periodic " << periodic);
        CHECK(pu < 1e-12);
        CHECK(pn < 1e-12);
      }
}

TEST_CASE("MLS reproduces polynomials up to its degree, values and gradients", "[mls]") {
  for (int degree : {1, 2, 3})
    for (Real jitter : {0.0, 0.25, 0.45})
      for (bool periodic :
           {false}) {  // polynomials are not periodic: bounded box, truncated supports
        ApproxSettings s;
        s.degree = degree;
        auto c = make(14, jitter, periodic, s, h_over_dx_for(degree));
        for (int p = 0; p <= degree; ++p) {
          Real ev = 0, eg = 0, sv = 0, sg = 0;
          for (Index i = 0; i < c.p.size(); ++i) {
            Real v = 0;
            Vec<2> g = Vec<2>::Zero();
            for (Index k = c.nl.begin(i); k < c.nl.end(i); ++k) {
              const Real f = poly(p, c.p.x.col(c.nl.neighbor(k)));
              v += c.sf.value[k] * f;
              g += c.sf.grad.col(k) * f;
            }
            ev = std::max(ev, std::abs(v - poly(p, c.p.x.col(i))));
            eg = std::max(eg, (g - poly_grad(p, c.p.x.col(i))).norm());
            sv = std::max(sv, std::abs(poly(p, c.p.x.col(i))));
            sg = std::max(sg, poly_grad(p, c.p.x.col(i)).norm());
          }
          INFO("basis degree " << degree << " polynomial degree " << p << " jitter " << jitter);
          CHECK(ev / sv < 1e-10);
          CHECK(eg / std::max(sg, 1.0) < 1e-10);
        }
      }
}

TEST_CASE("MLS does not reproduce the next degree (the tests above can fail)", "[mls]") {
  ApproxSettings s;
  s.degree = 1;
  auto c = make(14, 0.25, false, s, 1.3);
  Real eg = 0;
  for (Index i = 0; i < c.p.size(); ++i) {
    Vec<2> g = Vec<2>::Zero();
    for (Index k = c.nl.begin(i); k < c.nl.end(i); ++k)
      g += c.sf.grad.col(k) * poly(2, c.p.x.col(c.nl.neighbor(k)));
    eg = std::max(eg, (g - poly_grad(2, c.p.x.col(i))).norm());
  }
  CHECK(eg > 1e-3);
}

TEST_CASE("observed order of the MLS gradient error is at least p - 0.2", "[mls]") {
  auto f = [](const Vec<2>& x) { return std::sin(2.1 * x[0] + 0.3) * std::cos(1.7 * x[1] - 0.2); };
  auto df = [](const Vec<2>& x) {
    return Vec<2>(2.1 * std::cos(2.1 * x[0] + 0.3) * std::cos(1.7 * x[1] - 0.2),
                  -1.7 * std::sin(2.1 * x[0] + 0.3) * std::sin(1.7 * x[1] - 0.2));
  };
  for (int degree : {1, 2, 3}) {
    std::vector<Real> err;
    const std::vector<Index> ns = {12, 24, 48};
    for (Index n : ns) {
      ApproxSettings s;
      s.degree = degree;
      auto c = make(n, 0.25, false, s, h_over_dx_for(degree));
      Real e2 = 0, vol = 0;
      for (Index i = 0; i < c.p.size(); ++i) {
        Vec<2> g = Vec<2>::Zero();
        for (Index k = c.nl.begin(i); k < c.nl.end(i); ++k)
          g += c.sf.grad.col(k) * f(c.p.x.col(c.nl.neighbor(k)));
        e2 += c.p.volume[i] * (g - df(c.p.x.col(i))).squaredNorm();
        vol += c.p.volume[i];
      }
      err.push_back(std::sqrt(e2 / vol));
    }
    const Real order = std::log(err[1] / err[2]) / std::log(2.0);
    INFO("degree " << degree << " errors " << err[0] << " " << err[1] << " " << err[2]);
    CHECK(order >= degree - 0.2);
  }
}

TEST_CASE("renormalised kernel gradient is exact for linear fields; plain kernel gradient is not",
          "[mls]") {
  for (auto g : {GradientStrategy::renormalized_kernel, GradientStrategy::kernel}) {
    ApproxSettings s;
    s.gradient = g;
    s.degree = 0;
    auto c = make(16, 0.25, false, s, 1.3);
    Real eg = 0;
    for (Index i = 0; i < c.p.size(); ++i) {
      Vec<2> grad = Vec<2>::Zero();
      const Real fi = poly(1, c.p.x.col(i));
      for (Index k = c.nl.begin(i); k < c.nl.end(i); ++k)
        grad += c.sf.grad.col(k) * (poly(1, c.p.x.col(c.nl.neighbor(k))) - fi);  // Eq. 97
      eg = std::max(eg, (grad - poly_grad(1, c.p.x.col(i))).norm());
    }
    INFO(to_string(g) << " max gradient error " << eg);
    if (g == GradientStrategy::renormalized_kernel)
      CHECK(eg < 1e-10);
    else
      CHECK(eg > 1e-2);
  }
}

TEST_CASE("too few neighbours and singular moment matrices name the particle", "[mls]") {
  // h so small that supports hold only the particle itself
  ApproxSettings s;
  s.degree = 2;
  try {
    make(10, 0.0, true, s, 0.45);
    FAIL("expected a GeometryError");
  } catch (const GeometryError& e) {
    const std::string what = e.what();
    CHECK_THAT(what, Catch::Contains("particle 0 at (0.05, 0.05)"));
    CHECK_THAT(what, Catch::Contains("neighbours"));
    CHECK_THAT(what, Catch::Contains("too few"));
  }
  // collinear points: enough neighbours, but a linear basis in 2D is singular
  ParticleSet<2> p(6);
  for (Index i = 0; i < 6; ++i) {
    p.x.col(i) << 0.1 * i + 0.2, 0.5;
    p.volume[i] = 0.01;
    p.h[i] = 0.2;
  }
  Box<2> box;
  NeighborList<2> nl;
  Kernel W(KernelType::wendland_c2, 2);
  nl.build(box, p.x, p.h, W.kappa(), 0);
  ShapeFunctions<2> sf;
  ApproxSettings lin;
  CHECK_THROWS_WITH(compute_shape_functions<2>(p.x, p.volume, p.h, nl, W, lin, sf),
                    Catch::Contains("singular MLS moment matrix") && Catch::Contains("particle 0"));
}

TEST_CASE("MLS at arbitrary points matches particle evaluation and reproduces linears", "[mls]") {
  ApproxSettings s;
  auto c = make(12, 0.3, false, s, 1.5);
  Kernel W(s.kernel, 2);
  PointShape<2> ps;
  for (Vec<2> q : {Vec<2>(0.0, 0.37), Vec<2>(0.5, 1.0), Vec<2>(0.21, 0.63)}) {
    mls_at_point<2>(q, c.p.h[0], c.p.x, c.nl, W, 1, 1e-13, ps);
    Real v = 0;
    Vec<2> g = Vec<2>::Zero();
    for (std::size_t a = 0; a < ps.index.size(); ++a) {
      v += ps.value[a] * poly(1, c.p.x.col(ps.index[a]));
      g += ps.grad[a] * poly(1, c.p.x.col(ps.index[a]));
    }
    CHECK(v == Approx(poly(1, q)).epsilon(1e-11));
    CHECK((g - poly_grad(1, q)).norm() < 1e-10);
  }
}
