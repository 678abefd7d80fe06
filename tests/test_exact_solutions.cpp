// The exact solutions of lib/analysis/ that the drivers compare against, checked against the
// equations they claim to solve (finite differences in space and time), their boundary and
// initial conditions, independent closed forms (error-function images, the early-time limit),
// and, for the series, against sums without truncation. Also the drivers' physics preamble.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "analysis/beltrami.hpp"
#include "analysis/couette_startup.hpp"
#include "analysis/duct_startup.hpp"
#include "analysis/mls_test_function.hpp"
#include "analysis/poiseuille_startup.hpp"
#include "analysis/shear_wave.hpp"
#include "analysis/shock_tube.hpp"
#include "analysis/taylor_green.hpp"
#include "core/errors.hpp"
#include "driver/driver.hpp"
#include "driver/flow_physics_params.hpp"

using namespace mlsale;

namespace {

std::vector<Vec<2>> random_points(int n, Real lo, Real hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<Real> d(lo, hi);
  std::vector<Vec<2>> pts;
  for (int i = 0; i < n; ++i) pts.emplace_back(d(rng), d(rng));
  return pts;
}

Vec<2> unit(int k) { return k == 0 ? Vec<2>(1.0, 0.0) : Vec<2>(0.0, 1.0); }

// Root mean square of |u| over the unit square by the midpoint rule on n x n points (exact for
// trigonometric polynomials of degree below n).
template <class Field>
Real rms_on_unit_square(const Field& u, int n) {
  Real s = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) s += u(Vec<2>((i + 0.5) / n, (j + 0.5) / n)).squaredNorm();
  return std::sqrt(s / (n * n));
}

// Couette series summed in long double with every one of n_terms terms (no cut-off).
Real couette_reference(Real y, Real t, Real nu, Real H, Real U, int n_terms) {
  const long double pi = 3.141592653589793238462643383279502884L;
  long double u = y / H;
  for (int n = 1; n <= n_terms; ++n)
    u += 2.0L * (n % 2 ? -1 : 1) / (n * pi) * std::sin(n * pi * y / H) *
         std::exp(-static_cast<long double>(n) * n * pi * pi * nu * t / (H * H));
  return static_cast<Real>(U * u);
}

Real poiseuille_reference(Real y, Real t, Real nu, Real H, Real f, int n_terms) {
  const long double pi = 3.141592653589793238462643383279502884L;
  long double u = f / (2.0L * nu) * y * (H - y);
  for (int n = 1; n <= n_terms; n += 2)
    u -= 4.0L * f * H * H / (nu * std::pow(pi * n, 3)) * std::sin(n * pi * y / H) *
         std::exp(-static_cast<long double>(n) * n * pi * pi * nu * t / (H * H));
  return static_cast<Real>(u);
}

}  // namespace

TEST_CASE("Taylor-Green: divergence-free and solves the incompressible momentum equation") {
  TaylorGreenVortex<2> tg;
  tg.re = 10;  // viscous term as large as the others
  tg.speed = 1.5;
  tg.length = 2;
  tg.density = 1.3;
  tg.p0 = 7;
  const Real nu = tg.speed * tg.length / tg.re, k = tg.wavenumber();
  const Real h = 1e-4 * tg.length, dt = 1e-5;
  const Real scale = k * tg.speed * tg.speed;  // size of (u.grad)u and grad p / rho
  for (const Real t : {0.0, 0.05, 0.3})
    for (const Vec<2>& x : random_points(20, 0.0, tg.length, 7)) {
      auto u = [&](const Vec<2>& y, Real s) { return tg.velocity(y, s); };
      Mat<2> G;  // G(a, d) = d u_a / d x_d
      Vec<2> lap = Vec<2>::Zero(), grad_p;
      for (int d = 0; d < 2; ++d) {
        const Vec<2> e = h * unit(d);
        G.col(d) = (u(x + e, t) - u(x - e, t)) / (2 * h);
        lap += (u(x + e, t) - 2 * u(x, t) + u(x - e, t)) / (h * h);
        grad_p[d] = (tg.pressure(x + e, t) - tg.pressure(x - e, t)) / (2 * h);
      }
      CHECK(std::abs(G.trace()) < 1e-7 * scale);
      const Vec<2> u_t = (u(x, t + dt) - u(x, t - dt)) / (2 * dt);
      const Vec<2> residual = u_t + G * u(x, t) + grad_p / tg.density - nu * lap;
      CHECK(residual.norm() < 1e-6 * scale);
    }
  SECTION("the RMS velocity is U F(t) / sqrt(2) and the mean pressure p0") {
    TaylorGreenVortex<2> unit_box;
    unit_box.re = 50;
    for (const Real t : {0.0, 0.7}) {
      const Real rms =
          rms_on_unit_square([&](const Vec<2>& y) { return unit_box.velocity(y, t); }, 16);
      CHECK(unit_box.velocity_rms(t) == Approx(rms).epsilon(1e-13));
      CHECK(unit_box.velocity_rms(t) ==
            Approx(std::exp(-8 * M_PI * M_PI * t / unit_box.re) / std::sqrt(2.0)).epsilon(1e-14));
    }
    Real mean_p = 0;
    for (int i = 0; i < 16; ++i)
      for (int j = 0; j < 16; ++j)
        mean_p += unit_box.pressure(Vec<2>((i + 0.5) / 16, (j + 0.5) / 16), 0.2) / 256;
    CHECK(mean_p == Approx(unit_box.p0).epsilon(1e-14));
  }
}

