// The manufactured Navier–Stokes source against finite differences of independently written
// fluxes: S = dU/dt + div (F - D), with F and D computed plainly from the primitive fields and
// their finite-difference gradients (fourth-order central stencils, h = 1e-3).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <type_traits>

#include "analysis/manufactured.hpp"

using namespace mlsale;

namespace {

// Fourth-order central difference of f(s) at s = 0, evaluated (not an Eigen expression, whose
// temporaries would dangle).
template <class F>
auto d4(F&& f, Real h) {
  using R = std::decay_t<decltype(f(h))>;
  const R r = (-f(2 * h) + 8 * f(h) - 8 * f(-h) + f(-2 * h)) * (1.0 / (12 * h));
  return r;
}

using V4 = Eigen::Matrix<Real, 4, 1>;

}  // namespace

TEST_CASE("manufactured source equals finite differences of the Navier-Stokes fluxes",
          "[manufactured]") {
  const IdealGas gas(1.4);
  const Real mu = 0.1, bulk = 0.5, pr = 0.7, T0 = 8.0;
  const ManufacturedNS2 ms(gas, T0, mu, bulk, pr);
  const Real h = 1e-3, lambda = mu * (bulk - 2.0 / 3.0), k = mu * gas.cp() / pr;
  auto field = [&](int v, Real x, Real y, Real t) { return ms.fields()[v].value(x, y, t); };
  auto conserved = [&](Real x, Real y, Real t) {
    const Real r = field(0, x, y, t), u = field(1, x, y, t), v = field(2, x, y, t);
    const Real T = field(3, x, y, t);
    return V4(r, r * u, r * v, r * (gas.cv() * T + 0.5 * (u * u + v * v)));
  };
  // Total flux F - D in direction a (0: x, 1: y).
  auto flux = [&](int a, Real x, Real y, Real t) {
    const Real r = field(0, x, y, t), u = field(1, x, y, t), v = field(2, x, y, t);
    const Real T = field(3, x, y, t), p = r * gas.R * T;
    const Real E = gas.cv() * T + 0.5 * (u * u + v * v);
    auto gx = [&](int var) { return d4([&](Real s) { return field(var, x + s, y, t); }, h); };
    auto gy = [&](int var) { return d4([&](Real s) { return field(var, x, y + s, t); }, h); };
    const Real ux = gx(1), uy = gy(1), vx = gx(2), vy = gy(2), Tx = gx(3), Ty = gy(3);
    const Real txx = 2 * mu * ux + lambda * (ux + vy), tyy = 2 * mu * vy + lambda * (ux + vy);
    const Real txy = mu * (uy + vx);
    const Real w = a == 0 ? u : v;
    V4 F(r * w, r * u * w, r * v * w, w * (r * E + p));
    F[1 + a] += p;
    const V4 D = a == 0 ? V4(0, txx, txy, txx * u + txy * v + k * Tx)
                        : V4(0, txy, tyy, txy * u + tyy * v + k * Ty);
    return V4(F - D);
  };
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<Real> U01(0, 1);
  Real worst = 0;
  for (int trial = 0; trial < 25; ++trial) {
    const Real x = U01(gen), y = U01(gen), t = U01(gen);
    const V4 fd = d4([&](Real s) { return conserved(x, y, t + s); }, h) +
                  d4([&](Real s) { return flux(0, x + s, y, t); }, h) +
                  d4([&](Real s) { return flux(1, x, y + s, t); }, h);
    V4 S;
    ms.source(Vec<2>(x, y), t, S.data());
    for (int v = 0; v < 4; ++v) {
      const Real scale = 1 + std::abs(fd[v]);
      worst = std::max(worst, std::abs(S[v] - fd[v]) / scale);
      INFO("point (" << x << ", " << y << ", " << t << ") variable " << v << ": formula " << S[v]
                     << ", finite differences " << fd[v]);
      CHECK(std::abs(S[v] - fd[v]) < 1e-6 * scale);
    }
  }
  INFO("largest relative difference " << worst);
  CHECK(worst < 1e-6);
}

TEST_CASE("3D manufactured source equals finite differences of the Navier-Stokes fluxes",
          "[manufactured]") {
  using V5 = Eigen::Matrix<Real, 5, 1>;
  const IdealGas gas(1.4);
  const Real mu = 0.1, bulk = 0.5, pr = 0.7, T0 = 8.0;
  const ManufacturedNS3 ms(gas, T0, mu, bulk, pr);
  const Real h = 1e-3, lambda = mu * (bulk - 2.0 / 3.0), k = mu * gas.cp() / pr;
  auto field = [&](int v, const Vec<3>& x, Real t) { return ms.fields()[v].value(x, t); };
  auto conserved = [&](const Vec<3>& x, Real t) {
    const Real r = field(0, x, t), T = field(4, x, t);
    const Vec<3> u(field(1, x, t), field(2, x, t), field(3, x, t));
    V5 U;
    U << r, r * u, r * (gas.cv() * T + 0.5 * u.squaredNorm());
    return U;
  };
  auto shifted = [](const Vec<3>& x, int a, Real s) {
    Vec<3> y = x;
    y[a] += s;
    return y;
  };
  // Total flux F - D in direction a, from finite-difference gradients of the primitive fields.
  auto flux = [&](int a, const Vec<3>& x, Real t) {
    const Real r = field(0, x, t), T = field(4, x, t), p = r * gas.R * T;
    const Vec<3> u(field(1, x, t), field(2, x, t), field(3, x, t));
    const Real E = gas.cv() * T + 0.5 * u.squaredNorm();
    auto grad = [&](int var, int b) {
      return d4([&](Real s) { return field(var, shifted(x, b, s), t); }, h);
    };
    Mat<3> G;
    for (int i = 0; i < 3; ++i)
      for (int b = 0; b < 3; ++b) G(i, b) = grad(1 + i, b);
    const Mat<3> tau = mu * (G + G.transpose()) + lambda * G.trace() * Mat<3>::Identity();
    V5 F;
    F << r * u[a], r * u[0] * u[a], r * u[1] * u[a], r * u[2] * u[a], u[a] * (r * E + p);
    F[1 + a] += p;
    V5 D;
    D << 0, tau(0, a), tau(1, a), tau(2, a), tau.col(a).dot(u) + k * grad(4, a);
    return V5(F - D);
  };
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<Real> U01(0, 1);
  Real worst = 0;
  for (int trial = 0; trial < 25; ++trial) {
    const Vec<3> x(U01(gen), U01(gen), U01(gen));
    const Real t = U01(gen);
    V5 fd = d4([&](Real s) { return conserved(x, t + s); }, h);
    for (int a = 0; a < 3; ++a) fd += d4([&](Real s) { return flux(a, shifted(x, a, s), t); }, h);
    V5 S;
    ms.source(x, t, S.data());
    for (int v = 0; v < 5; ++v) {
      const Real scale = 1 + std::abs(fd[v]);
      worst = std::max(worst, std::abs(S[v] - fd[v]) / scale);
      INFO("point (" << x.transpose() << ", " << t << ") variable " << v << ": formula " << S[v]
                     << ", finite differences " << fd[v]);
      CHECK(std::abs(S[v] - fd[v]) < 1e-6 * scale);
    }
  }
  INFO("largest relative difference " << worst);
  CHECK(worst < 1e-6);
  // The primitive state: p = rho R T.
  const Vec<3> x(0.3, 0.7, 0.1);
  const auto q = ms.primitive(x, 0.4);
  CHECK(q[4] == Approx(field(0, x, 0.4) * gas.R * field(4, x, 0.4)).epsilon(1e-15));
}
