#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "physics/euler.hpp"
#include "random_states.hpp"
#include "riemann/low_mach.hpp"
#include "riemann/riemann.hpp"

using namespace mlsale;
using mlsale::testing::DimTag;
using mlsale::testing::RandomStates;

namespace {

const RiemannSolver all_solvers[] = {RiemannSolver::central, RiemannSolver::rusanov,
                                     RiemannSolver::hllc, RiemannSolver::roe};

// One flux function per solver variant under test (HLLC with each wave-speed estimate).
struct Variant {
  RiemannSolver solver;
  WaveSpeedEstimate speeds;
  std::string name;
};
const Variant all_variants[] = {
    {RiemannSolver::central, WaveSpeedEstimate::einfeldt, "central"},
    {RiemannSolver::rusanov, WaveSpeedEstimate::einfeldt, "rusanov"},
    {RiemannSolver::hllc, WaveSpeedEstimate::davis, "hllc/davis"},
    {RiemannSolver::hllc, WaveSpeedEstimate::einfeldt, "hllc/einfeldt"},
    {RiemannSolver::hllc, WaveSpeedEstimate::pressure, "hllc/pressure"},
    {RiemannSolver::roe, WaveSpeedEstimate::einfeldt, "roe"},
};

template <int Dim>
typename Euler<Dim>::State G(const Variant& v, const typename Euler<Dim>::State& UL,
                             const typename Euler<Dim>::State& UR, const Vec<Dim>& n,
                             const Vec<Dim>& w, const IdealGas& gas) {
  return numerical_flux<Dim>(v.solver, UL, UR, n, w, gas, v.speeds);
}

// Galilean boost by s, applied to a conserved vector or to a flux alike: a linear map T(s).
template <int Dim>
typename Euler<Dim>::State boost(const typename Euler<Dim>::State& X, const Vec<Dim>& s) {
  typename Euler<Dim>::State Y = X;
  Y.template segment<Dim>(1) += s * X(0);
  Y(Dim + 1) += s.dot(X.template segment<Dim>(1)) + 0.5 * s.squaredNorm() * X(0);
  return Y;
}

// Scale against which rounding in a flux is measured: the size of its largest term.
template <int Dim>
Real flux_scale(const typename Euler<Dim>::State& U, const Vec<Dim>& n, const Vec<Dim>& w,
                const IdealGas& gas) {
  const Real a = std::abs(w.dot(n)) + Euler<Dim>::max_wave_speed(U, n, w, gas);
  return std::max(
      {1.0, Euler<Dim>::flux(U, n, gas).cwiseAbs().maxCoeff(), a * U.cwiseAbs().maxCoeff()});
}

// Entropy variables V = ∂η/∂U of η = −ρ s/(γ−1), s = ln(p/ρ^γ).
template <int Dim>
typename Euler<Dim>::State entropy_variables(const typename Euler<Dim>::State& U,
                                             const IdealGas& gas) {
  const auto q = Euler<Dim>::to_primitive(U, gas);
  const Real g = gas.gamma, rho = q(0), p = q(Dim + 1);
  const Vec<Dim> u = Euler<Dim>::velocity(q);
  const Real s = std::log(p / std::pow(rho, g));
  typename Euler<Dim>::State V;
  V(0) = (g - s) / (g - 1.0) - 0.5 * rho * u.squaredNorm() / p;
  V.template segment<Dim>(1) = rho * u / p;
  V(Dim + 1) = -rho / p;
  return V;
}

}  // namespace

TEST_CASE("solver names", "[riemann]") {
  for (RiemannSolver s : all_solvers) CHECK(riemann_solver_from_string(to_string(s)) == s);
  CHECK(riemann_solver_from_string("hllc") == RiemannSolver::hllc);
  CHECK_THROWS_AS(riemann_solver_from_string("HLLE"), ConfigError);
  CHECK_THROWS_WITH(riemann_solver_from_string("godunov"),
                    Catch::Contains("central, rusanov, hllc, roe") && Catch::Contains("godunov"));
  for (auto e :
       {WaveSpeedEstimate::davis, WaveSpeedEstimate::einfeldt, WaveSpeedEstimate::pressure})
    CHECK(wave_speed_estimate_from_string(to_string(e)) == e);
  CHECK_THROWS_AS(wave_speed_estimate_from_string("toro"), ConfigError);
}