TEST_CASE("Taylor-Green in 3D is the 2D vortex extruded along z") {
  TaylorGreenVortex<2> tg2;
  TaylorGreenVortex<3> tg3;
  tg2.re = tg3.re = 40;
  for (const Vec<2>& x : random_points(10, 0.0, 1.0, 3))
    for (const Real z : {0.0, 0.37, 0.9}) {
      const auto q2 = tg2.primitive(x, 0.1);
      const auto q3 = tg3.primitive(Vec<3>(x[0], x[1], z), 0.1);
      CHECK(q3[0] == q2[0]);
      CHECK(q3[1] == q2[1]);
      CHECK(q3[2] == q2[2]);
      CHECK(q3[3] == 0.0);
      CHECK(q3[4] == q2[3]);
    }
}

TEST_CASE("Beltrami (ABC) flow: divergence-free, curl eigenfunction, solves incompressible NS") {
  BeltramiFlow bf;
  bf.re = 5;  // viscous term as large as the others
  bf.a = 1.1;
  bf.b = 0.7;
  bf.c = -0.4;
  bf.speed = 1.3;
  bf.length = 1.7;
  bf.density = 1.2;
  bf.p0 = 9;
  const Real nu = bf.viscosity(), k = bf.wavenumber();
  const Real h = 1e-4 * bf.length, dt = 1e-5;
  const Real scale = k * bf.speed * bf.speed;  // size of (u.grad)u and grad p / rho
  std::mt19937 rng(5);
  std::uniform_real_distribution<Real> d(0.0, bf.length);
  for (const Real t : {0.0, 0.02, 0.1})
    for (int n = 0; n < 20; ++n) {
      const Vec<3> x(d(rng), d(rng), d(rng));
      auto u = [&](const Vec<3>& y, Real s) { return bf.velocity(y, s); };
      Mat<3> G;  // G(a, d) = d u_a / d x_d
      Vec<3> lap = Vec<3>::Zero(), grad_p;
      for (int dd = 0; dd < 3; ++dd) {
        const Vec<3> e = h * Vec<3>::Unit(dd);
        G.col(dd) = (u(x + e, t) - u(x - e, t)) / (2 * h);
        lap += (u(x + e, t) - 2 * u(x, t) + u(x - e, t)) / (h * h);
        grad_p[dd] = (bf.pressure(x + e, t) - bf.pressure(x - e, t)) / (2 * h);
      }
      CHECK(std::abs(G.trace()) < 1e-7 * scale);
      // Beltrami: curl u = k u, so u x omega = 0
      const Vec<3> curl(G(2, 1) - G(1, 2), G(0, 2) - G(2, 0), G(1, 0) - G(0, 1));
      CHECK((curl - k * u(x, t)).norm() < 1e-6 * scale);
      const Vec<3> u_t = (u(x, t + dt) - u(x, t - dt)) / (2 * dt);
      const Vec<3> residual = u_t + G * u(x, t) + grad_p / bf.density - nu * lap;
      CHECK(residual.norm() < 1e-6 * scale);
    }
  SECTION("the RMS velocity is U F(t) sqrt(A^2 + B^2 + C^2), F decays at nu k^2") {
    BeltramiFlow unit_box;
    unit_box.re = 10;
    unit_box.a = 0.5;
    unit_box.b = 2;
    const int n = 12;
    for (const Real t : {0.0, 0.3}) {
      Real s = 0;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
          for (int l = 0; l < n; ++l)
            s += unit_box.velocity(Vec<3>((i + 0.5) / n, (j + 0.5) / n, (l + 0.5) / n), t)
                     .squaredNorm();
      CHECK(unit_box.velocity_rms(t) == Approx(std::sqrt(s / (n * n * n))).epsilon(1e-13));
    }
    CHECK(unit_box.decay(unit_box.efolding_time()) == Approx(std::exp(-1.0)).epsilon(1e-14));
    CHECK(unit_box.efolding_time() == Approx(10 / (4 * M_PI * M_PI)).epsilon(1e-14));
  }
}

