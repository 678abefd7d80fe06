#include <catch2/catch.hpp>

#include <cmath>

#include "analysis/exact_riemann.hpp"
#include "analysis/isentropic_vortex.hpp"
#include "riemann/riemann.hpp"

using namespace mlsale;
using P1 = Euler<1>::Primitive;

namespace {
P1 prim(Real rho, Real u, Real p) { return P1(rho, u, p); }
}  // namespace

TEST_CASE("exact Riemann solver: Sod (Toro Table 4.3, test 1)", "[analysis][exact_riemann]") {
  const ExactRiemann sod(prim(1.0, 0.0, 1.0), prim(0.125, 0.0, 0.1), 1.4);
  CHECK(sod.p_star() == Approx(0.30313).margin(1e-5));
  CHECK(sod.u_star() == Approx(0.92745).margin(1e-5));
  CHECK(sod.rho_star_left() == Approx(0.42632).margin(1e-5));
  CHECK(sod.rho_star_right() == Approx(0.26557).margin(1e-5));
  // Sampling: undisturbed states, star states either side of the contact.
  CHECK(sod.sample(-2.0) == prim(1.0, 0.0, 1.0));
  CHECK(sod.sample(2.0) == prim(0.125, 0.0, 0.1));
  const P1 l = sod.sample(0.5), r = sod.sample(1.2);
  CHECK(l(0) == Approx(0.42632).margin(1e-5));
  CHECK(r(0) == Approx(0.26557).margin(1e-5));
  CHECK(l(1) == Approx(r(1)));
  CHECK(l(2) == Approx(r(2)));
  // Inside the left fan the solution is continuous and isentropic: p/ρ^γ = p_L/ρ_L^γ.
  const P1 fan = sod.sample(-0.5);
  CHECK(fan(2) / std::pow(fan(0), 1.4) == Approx(1.0).epsilon(1e-12));
  CHECK(fan(0) < 1.0);
  CHECK(fan(0) > 0.42632);
}

TEST_CASE("exact Riemann solver: other Toro Table 4.3 tests", "[analysis][exact_riemann]") {
  // Test 2 (123 problem), test 3 (strong left blast), test 5 (colliding shocks).
  const ExactRiemann t2(prim(1.0, -2.0, 0.4), prim(1.0, 2.0, 0.4), 1.4);
  CHECK(t2.p_star() == Approx(0.00189).margin(1e-5));
  CHECK(t2.u_star() == Approx(0.0).margin(1e-10));
  const ExactRiemann t3(prim(1.0, 0.0, 1000.0), prim(1.0, 0.0, 0.01), 1.4);
  CHECK(t3.p_star() == Approx(460.894).epsilon(1e-5));
  CHECK(t3.u_star() == Approx(19.5975).epsilon(1e-5));
  const ExactRiemann t5(prim(5.99924, 19.5975, 460.894), prim(5.99242, -6.19633, 46.0950), 1.4);
  CHECK(t5.p_star() == Approx(1691.64).epsilon(1e-5));
  CHECK(t5.u_star() == Approx(8.68975).epsilon(1e-5));
}

TEST_CASE("exact Riemann solver: invalid data", "[analysis][exact_riemann]") {
  CHECK_THROWS_AS(ExactRiemann(prim(-1.0, 0.0, 1.0), prim(1.0, 0.0, 1.0), 1.4), ConfigError);
  CHECK_THROWS_AS(ExactRiemann(prim(1.0, 0.0, 1.0), prim(1.0, 0.0, 1.0), 1.0), ConfigError);
  CHECK_THROWS_AS(ExactRiemann(prim(1.0, -10.0, 0.1), prim(1.0, 10.0, 0.1), 1.4), NumericalError);
}

