#include <catch2/catch.hpp>

#include <vector>

#include "random_states.hpp"
#include "riemann/reconstruction.hpp"

using namespace mlsale;
using mlsale::testing::RandomStates;

namespace {
constexpr int Dim = 2;
constexpr int N = Euler<Dim>::nvar;
using Prim = Euler<Dim>::Primitive;
using Grad = Gradients<N, Dim>;
using Hess = Hessians<N, Dim>;

Hess zero_hessians() {
  Hess H;
  for (auto& h : H) h.setZero();
  return H;
}

// A scattered cloud around x_i = 0: neighbours in the unit disc.
std::vector<Vec<Dim>> cloud(RandomStates& rs, int count) {
  std::vector<Vec<Dim>> xs;
  while (static_cast<int>(xs.size()) < count) {
    const Vec<Dim> x = rs.vector<Dim>(-1.0, 1.0);
    if (x.norm() < 1.0 && x.norm() > 0.05) xs.push_back(x);
  }
  return xs;
}
}  // namespace

TEST_CASE("reconstruction and limiter names", "[reconstruction]") {
  for (auto r : {Reconstruction::first_order, Reconstruction::linear, Reconstruction::quadratic})
    CHECK(reconstruction_from_string(to_string(r)) == r);
  for (auto l : {Limiter::none, Limiter::barth_jespersen, Limiter::venkatakrishnan})
    CHECK(limiter_from_string(to_string(l)) == l);
  CHECK_THROWS_WITH(reconstruction_from_string("cubic"),
                    Catch::Contains("first_order, linear, quadratic"));
  CHECK_THROWS_WITH(limiter_from_string("minmod"),
                    Catch::Contains("none, barth_jespersen, venkatakrishnan"));
}

TEST_CASE("linear and quadratic extrapolation are exact for their polynomials",
          "[reconstruction]") {
  RandomStates rs(21);
  const Values<N> q0 = (Values<N>() << 1.0, 0.3, -0.2, 2.0).finished();
  Grad g;
  g.setRandom();
  Hess H;
  for (auto& h : H) {
    h.setRandom();
    h = 0.5 * (h + h.transpose()).eval();
  }
  for (int t = 0; t < 20; ++t) {
    const Vec<Dim> dx = rs.vector<Dim>(-0.5, 0.5);
    Values<N> lin = q0 + g * dx, quad = lin;
    for (int k = 0; k < N; ++k) quad(k) += 0.5 * dx.dot(H[k] * dx);
    CHECK((q0 + linear_increment<N, Dim>(g, dx) - lin).norm() < 1e-14);
    CHECK((q0 + quadratic_increment<N, Dim>(g, H, dx) - quad).norm() < 1e-14);
    CHECK(increment<N, Dim>(Reconstruction::first_order, g, H, dx).norm() == 0.0);
    CHECK(increment<N, Dim>(Reconstruction::linear, g, H, dx) == linear_increment<N, Dim>(g, dx));
    CHECK(increment<N, Dim>(Reconstruction::quadratic, g, H, dx) ==
          quadratic_increment<N, Dim>(g, H, dx));
  }
}

TEST_CASE("Barth-Jespersen keeps midpoint values within the neighbour range",
          "[reconstruction][limiter]") {
  RandomStates rs(22);
  for (int trial = 0; trial < 200; ++trial) {
    const auto xs = cloud(rs, 12);
    // Rough data: random values, a random (too steep) gradient.
    const Real qi = rs.uniform(-1.0, 1.0);
    std::vector<Real> qj;
    for (std::size_t j = 0; j < xs.size(); ++j) qj.push_back(rs.uniform(-1.0, 1.0));
    const Vec<Dim> grad = rs.vector<Dim>(-5.0, 5.0);
    Real qmin = qi, qmax = qi;
    for (Real v : qj) qmin = std::min(qmin, v), qmax = std::max(qmax, v);
    for (Limiter lim : {Limiter::barth_jespersen, Limiter::venkatakrishnan}) {
      Real phi = 1.0;
      for (const auto& x : xs)
        phi = std::min(phi, limiter_factor(lim, qi, qmin, qmax, grad.dot(0.5 * x), 0.0));
      CHECK(phi >= 0.0);
      CHECK(phi <= 1.0);
      for (const auto& x : xs) {
        const Real qm = qi + phi * grad.dot(0.5 * x);
        CHECK(qm <= qmax + 1e-14);
        CHECK(qm >= qmin - 1e-14);
      }
    }
  }
}

TEST_CASE("limiters leave linear data alone", "[reconstruction][limiter]") {
  RandomStates rs(23);
  for (int trial = 0; trial < 100; ++trial) {
    const auto xs = cloud(rs, 10);
    const Vec<Dim> grad = rs.vector<Dim>(-3.0, 3.0);
    const Real qi = rs.uniform(-1.0, 1.0);
    Real qmin = qi, qmax = qi;
    for (const auto& x : xs) {
      qmin = std::min(qmin, qi + grad.dot(x));
      qmax = std::max(qmax, qi + grad.dot(x));
    }
    // The exact midpoint value lies between q_i and q_j: Barth–Jespersen gives exactly 1.
    Real phi_bj = 1.0, phi_vk = 1.0;
    for (const auto& x : xs) {
      const Real d = grad.dot(0.5 * x);
      phi_bj = std::min(phi_bj, barth_jespersen_factor(qi, qmin, qmax, d));
      phi_vk = std::min(phi_vk, venkatakrishnan_factor(qi, qmin, qmax, d, 0.0));
    }
    CHECK(phi_bj == 1.0);
    // Venkatakrishnan's smooth function is < 1 even here (Δ₊ = 2Δ₋ for the farthest
    // neighbour gives exactly 1; closer ones less) but stays well away from clipping.
    CHECK(phi_vk >= 0.7);
  }
  // Uniform data with rounding-level gradients: no limiting.
  CHECK(barth_jespersen_factor(1.0, 1.0, 1.0, 1e-17) == 1.0);
  CHECK(venkatakrishnan_factor(1.0, 1.0, 1.0, -1e-17, 0.0) == 1.0);
}