TEST_CASE("Shear wave: solves v_t = nu v_xx and decays at nu k^2") {
  ShearWave<2> w;
  w.amplitude = 0.8;
  w.nu = 0.03;
  w.length = 1.5;
  const Real k = w.wavenumber(), h = 1e-4, dt = 1e-5;
  for (const Vec<2>& x : random_points(20, 0.0, w.length, 11)) {
    const Real t = 0.4;
    auto v = [&](Real xx, Real s) { return w.velocity(Vec<2>(xx, x[1]), s)[1]; };
    const Real v_t = (v(x[0], t + dt) - v(x[0], t - dt)) / (2 * dt);
    const Real v_xx = (v(x[0] + h, t) - 2 * v(x[0], t) + v(x[0] - h, t)) / (h * h);
    CHECK(std::abs(v_t - w.nu * v_xx) < 1e-6 * w.nu * k * k * w.amplitude);
    CHECK(w.velocity(x, t)[0] == 0.0);
    CHECK(w.velocity(x, t)[1] == w.velocity(x + Vec<2>(0.0, 0.3), t)[1]);  // no y dependence
  }
  const Real t1 = 0.2, t2 = 1.1;
  CHECK(std::log(w.velocity_rms(t1) / w.velocity_rms(t2)) / (t2 - t1) ==
        Approx(w.nu * k * k).epsilon(1e-12));
  ShearWave<2> unit_box;
  unit_box.nu = 0.05;
  const Real rms =
      rms_on_unit_square([&](const Vec<2>& y) { return unit_box.velocity(y, 0.3); }, 16);
  CHECK(unit_box.velocity_rms(0.3) == Approx(rms).epsilon(1e-13));
}

TEST_CASE("Couette start-up: heat equation, walls, error-function images, steady limit") {
  CouetteStartup<2> c;
  c.nu = 0.05;
  c.height = 2;
  c.wall_speed = 3;
  const Real H = c.height, U = c.wall_speed, tau = c.diffusion_time();
  CHECK(tau == Approx(H * H / c.nu));
  for (const Real s : {1e-3, 1e-2, 0.1, 1.0}) {  // t in diffusion times
    const Real t = s * tau;
    CHECK(c.velocity(0.0, t) == 0.0);
    CHECK(std::abs(c.velocity(H, t) - U) < 1e-13 * U);
    const Real h = 1e-4 * H, dt = 1e-4 * t;
    for (const Real y : {0.1 * H, 0.5 * H, 0.93 * H, 0.99 * H}) {
      const Real u_t = (c.velocity(y, t + dt) - c.velocity(y, t - dt)) / (2 * dt);
      const Real u_yy =
          (c.velocity(y + h, t) - 2 * c.velocity(y, t) + c.velocity(y - h, t)) / (h * h);
      const Real size = U / t + c.nu * U / (H * H);  // bounds |u_t| near the moving wall
      CHECK(std::abs(u_t - c.nu * u_yy) < 1e-5 * size);
    }
  }
  SECTION("early times: the error-function images of the moving wall") {
    // u = U sum_m [erfc(((2m+1)H - y) / (2 sqrt(nu t))) - erfc(((2m+1)H + y) / (2 sqrt(nu t)))]
    for (const Real s : {1e-3, 1e-2}) {
      const Real t = s * tau, w = 2 * std::sqrt(c.nu * t);
      for (const Real y : {0.5 * H, 0.8 * H, 0.95 * H, 0.99 * H}) {
        Real u = 0;
        for (int m = 0; m < 5; ++m)
          u += U * (std::erfc(((2 * m + 1) * H - y) / w) - std::erfc(((2 * m + 1) * H + y) / w));
        CHECK(std::abs(c.velocity(y, t) - u) < 1e-13 * U);
      }
    }
  }
  SECTION("rest before the start, the linear profile at late times") {
    CHECK(c.velocity(0.7 * H, 0.0) == 0.0);
    CHECK(c.velocity(0.7 * H, -1.0) == 0.0);
    for (const Real y : {0.2 * H, 0.6 * H})
      CHECK(std::abs(c.velocity(y, 5 * tau) - U * y / H) < 1e-15 * U);
  }
  SECTION("the truncated series equals the full sum") {
    for (const Real s : {1e-4, 1e-3, 1e-2, 0.1})
      for (const Real y : {0.05 * H, 0.5 * H, 0.97 * H})
        CHECK(std::abs(c.velocity(y, s * tau) - couette_reference(y, s * tau, c.nu, H, U, 20000)) <
              1e-13 * U);
  }
  SECTION("the profile is read along the wall-normal axis; in 3D walls normal to z") {
    const auto q = c.primitive(Vec<2>(0.3, 0.6 * H), 0.1 * tau);
    CHECK(q[1] == c.velocity(0.6 * H, 0.1 * tau));
    CHECK(q[2] == 0.0);
    CouetteStartup<3> c3;
    c3.nu = c.nu;
    c3.height = H;
    c3.wall_speed = U;
    const auto q3 = c3.primitive(Vec<3>(0.3, 0.1, 0.6 * H), 0.1 * tau);
    CHECK(q3[1] == q[1]);
    CHECK(q3[2] == 0.0);
    CHECK(q3[3] == 0.0);
  }
}