TEMPLATE_TEST_CASE("runtime dispatch calls the named solver", "[riemann]", DimTag<2>) {
  constexpr int Dim = TestType::value;
  const IdealGas gas(1.4);
  RandomStates rs(10);
  const auto UL = rs.state<Dim>(gas), UR = rs.state<Dim>(gas);
  const Vec<Dim> n = rs.unit_normal<Dim>(), w = rs.vector<Dim>(-1, 1);
  CHECK(numerical_flux<Dim>(RiemannSolver::central, UL, UR, n, w, gas) ==
        Central::flux<Dim>(UL, UR, n, w, gas));
  CHECK(numerical_flux<Dim>(RiemannSolver::rusanov, UL, UR, n, w, gas) ==
        Rusanov::flux<Dim>(UL, UR, n, w, gas));
  CHECK(numerical_flux<Dim>(RiemannSolver::hllc, UL, UR, n, w, gas) ==
        Hllc::flux<Dim>(UL, UR, n, w, gas));
  CHECK(numerical_flux<Dim>(RiemannSolver::roe, UL, UR, n, w, gas) ==
        Roe::flux<Dim>(UL, UR, n, w, gas));
}

TEMPLATE_TEST_CASE("consistency: G(U, U, n, w) = F_E(U)·n − (w·n) U", "[riemann]", DimTag<1>,
                   DimTag<2>, DimTag<3>) {
  constexpr int Dim = TestType::value;
  const IdealGas gas(1.4);
  RandomStates rs(11);
  for (const Variant& v : all_variants) {
    INFO(v.name);
    Real worst = 0.0;
    for (int t = 0; t < 500; ++t) {
      const auto U = rs.state<Dim>(gas);
      const Vec<Dim> n = rs.unit_normal<Dim>(), w = rs.vector<Dim>(-4.0, 4.0);
      const auto exact = Euler<Dim>::ale_flux(U, n, w, gas);
      const Real err = (G<Dim>(v, U, U, n, w, gas) - exact).cwiseAbs().maxCoeff();
      worst = std::max(worst, err / flux_scale<Dim>(U, n, w, gas));
    }
    CHECK(worst <= 1e-13);
  }
}

TEMPLATE_TEST_CASE("conservation: G(UL, UR, n, w) = −G(UR, UL, −n, w)", "[riemann]", DimTag<1>,
                   DimTag<2>, DimTag<3>) {
  constexpr int Dim = TestType::value;
  const IdealGas gas(1.4);
  RandomStates rs(12);
  for (const Variant& v : all_variants) {
    INFO(v.name);
    Real worst = 0.0;
    for (int t = 0; t < 500; ++t) {
      const auto UL = rs.state<Dim>(gas), UR = rs.state<Dim>(gas);
      const Vec<Dim> n = rs.unit_normal<Dim>(), w = rs.vector<Dim>(-4.0, 4.0);
      const auto g1 = G<Dim>(v, UL, UR, n, w, gas);
      const auto g2 = G<Dim>(v, UR, UL, Vec<Dim>(-n), w, gas);
      const Real scale = std::max(flux_scale<Dim>(UL, n, w, gas), flux_scale<Dim>(UR, n, w, gas));
      worst = std::max(worst, (g1 + g2).cwiseAbs().maxCoeff() / scale);
    }
    CHECK(worst <= 1e-13);
  }
}

// Shifting every velocity, u → u + s and w → w + s, leaves u − w and the thermodynamics
// unchanged, and the exact ALE flux F_w·n = (ρ v_n, ρ u v_n + p n, ρE v_n + p u_n), v = u − w,
// transforms like the conserved vector: G' = T(s) G with T(s)(a, b, c) = (a, b + s a,
// c + s·b + ½|s|² a). A moving-interface flux that solves the problem in the interface frame
// inherits this; all four do (wave speeds and star/Roe states are Galilean covariant).
TEMPLATE_TEST_CASE("Galilean invariance of the moving-interface flux", "[riemann]", DimTag<1>,
                   DimTag<2>, DimTag<3>) {
  constexpr int Dim = TestType::value;
  const IdealGas gas(1.4);
  RandomStates rs(13);
  for (const Variant& v : all_variants) {
    INFO(v.name);
    Real worst = 0.0;
    for (int t = 0; t < 500; ++t) {
      const auto UL = rs.state<Dim>(gas), UR = rs.state<Dim>(gas);
      const Vec<Dim> n = rs.unit_normal<Dim>(), w = rs.vector<Dim>(-3.0, 3.0);
      // Half the samples go to the interface frame (w' = 0), the rest to a random frame.
      const Vec<Dim> s = (t % 2 == 0) ? Vec<Dim>(-w) : rs.vector<Dim>(-3.0, 3.0);
      const auto g = G<Dim>(v, UL, UR, n, w, gas);
      const auto gs = G<Dim>(v, boost<Dim>(UL, s), boost<Dim>(UR, s), n, Vec<Dim>(w + s), gas);
      const Real scale = std::max(flux_scale<Dim>(boost<Dim>(UL, s), n, Vec<Dim>(w + s), gas),
                                  flux_scale<Dim>(boost<Dim>(UR, s), n, Vec<Dim>(w + s), gas));
      worst = std::max(worst, (gs - boost<Dim>(g, s)).cwiseAbs().maxCoeff() / scale);
    }
    CHECK(worst <= 1e-12);
  }
}