TEST_CASE("Venkatakrishnan limiter: shape and threshold", "[reconstruction][limiter]") {
  // y = Δ₊/Δ₋ = 1: φ = 3/4 without threshold; → 1 for large ε.
  CHECK(venkatakrishnan_factor(0.0, -1.0, 1.0, 1.0, 0.0) == Approx(0.75));
  CHECK(venkatakrishnan_factor(0.0, -1.0, 1.0, 1.0, 1e6) == Approx(1.0).epsilon(1e-5));
  // Local extremum (Δ₊ = 0): clipped to 0 without threshold, like Barth–Jespersen.
  CHECK(venkatakrishnan_factor(1.0, -1.0, 1.0, 0.5, 0.0) == 0.0);
  CHECK(barth_jespersen_factor(1.0, -1.0, 1.0, 0.5) == 0.0);
  // Never above 1 (the raw function peaks at ≈1.06 near y = 1 + √3).
  for (Real y = 0.0; y < 20.0; y += 0.01)
    CHECK(venkatakrishnan_factor(0.0, -1.0, y, 1.0, 0.0) <= 1.0);
  CHECK(venkatakrishnan_eps2(0.5, 0.2) == Approx(1e-3));
  CHECK(limiter_factor(Limiter::none, 0.0, 0.0, 0.0, 5.0) == 1.0);
  // Vector form applies the scalar one per variable.
  const Values<2> qi(0.0, 1.0), lo(-1.0, 0.0), hi(1.0, 1.0), d(2.0, -2.0);
  const Values<2> phi = limiter_factor<2>(Limiter::barth_jespersen, qi, lo, hi, d);
  CHECK(phi(0) == Approx(0.5));
  CHECK(phi(1) == Approx(0.5));
}

TEST_CASE("pair reconstruction falls back to first order where positivity fails",
          "[reconstruction]") {
  const Prim qi = Euler<Dim>::primitive(1.0, Vec<Dim>(0.1, 0.0), 1.0);
  const Prim qj = Euler<Dim>::primitive(0.5, Vec<Dim>(0.0, 0.2), 0.4);
  const Hess H0 = zero_hessians();
  const Prim one = Prim::Ones();
  const Vec<Dim> xi(0.0, 0.0), xj(1.0, 0.0), xm = 0.5 * (xi + xj);
  Grad gi = Grad::Zero(), gj = Grad::Zero();
  gi(0, 0) = -0.5;  // ρ: 1.0 → 0.75 at the midpoint
  gj(3, 0) = 0.2;   // p: 0.4 → 0.3 at the midpoint
  Prim qL, qR;
  CHECK_FALSE(reconstruct_pair<Dim>(Reconstruction::linear, qi, gi, H0, one, xm - xi, qj, gj, H0,
                                    one, xm - xj, qL, qR));
  CHECK(qL(0) == Approx(0.75));
  CHECK(qR(3) == Approx(0.3));
  // Limited: half the increment.
  CHECK_FALSE(reconstruct_pair<Dim>(Reconstruction::linear, qi, gi, H0, Prim(0.5 * one), xm - xi,
                                    qj, gj, H0, one, xm - xj, qL, qR));
  CHECK(qL(0) == Approx(0.875));
  // First order ignores the gradients.
  CHECK_FALSE(reconstruct_pair<Dim>(Reconstruction::first_order, qi, gi, H0, one, xm - xi, qj, gj,
                                    H0, one, xm - xj, qL, qR));
  CHECK(qL == qi);
  CHECK(qR == qj);
  // A gradient steep enough to make the pressure at the midpoint negative: both sides revert.
  gj(3, 0) = 1.0;  // p: 0.4 − 0.5 < 0
  CHECK(reconstruct_pair<Dim>(Reconstruction::linear, qi, gi, H0, one, xm - xi, qj, gj, H0, one,
                              xm - xj, qL, qR));
  CHECK(qL == qi);
  CHECK(qR == qj);
  // Quadratic: the Hessian term can break positivity on its own.
  Hess Hi = zero_hessians();
  Hi[0](0, 0) = -10.0;  // ρ: 1.0 + ½(−10)(0.25) < 0
  CHECK(reconstruct_pair<Dim>(Reconstruction::quadratic, qi, Grad::Zero(), Hi, one, xm - xi, qj,
                              Grad::Zero(), H0, one, xm - xj, qL, qR));
  CHECK(qL == qi);
  Hi[0](0, 0) = -1.0;  // ρ: 1.0 − 0.125
  CHECK_FALSE(reconstruct_pair<Dim>(Reconstruction::quadratic, qi, Grad::Zero(), Hi, one, xm - xi,
                                    qj, Grad::Zero(), H0, one, xm - xj, qL, qR));
  CHECK(qL(0) == Approx(0.875));
}