TEST_CASE("Poiseuille start-up: forced heat equation, walls, early and steady limits") {
  PoiseuilleStartup<2> c;
  c.nu = 0.02;
  c.height = 1.5;
  c.centreline_speed = 2;
  const Real H = c.height, U = c.centreline_speed, f = c.body_force(), tau = c.diffusion_time();
  CHECK(f == Approx(8 * c.nu * U / (H * H)));
  for (const Real s : {1e-3, 1e-2, 0.1, 1.0}) {
    const Real t = s * tau;
    CHECK(std::abs(c.velocity(0.0, t)) < 1e-14 * U);
    CHECK(std::abs(c.velocity(H, t)) < 1e-13 * U);
    const Real h = 1e-4 * H, dt = 1e-4 * t;
    for (const Real y : {0.01 * H, 0.1 * H, 0.5 * H, 0.8 * H}) {
      const Real u_t = (c.velocity(y, t + dt) - c.velocity(y, t - dt)) / (2 * dt);
      const Real u_yy =
          (c.velocity(y + h, t) - 2 * c.velocity(y, t) + c.velocity(y - h, t)) / (h * h);
      CHECK(std::abs(u_t - c.nu * u_yy - f) < 1e-5 * f);
    }
  }
  // Far from the walls the fluid first accelerates uniformly: u = f t while the wall layers,
  // of width ~sqrt(nu t), have not reached it (erfc(25) ~ 1e-273 at the centre here).
  const Real t_early = 1e-4 * tau;
  CHECK(std::abs(c.velocity(0.5 * H, t_early) - f * t_early) < 1e-12 * U);
  CHECK(std::abs(c.velocity(0.5 * H, 5 * tau) - U) < 1e-14 * U);  // steady centreline speed
  CHECK(std::abs(c.velocity(0.25 * H, 5 * tau) - 0.75 * U) < 1e-14 * U);
  CHECK(c.velocity(0.5 * H, 0.0) == 0.0);
  for (const Real s : {1e-4, 1e-3, 1e-2, 0.1})
    for (const Real y : {0.05 * H, 0.5 * H, 0.97 * H})
      CHECK(std::abs(c.velocity(y, s * tau) - poiseuille_reference(y, s * tau, c.nu, H, f, 20001)) <
            1e-13 * U);
}