TEMPLATE_TEST_CASE("HLLC and Roe resolve an isolated contact exactly", "[riemann]", DimTag<1>,
                   DimTag<2>, DimTag<3>) {
  constexpr int Dim = TestType::value;
  using Eq = Euler<Dim>;
  const IdealGas gas(1.4);
  RandomStates rs(14);
  const Vec<Dim> n = rs.unit_normal<Dim>();
  const Real p = 0.7;
  const auto UL = Eq::to_conserved(Eq::primitive(3.0, Vec<Dim>::Zero(), p), gas);
  const auto UR = Eq::to_conserved(Eq::primitive(0.2, Vec<Dim>::Zero(), p), gas);
  const Vec<Dim> zero = Vec<Dim>::Zero();
  const Variant exact_contact[] = {all_variants[2], all_variants[3], all_variants[4],
                                   all_variants[5]};
  for (const Variant& v : exact_contact) {
    INFO(v.name);
    // Stationary interface: no mass or energy flux, only the pressure force.
    const auto g = G<Dim>(v, UL, UR, n, zero, gas);
    CHECK(std::abs(g(0)) <= 1e-15);
    CHECK(std::abs(g(Dim + 1)) <= 1e-15);
    CHECK((g.template segment<Dim>(1) - p * n).cwiseAbs().maxCoeff() <= 1e-15);
    // Moving interface: the flux is F_w of the exact solution on the ray x/t = w·n, i.e. of
    // U_L for w·n < 0 and of U_R for w·n > 0 (the contact is the only wave).
    for (Real xi : {-2.0, -0.3, 0.3, 2.0}) {
      const Vec<Dim> w = xi * n;
      const auto& Uray = xi < 0 ? UL : UR;
      const auto expect = Eq::ale_flux(Uray, n, w, gas);
      CHECK((G<Dim>(v, UL, UR, n, w, gas) - expect).cwiseAbs().maxCoeff() <= 1e-14);
    }
    // A contact advected with the interface, u = w = u0: still no mass flux through it.
    const Vec<Dim> u0 = rs.vector<Dim>(-2.0, 2.0);
    const auto VL = Eq::to_conserved(Eq::primitive(3.0, u0, p), gas);
    const auto VR = Eq::to_conserved(Eq::primitive(0.2, u0, p), gas);
    const auto gm = G<Dim>(v, VL, VR, n, u0, gas);
    CHECK(std::abs(gm(0)) <= 1e-14);
    CHECK((gm.template segment<Dim>(1) - p * n).cwiseAbs().maxCoeff() <= 1e-14);
    CHECK(gm(Dim + 1) == Approx(p * u0.dot(n)).margin(1e-14));
  }
  // Rusanov smears it: its dissipation acts on the density jump.
  CHECK(std::abs(Rusanov::flux<Dim>(UL, UR, n, zero, gas)(0)) > 0.1);
}

