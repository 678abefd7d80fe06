// The MLS shape functions in 3D (issue 20, item 1), the same checks as tests/test_mls.cpp in 2D:
// partition of unity and nullity (Eq. 34) on lattices, jittered clouds and truncated supports
// (bounded box: the supports of particles next to a face, edge or corner are cut), reproduction
// of polynomials up to the basis degree 0..3 (values and gradients), a failure at the next
// degree, and the kernels' 3D normalisation int W dV = 1 by radial quadrature.
#include <catch2/catch.hpp>
#include <cmath>

#include "approx/mls.hpp"
#include "support/clouds.hpp"

using namespace mlsale;
using testing::unit_cloud;

namespace {

Real h_over_dx_for(int degree) { return degree <= 1 ? 1.3 : (degree == 2 ? 1.6 : 2.0); }

struct Cloud3 {
  ParticleSet<3> p;
  NeighborList<3> nl;
  ShapeFunctions<3> sf;
};

Cloud3 make(Index n, Real jitter, bool periodic, const ApproxSettings& s, Real hdx) {
  Cloud3 c;
  c.p = unit_cloud<3>(n, jitter, periodic, hdx, 19);
  Kernel W(s.kernel, 3);
  c.nl.build(testing::unit_box<3>(periodic), c.p.x, c.p.h, W.kappa(), 0.0);
  compute_shape_functions<3>(c.p.x, c.p.volume, c.p.h, c.nl, W, s, c.sf);
  return c;
}

// A polynomial of total degree p in x, y, z with every monomial present, and its gradient.
Real poly(int p, const Vec<3>& v) {
  const Real x = v[0], y = v[1], z = v[2];
  Real f = 0.7;
  if (p >= 1) f += 1.3 * x - 0.4 * y + 0.9 * z;
  if (p >= 2)
    f += 0.9 * x * x - 1.1 * x * y + 0.5 * y * y + 0.6 * x * z - 0.7 * y * z + 1.2 * z * z;
  if (p >= 3)
    f += 0.6 * x * x * x - 0.8 * x * x * y + 0.3 * x * y * y - 1.2 * y * y * y + 0.4 * x * x * z -
         0.5 * y * y * z + 0.9 * x * y * z + 0.2 * x * z * z - 0.3 * y * z * z + 0.8 * z * z * z;
  return f;
}
Vec<3> poly_grad(int p, const Vec<3>& v) {
  const Real x = v[0], y = v[1], z = v[2];
  Vec<3> g = Vec<3>::Zero();
  if (p >= 1) g += Vec<3>(1.3, -0.4, 0.9);
  if (p >= 2)
    g += Vec<3>(1.8 * x - 1.1 * y + 0.6 * z, -1.1 * x + 1.0 * y - 0.7 * z,
                0.6 * x - 0.7 * y + 2.4 * z);
  if (p >= 3)
    g += Vec<3>(1.8 * x * x - 1.6 * x * y + 0.3 * y * y + 0.8 * x * z + 0.9 * y * z + 0.2 * z * z,
                -0.8 * x * x + 0.6 * x * y - 3.6 * y * y - 1.0 * y * z + 0.9 * x * z - 0.3 * z * z,
                0.4 * x * x - 0.5 * y * y + 0.9 * x * y + 0.4 * x * z - 0.6 * y * z + 2.4 * z * z);
  return g;
}

}  // namespace