TEST_CASE(
    "square-duct start-up: flow-rate constant, heat equation, walls, early and steady limits") {
  // Published constants of the steady square duct: u_max = 0.07367 f H^2 / nu and Fanning
  // f Re = 14.22708 (Shah & London 1978, hydraulic diameter H), i.e. Q = f H^4 / (2 nu 14.22708).
  CHECK(DuctStartup::centreline_coefficient() == Approx(0.07367).epsilon(1e-4));
  CHECK(1 / (2 * DuctStartup::flow_rate_coefficient()) == Approx(14.22708).epsilon(1e-6));
  DuctStartup c;
  c.nu = 0.03;
  c.height = 1.5;
  c.centreline_speed = 2;
  const Real H = c.height, U = c.centreline_speed, f = c.body_force(), tau = c.diffusion_time();
  CHECK(c.steady_velocity(0, 0) == Approx(U).epsilon(1e-14));
  CHECK(std::abs(c.velocity(0, 0, 10 * tau) - U) < 1e-13 * U);
  // The steady series is symmetric under y <-> z and y -> -y although it is summed along one
  // coordinate: the two orientations agree.
  for (const Real y : {-0.49 * H, -0.3 * H, 0.05 * H, 0.4 * H})
    for (const Real z : {-0.45 * H, -0.1 * H, 0.2 * H, 0.499 * H}) {
      CHECK(std::abs(c.steady_velocity(y, z) - c.steady_velocity(z, y)) < 1e-13 * U);
      CHECK(std::abs(c.steady_velocity(y, z) - c.steady_velocity(-y, z)) < 1e-13 * U);
    }
  for (const Real s : {1e-3, 1e-2, 0.1, 1.0}) {
    const Real t = s * tau;
    for (const Real w : {-0.5 * H, 0.5 * H})
      for (const Real v : {-0.3 * H, 0.0, 0.45 * H}) {
        CHECK(std::abs(c.velocity(w, v, t)) < 1e-12 * U);
        CHECK(std::abs(c.velocity(v, w, t)) < 1e-12 * U);
      }
    const Real h = 1e-3 * H, dt = 1e-4 * t;
    for (const Real y : {-0.45 * H, 0.0, 0.3 * H})
      for (const Real z : {-0.2 * H, 0.1 * H, 0.47 * H}) {
        auto u = [&](Real a, Real b, Real tt) { return c.velocity(a, b, tt); };
        const Real u_t = (u(y, z, t + dt) - u(y, z, t - dt)) / (2 * dt);
        const Real lap =
            (u(y + h, z, t) + u(y - h, z, t) + u(y, z + h, t) + u(y, z - h, t) - 4 * u(y, z, t)) /
            (h * h);
        INFO("t / tau " << s << " at (" << y << ", " << z << "): residual "
                        << (u_t - c.nu * lap - f) / f);
        CHECK(std::abs(u_t - c.nu * lap - f) < 1e-4 * f);
      }
  }
  // The double series against the steady single series: at early times the core accelerates
  // uniformly, u = f t, which holds only if the transient cancels u_s there to rounding.
  const Real t_early = 1e-4 * tau;
  for (const Real y : {0.0, 0.2 * H})
    CHECK(std::abs(c.velocity(y, -0.1 * H, t_early) - f * t_early) < 1e-12 * U);
  CHECK(c.velocity(0, 0, 0.0) == 0.0);
  // The flow rate is the section integral of the velocity (Gauss-Legendre 2 x 2 per cell).
  for (const Real s : {0.02, 0.1, 0.5, 5.0}) {
    const int n = 60;
    const Real g = 0.5 / std::sqrt(3.0), d = H / n;
    Real q = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (const Real a : {-g, g})
          for (const Real b : {-g, g})
            q += 0.25 * d * d *
                 c.velocity(-0.5 * H + (i + 0.5 + a) * d, -0.5 * H + (j + 0.5 + b) * d, s * tau);
    INFO("t / tau " << s << ": quadrature " << q << ", series " << c.flow_rate(s * tau));
    CHECK(q == Approx(c.flow_rate(s * tau)).epsilon(1e-7));
  }
  CHECK(c.flow_rate(10 * tau) ==
        Approx(DuctStartup::flow_rate_coefficient() * f * std::pow(H, 4) / c.nu).epsilon(1e-14));
}