TEMPLATE_TEST_CASE("Roe resolves an isolated shock exactly", "[riemann]", DimTag<1>, DimTag<2>) {
  constexpr int Dim = TestType::value;
  using Eq = Euler<Dim>;
  const IdealGas gas(1.4);
  const Real g = gas.gamma;
  RandomStates rs(15);
  const Vec<Dim> n = rs.unit_normal<Dim>();
  // Right-running shock of Mach Ms into gas at rest (normal-shock relations).
  const Real Ms = 2.5, rhoR = 1.0, pR = 1.0, cR = std::sqrt(g * pR / rhoR);
  const Real rhoL = rhoR * (g + 1.0) * Ms * Ms / ((g - 1.0) * Ms * Ms + 2.0);
  const Real pL = pR * (1.0 + 2.0 * g / (g + 1.0) * (Ms * Ms - 1.0));
  const Real S = Ms * cR, uL = S * (1.0 - rhoR / rhoL);
  const auto UL = Eq::to_conserved(Eq::primitive(rhoL, Vec<Dim>(uL * n), pL), gas);
  const auto UR = Eq::to_conserved(Eq::primitive(rhoR, Vec<Dim>::Zero(), pR), gas);
  // Sanity of the constructed shock: Rankine–Hugoniot ΔF = S ΔU.
  REQUIRE((Eq::flux(UR, n, gas) - Eq::flux(UL, n, gas) - S * (UR - UL)).norm() < 1e-12);
  for (Real xi : {-1.0, 0.0, 0.5 * S, 0.99 * S, 1.01 * S, 2.0 * S}) {
    const Vec<Dim> w = xi * n;
    const auto expect = Eq::ale_flux(xi < S ? UL : UR, n, w, gas);
    const auto got = Roe::flux<Dim>(UL, UR, n, w, gas);
    CHECK((got - expect).cwiseAbs().maxCoeff() <= 1e-12 * expect.cwiseAbs().maxCoeff());
  }
}

TEMPLATE_TEST_CASE("Rusanov dissipation is positive", "[riemann]", DimTag<1>, DimTag<2>,
                   DimTag<3>) {
  constexpr int Dim = TestType::value;
  const IdealGas gas(1.4);
  RandomStates rs(16);
  for (int t = 0; t < 500; ++t) {
    const auto UL = rs.state<Dim>(gas), UR = rs.state<Dim>(gas);
    const Vec<Dim> n = rs.unit_normal<Dim>(), w = rs.vector<Dim>(-4.0, 4.0);
    using State = typename Euler<Dim>::State;
    const State d = Central::flux<Dim>(UL, UR, n, w, gas) - Rusanov::flux<Dim>(UL, UR, n, w, gas);
    const State dU = UR - UL;
    // d = ½ a ΔU with a ≥ the largest relative characteristic speed on either side.
    const Real a = 2.0 * d.dot(dU) / dU.squaredNorm();
    CHECK(a >= std::max(Euler<Dim>::max_wave_speed(UL, n, w, gas),
                        Euler<Dim>::max_wave_speed(UR, n, w, gas)) *
                   (1.0 - 1e-12));
    // Entropy production: ΔV·(G_central − G) ≥ 0 with V the entropy variables.
    const State dV = entropy_variables<Dim>(UR, gas) - entropy_variables<Dim>(UL, gas);
    CHECK(dV.dot(d) > 0.0);
  }
}

TEMPLATE_TEST_CASE("supersonic upwinding relative to the interface", "[riemann]", DimTag<1>,
                   DimTag<2>, DimTag<3>) {
  constexpr int Dim = TestType::value;
  using Eq = Euler<Dim>;
  const IdealGas gas(1.4);
  RandomStates rs(17);
  const Variant upwind[] = {all_variants[2], all_variants[3], all_variants[4], all_variants[5]};
  for (int t = 0; t < 200; ++t) {
    const Vec<Dim> n = rs.unit_normal<Dim>();
    const Vec<Dim> w = rs.vector<Dim>(-2.0, 2.0);
    // States whose normal velocity relative to the interface exceeds 2.5 c on both sides.
    auto make = [&](Real sign) {
      const Real rho = rs.uniform(0.5, 2.0), p = rs.uniform(0.5, 2.0);
      const Real c = std::sqrt(gas.gamma * p / rho);
      Vec<Dim> u = w + sign * rs.uniform(2.5, 4.0) * c * n;
      if (Dim > 1) u += rs.vector<Dim>(-0.5, 0.5) - n * n.dot(rs.vector<Dim>(-0.5, 0.5));
      return Eq::to_conserved(Eq::primitive(rho, u, p), gas);
    };
    for (Real sign : {+1.0, -1.0}) {
      const auto UL = make(sign), UR = make(sign);
      const auto& Uup = sign > 0 ? UL : UR;
      const auto expect = Eq::ale_flux(Uup, n, w, gas);
      const Real scale = flux_scale<Dim>(Uup, n, w, gas);
      for (const Variant& v : upwind) {
        INFO(v.name << " sign " << sign);
        CHECK((G<Dim>(v, UL, UR, n, w, gas) - expect).cwiseAbs().maxCoeff() <= 1e-13 * scale);
      }
      // Rusanov keeps its dissipation even when the flow is supersonic.
      CHECK((Rusanov::flux<Dim>(UL, UR, n, w, gas) - expect).cwiseAbs().maxCoeff() > 1e-6);
    }
  }
}