TEST_CASE("3D partition of unity and nullity on lattices, jittered clouds and truncated supports",
          "[mls3d]") {
  for (int degree : {0, 1, 2, 3})
    for (Real jitter : {0.0, 0.3})
      for (bool periodic : {true, false}) {
        ApproxSettings s;
        s.degree = degree;
        s.gradient = degree == 0 ? GradientStrategy::shepard : GradientStrategy::mls;
        auto c = make(degree == 3 ? 9 : 8, jitter, periodic, s, h_over_dx_for(degree));
        Real pu = 0, pn = 0;
        for (Index i = 0; i < c.p.size(); ++i) {
          Real sum = 0;
          Vec<3> g = Vec<3>::Zero();
          for (Index k = c.nl.begin(i); k < c.nl.end(i); ++k) {
            sum += c.sf.value[k];
            g += c.sf.grad.col(k);
          }
          pu = std::max(pu, std::abs(sum - 1));
          pn = std::max(pn, g.norm() * c.p.h[i]);  // dimensionless: gradients scale as 1/h
        }
        INFO("degree " << degree << " jitter " << jitter << " periodic " << periodic
                       << ": max |sum N - 1| " << pu << ", max h |sum grad N| " << pn);
        // Rounding: the degree-3 basis has 20 monomials, and its moment matrices at the corners'
        // one-sided supports are the worst conditioned (measured h |sum grad N| 1.6e-12 there).
        const Real tol = degree == 3 ? 1e-11 : 1e-12;
        CHECK(pu < tol);
        CHECK(pn < tol);
      }
}

TEST_CASE("3D MLS reproduces polynomials up to its degree 3, values and gradients", "[mls3d]") {
  // Bounded box: the particles at faces, edges and corners have truncated, one-sided supports.
  for (int degree : {1, 2, 3})
    for (Real jitter : {0.0, 0.3}) {
      ApproxSettings s;
      s.degree = degree;
      auto c = make(degree == 3 ? 9 : 8, jitter, false, s, h_over_dx_for(degree));
      for (int p = 0; p <= degree; ++p) {
        Real ev = 0, eg = 0, sv = 0, sg = 0;
        for (Index i = 0; i < c.p.size(); ++i) {
          Real v = 0;
          Vec<3> g = Vec<3>::Zero();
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
        INFO("basis degree " << degree << " polynomial degree " << p << " jitter " << jitter
                             << ": value error " << ev / sv << ", gradient error "
                             << eg / std::max(sg, 1.0));
        CHECK(ev / sv < 1e-10);
        CHECK(eg / std::max(sg, 1.0) < 1e-10);
      }
    }
}

TEST_CASE("3D MLS does not reproduce the next degree (the tests above can fail)", "[mls3d]") {
  for (int degree : {1, 2}) {
    ApproxSettings s;
    s.degree = degree;
    auto c = make(8, 0.3, false, s, h_over_dx_for(degree));
    Real eg = 0;
    for (Index i = 0; i < c.p.size(); ++i) {
      Vec<3> g = Vec<3>::Zero();
      for (Index k = c.nl.begin(i); k < c.nl.end(i); ++k)
        g += c.sf.grad.col(k) * poly(degree + 1, c.p.x.col(c.nl.neighbor(k)));
      eg = std::max(eg, (g - poly_grad(degree + 1, c.p.x.col(i))).norm());
    }
    INFO("degree " << degree << ": gradient error on degree " << degree + 1 << " " << eg);
    CHECK(eg > 1e-3);
  }
}

TEST_CASE("kernels are normalised in 3D: 4 pi int r^2 W(r) dr = 1", "[mls3d][kernel]") {
  // Composite 8-point Gauss-Legendre on [0, kappa h] in 400 pieces: converged far below the
  // tolerance for these piecewise polynomials (and the truncated Gaussian).
  const Real xg[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                      0.9602898564975363};
  const Real wg[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                      0.1012285362903763};
  for (auto t : {KernelType::wendland_c2, KernelType::wendland_c4, KernelType::quintic_spline,
                 KernelType::gaussian}) {
    const Kernel W(t, 3);
    for (Real h : {0.3, 1.7}) {
      const Real R = W.kappa() * h;
      const int pieces = 400;
      const Real dr = R / pieces;
      Real sum = 0;
      for (int a = 0; a < pieces; ++a) {
        const Real mid = (a + 0.5) * dr;
        for (int g = 0; g < 4; ++g)
          for (Real sgn : {-1.0, 1.0}) {
            const Real r = mid + sgn * 0.5 * dr * xg[g];
            sum += 0.5 * dr * wg[g] * 4 * M_PI * r * r * W.value(r, h);
          }
      }
      INFO(to_string(t) << " h " << h << ": integral " << sum);
      CHECK(std::abs(sum - 1) < 1e-10);
    }
  }
}