TEST_CASE("Roe with Harten-Hyman fix breaks up an expansion shock", "[riemann][exact_riemann]") {
  using Eq = Euler<1>;
  const IdealGas gas(1.4);
  const Real g = 1.4;
  const Vec<1> n(1.0);
  // A stationary Mach-2 normal shock with its sides swapped: F(U_L) = F(U_R), an entropy-
  // violating expansion shock. Plain Roe keeps it (λ̃_1 = 0, the jump is an exact eigenvector,
  // no dissipation); the true solution is a transonic rarefaction.
  const Real M = 2.0, rho1 = 1.0, p1 = 1.0, u1 = M * std::sqrt(g * p1 / rho1);
  const Real rho2 = rho1 * (g + 1.0) * M * M / ((g - 1.0) * M * M + 2.0);
  const Real p2 = p1 * (1.0 + 2.0 * g / (g + 1.0) * (M * M - 1.0)), u2 = u1 * rho1 / rho2;
  for (Real s : {0.0, 0.3, -1.1}) {  // the same problem seen from moving frames, w = s
    INFO("frame velocity " << s);
    const P1 qL = prim(rho2, u2 + s, p2), qR = prim(rho1, u1 + s, p1);
    const Eq::State UL = Eq::to_conserved(qL, gas), UR = Eq::to_conserved(qR, gas);
    const Vec<1> w(s);
    const Eq::State FL = Eq::ale_flux(UL, n, w, gas);
    REQUIRE((FL - Eq::ale_flux(UR, n, w, gas)).norm() < 1e-12 * FL.norm());
    const Eq::State plain = Roe::flux<1>(UL, UR, n, w, gas, false);
    const Eq::State fixed = Roe::flux<1>(UL, UR, n, w, gas, true);
    CHECK((plain - FL).norm() < 1e-12 * FL.norm());
    CHECK((fixed - FL).norm() > 1e-2 * FL.norm());
    // The fix moves the mass flux toward the Godunov (exact, sampled on x/t = w) value.
    const ExactRiemann exact(qL, qR, g);
    const Eq::State godunov = Eq::ale_flux(Eq::to_conserved(exact.sample(s), gas), n, w, gas);
    CHECK((fixed(0) - plain(0)) * (godunov(0) - plain(0)) > 0.0);
  }
}

TEST_CASE("HLLC on moving rays against the exact solution", "[riemann][exact_riemann]") {
  using Eq = Euler<1>;
  const IdealGas gas(1.4);
  const Real g = 1.4;
  const Vec<1> n(1.0);
  const P1 qL = prim(1.0, 0.0, 1.0), qR = prim(0.125, 0.0, 0.1);
  const Eq::State UL = Eq::to_conserved(qL, gas), UR = Eq::to_conserved(qR, gas);
  const ExactRiemann exact(qL, qR, g);
  auto godunov = [&](Real xi) {
    return Eq::State(Eq::ale_flux(Eq::to_conserved(exact.sample(xi), gas), n, Vec<1>(xi), gas));
  };
  for (auto e :
       {WaveSpeedEstimate::davis, WaveSpeedEstimate::einfeldt, WaveSpeedEstimate::pressure}) {
    INFO(to_string(e));
    // Rays outside the whole fan: HLLC returns F_w of the undisturbed state exactly.
    for (Real xi : {-3.0, 3.0}) {
      const Eq::State G = godunov(xi);
      CHECK((Hllc::flux<1>(UL, UR, n, Vec<1>(xi), gas, e) - G).norm() < 1e-14 * G.norm());
    }
    // Stationary interface inside the fan: an approximate solver, within 12 % in mass flux.
    CHECK(Hllc::flux<1>(UL, UR, n, Vec<1>(0.0), gas, e)(0) ==
          Approx(godunov(0.0)(0)).epsilon(0.12));
  }
  // Toro's pressure-based speeds put S_R at the true shock speed (p* from the two-shock
  // approximation is within 1 % here), so a ray just ahead of the shock sees U_R.
  const Real S_shock =
      std::sqrt(g * 0.1 / 0.125) *
      std::sqrt((g + 1.0) / (2.0 * g) * exact.p_star() / 0.1 + (g - 1.0) / (2.0 * g));
  CHECK(S_shock == Approx(1.75216).epsilon(1e-4));
  const Real xi = 1.02 * S_shock;
  const Eq::State G = godunov(xi);
  CHECK((Hllc::flux<1>(UL, UR, n, Vec<1>(xi), gas, WaveSpeedEstimate::pressure) - G).norm() <
        1e-14 * G.norm());
}