TEST_CASE("Roe entropy fix acts only at transonic rarefactions", "[riemann]") {
  using Eq = Euler<1>;
  const IdealGas gas(1.4);
  const Vec<1> n(1.0), w0(0.0);
  // Isentropic data whose left wave is a transonic rarefaction (u − c changes sign across it):
  // the fix changes the flux (test_exact_riemann checks it moves toward the Godunov flux).
  const auto UL = Eq::to_conserved(Eq::primitive(1.0, Vec<1>(0.9), 1.0), gas);
  const auto UR = Eq::to_conserved(Eq::primitive(0.3, Vec<1>(1.5), std::pow(0.3, 1.4)), gas);
  CHECK((Roe::flux<1>(UL, UR, n, w0, gas, true) - Roe::flux<1>(UL, UR, n, w0, gas, false)).norm() >
        1e-2);
  // Relative to an interface far to the left of the fan every wave is supersonic: no fix.
  const Vec<1> wl(-5.0);
  CHECK((Roe::flux<1>(UL, UR, n, wl, gas, true) - Roe::flux<1>(UL, UR, n, wl, gas, false)).norm() <
        1e-14);
}

TEST_CASE("Thornber low-Mach correction: scales the velocity jump, keeps the mean, fixes walls",
          "[riemann][low_mach]") {
  using Model = Euler<2>;
  using Prim = Eigen::Matrix<Real, 4, 1>;
  const IdealGas gas;
  // Pair states: mean velocity, density and pressure untouched; jump scaled by min(1, M).
  Prim qL(1.0, 0.3, -0.1, 1.0), qR(1.1, 0.1, 0.05, 0.9);
  const Prim L0 = qL, R0 = qR;
  thornber_correct<2>(qL, qR, gas);
  const Real mL = Vec<2>(0.3, -0.1).norm() / gas.sound_speed(1.0, 1.0);
  const Real mR = Vec<2>(0.1, 0.05).norm() / gas.sound_speed(1.1, 0.9);
  const Real z = std::max(mL, mR);
  CHECK(qL[0] == L0[0]);
  CHECK(qR[3] == R0[3]);
  CHECK((qL.segment<2>(1) + qR.segment<2>(1) - L0.segment<2>(1) - R0.segment<2>(1)).norm() < 1e-15);
  CHECK((qL.segment<2>(1) - qR.segment<2>(1) - z * (L0.segment<2>(1) - R0.segment<2>(1))).norm() <
        1e-15);
  // Supersonic: nothing changes.
  Prim sL(1.0, 3.0, 0.0, 1.0), sR(1.0, 2.0, 0.0, 1.0);
  const Prim s0 = sL;
  thornber_correct<2>(sL, sR, gas);
  CHECK(sL == s0);

  // A wall (mirror state) seen by HLLC: the interior state has a small normal velocity u_n
  // through the wall, as a weakly imposed no-slip condition leaves it. The wall pressure p*
  // exceeds p by about rho c u_n without the correction: against the dynamic pressure rho U^2
  // that is (u_n / U) / M, growing as M falls. With it, (p* - p) / (rho U^2) stays O(u_n / U).
  const Vec<2> n(1.0, 0.0);
  auto excess = [&](Real mach, bool corrected) {
    const Real U = 1.0, c = U / mach, rho = 1.0, p = rho * c * c / gas.gamma;
    const Prim in(rho, 0.01 * U, U, p);  // u_n = 0.01 U toward the wall, tangential U
    Prim ghost = in;
    ghost.segment<2>(1) = -in.segment<2>(1);  // no-slip wall at rest
    Prim a = in, b = ghost;
    if (corrected) thornber_correct<2>(a, b, gas);
    const auto F = numerical_flux<2>(RiemannSolver::hllc, Model::to_conserved(a, gas),
                                     Model::to_conserved(b, gas), n, Vec<2>::Zero(), gas);
    return (F[1] - p) / (rho * U * U);  // normal momentum flux minus p, in dynamic pressures
  };
  INFO("uncorrected at Mach 0.1, 0.01: " << excess(0.1, false) << ", " << excess(0.01, false)
                                         << "; corrected: " << excess(0.1, true) << ", "
                                         << excess(0.01, true));
  CHECK(excess(0.01, false) > 5 * excess(0.1, false));  // the 1/M growth the fix removes
  CHECK(std::abs(excess(0.01, true)) < 0.05);
  CHECK(std::abs(excess(0.1, true)) < 0.05);
}