TEST_CASE("Sod shock tube: initial states, undisturbed ends, conservation of the exact solution") {
  const ShockTube<2> tube = ShockTube<2>::sod();
  CHECK(tube.gamma() == 1.4);
  const auto left = tube.primitive(Vec<2>(0.2, 0.01), 0.0);
  const auto right = tube.primitive(Vec<2>(0.7, 0.01), 0.0);
  CHECK((left == Euler<2>::primitive(1.0, Vec<2>::Zero(), 1.0)));
  CHECK((right == Euler<2>::primitive(0.125, Vec<2>::Zero(), 0.1)));
  const Real t = 0.2;
  CHECK((tube.primitive(Vec<2>(0.02, 0.0), t) == left));  // the waves stay inside [0.05, 0.95]
  CHECK((tube.primitive(Vec<2>(0.98, 0.0), t) == right));
  // Mass and energy are conserved and the momentum grows by (p_L - p_R) t, the pressure
  // difference at the undisturbed ends (midpoint rule: O(dx) at the discontinuities).
  const IdealGas gas(1.4);
  const int n = 100000;
  Real mass = 0, momentum = 0, energy = 0;
  for (int i = 0; i < n; ++i) {
    const auto U = Euler<2>::to_conserved(tube.primitive(Vec<2>((i + 0.5) / n, 0.0), t), gas);
    mass += U[0] / n;
    momentum += U[1] / n;
    energy += U[3] / n;
    CHECK(U[2] == 0.0);
  }
  CHECK(std::abs(mass - 0.5 * (1.0 + 0.125)) < 2e-5);
  CHECK(std::abs(momentum - t * (1.0 - 0.1)) < 2e-5);
  CHECK(std::abs(energy - 0.5 * (1.0 + 0.1) / 0.4) < 2e-5);
  const ShockTube<3> tube3 = ShockTube<3>::sod();
  const auto q3 = tube3.primitive(Vec<3>(0.6, 0.1, 0.2), t);
  const auto q2 = tube.primitive(Vec<2>(0.6, 0.1), t);
  CHECK(q3[0] == q2[0]);
  CHECK(q3[1] == q2[1]);
  CHECK(q3[4] == q2[3]);
}

TEST_CASE("MLS test function: the gradient is the derivative of the value") {
  for (const bool periodic : {false, true}) {
    const MlsTestFunction f{periodic};
    for (const Vec<2>& x : random_points(20, 0.0, 1.0, 5)) {
      const Real h = 1e-5;
      for (int d = 0; d < 2; ++d) {
        const Vec<2> e = h * unit(d);
        CHECK(f.gradient(x)[d] == Approx((f.value(x + e) - f.value(x - e)) / (2 * h)).margin(1e-8));
      }
    }
    if (periodic) CHECK(f.value(Vec<2>(0.1, 0.3)) == Approx(f.value(Vec<2>(1.1, -0.7))));
  }
}

TEST_CASE("Physics preamble: reference state and the keys as declare_viscous_parameters has them") {
  Params p;
  declare_flow_physics_parameters(p, {100.0, "Re", 1e-3, 1e5, 0.1, "Ma", 1e-3, 0.3});
  p.apply_override("re=400");
  p.apply_override("mach=0.2");
  CHECK_THROWS_AS(p.apply_override("mach=0.5"), ConfigError);
  CHECK_THROWS_AS(p.apply_override("re=1e6"), ConfigError);
  const ReferenceFlow ref = reference_flow_from_parameters(p, 2.0, 0.5);
  CHECK(ref.re == 400);
  CHECK(ref.prandtl == 0.72);
  CHECK(ref.viscosity() == Approx(2.0 * 0.5 / 400));
  const IdealGas gas = ref.gas();
  CHECK(gas.sound_speed(ref.density, ref.pressure()) == Approx(ref.speed / ref.mach));
  CHECK(ref.sound_speed() == Approx(10.0));
  CHECK(ref.temperature() == Approx(ref.pressure() / (ref.density * gas.R)));
  const FlowPhysics<2> phys = ref.physics<2>();
  CHECK(phys.gas.gamma == 1.4);
  CHECK(phys.mu == Approx(ref.density * ref.viscosity()));
  CHECK(phys.prandtl == 0.72);
  CHECK(phys.body_force.isZero(0.0));

  // The drivers with the common ranges declare the same three keys through driver.hpp: the
  // defaults of FlowPhysicsKeys must agree with it.
  Params a, b;
  declare_viscous_parameters(a, 3.0, "Re doc", "Ma doc", 1e-2);
  FlowPhysicsKeys keys;
  keys.re = 3.0;
  keys.re_doc = "Re doc";
  keys.mach_doc = "Ma doc";
  declare_flow_physics_parameters(b, keys);
  b.declare_real("check.velocity_rel", 1e-2, "--check: largest relative velocity L2 error", 0.0,
                 1e3);
  CHECK(a.help() == b.help());
}