TEST_CASE("isentropic vortex exact solution", "[analysis][vortex]") {
  const IsentropicVortex v;
  const Vec<2> lo(0.0, 0.0), hi(10.0, 10.0);
  const Real pi = 3.14159265358979323846;
  // Centre values: no velocity perturbation, T = 1 − (γ−1)β² e/(8γπ²), ρ = T^{1/(γ−1)},
  // p = ρ^γ (ρ ≈ 0.4938 for β = 5).
  const Real T0 = 1.0 - 0.4 * 25.0 * std::exp(1.0) / (8.0 * 1.4 * pi * pi);
  const auto q0 = v.primitive(Vec<2>(5.0, 5.0), 0.0, lo, hi);
  CHECK(q0(0) == Approx(std::pow(T0, 2.5)).epsilon(1e-14));
  CHECK(q0(1) == Approx(1.0).epsilon(1e-14));
  CHECK(q0(2) == Approx(1.0).epsilon(1e-14));
  CHECK(q0(3) == Approx(std::pow(T0, 3.5)).epsilon(1e-14));
  CHECK(q0(0) == Approx(0.49381).epsilon(1e-4));
  // Isentropic everywhere, far field at free stream.
  const auto qf = v.primitive(Vec<2>(0.0, 0.0), 0.0, lo, hi);
  CHECK(qf(3) / std::pow(qf(0), 1.4) == Approx(1.0).epsilon(1e-13));
  CHECK(std::abs(qf(0) - 1.0) < 1e-5);
  // Rotation sense: counter-clockwise, u_θ > 0 (at x_c + (1, 0): v > 1).
  CHECK(v.primitive(Vec<2>(6.0, 5.0), 0.0, lo, hi)(2) > 1.0);
  // Translation: the field at t is the initial field shifted by u_∞ t.
  const Vec<2> x(3.3, 7.1);
  const Real t = 2.5;
  CHECK((v.primitive(x + v.velocity * t, t, lo, hi) - v.primitive(x, 0.0, lo, hi)).norm() < 1e-13);
  // Periodic in space, and after one period T = 10 the solution returns to the initial one.
  CHECK((v.primitive(x + Vec<2>(10.0, -10.0), t, lo, hi) - v.primitive(x, t, lo, hi)).norm() <
        1e-13);
  CHECK((v.primitive(x, 10.0, lo, hi) - v.primitive(x, 0.0, lo, hi)).norm() < 1e-13);
  // The centre wraps: at t = 7 it sits at (12, 12) ≡ (2, 2).
  CHECK((v.center_at(7.0, lo, hi) - Vec<2>(2.0, 2.0)).norm() < 1e-13);
  const auto qc = v.primitive(Vec<2>(2.0, 2.0), 7.0, lo, hi);
  CHECK(qc(0) == Approx(q0(0)).epsilon(1e-13));
  // Nearest image: a point across the boundary from the centre sees it at distance 0.5.
  const auto qa = v.primitive(Vec<2>(9.8, 2.0), 7.0, lo, hi);  // 2.2 to the left via the wrap
  const auto qb = v.primitive(Vec<2>(4.2, 2.0), 7.0, lo, hi);  // 2.2 to the right
  CHECK(qa(0) == Approx(qb(0)).epsilon(1e-13));
  CHECK(qa(2) - 1.0 == Approx(-(qb(2) - 1.0)).epsilon(1e-12));
}
