#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "physics/euler.hpp"
#include "physics/ideal_gas.hpp"
#include "random_states.hpp"

using namespace mlsale;
using mlsale::testing::DimTag;
using mlsale::testing::RandomStates;

TEST_CASE("IdealGas relations and validation", "[physics]") {
  const IdealGas gas(1.4, 287.0);
  CHECK(gas.cv() == Approx(287.0 / 0.4));
  CHECK(gas.cp() - gas.cv() == Approx(287.0));
  const Real rho = 1.2, p = 1.0e5;
  const Real e = gas.internal_energy(rho, p);
  CHECK(gas.pressure(rho, e) == Approx(p));
  CHECK(gas.temperature(rho, p) == Approx(p / (rho * 287.0)));
  CHECK(gas.temperature_from_energy(e) == Approx(gas.temperature(rho, p)));
  CHECK(gas.sound_speed(rho, p) == Approx(std::sqrt(1.4 * p / rho)));
  CHECK(IdealGas().gamma == 1.4);
  CHECK(IdealGas().R == 1.0);
  CHECK_THROWS_AS(IdealGas(1.0), ConfigError);
  CHECK_THROWS_AS(IdealGas(0.5), ConfigError);
  CHECK_THROWS_AS(IdealGas(1.4, 0.0), ConfigError);
  CHECK_THROWS_AS(IdealGas(std::numeric_limits<Real>::quiet_NaN()), ConfigError);
}

TEMPLATE_TEST_CASE("primitive <-> conserved round trip", "[physics]", DimTag<1>, DimTag<2>,
                   DimTag<3>) {
  constexpr int Dim = TestType::value;
  using Eq = Euler<Dim>;
  const IdealGas gas(1.4);
  RandomStates rs(1);
  for (int t = 0; t < 200; ++t) {
    const typename Eq::Primitive q = rs.primitive<Dim>();
    const typename Eq::State U = Eq::to_conserved(q, gas);
    CHECK(U(0) == q(0));
    CHECK((Eq::to_primitive(U, gas) - q).cwiseAbs().maxCoeff() <= 1e-13 * q.cwiseAbs().maxCoeff());
    CHECK(Eq::to_conserved(Eq::to_primitive(U, gas), gas).isApprox(U, 1e-14));
  }
  // Known values: ρ = 2, u = (1, ...), p = 0.4 ⇒ ρE = 0.4/0.4 + ½·2·|u|².
  Vec<Dim> u = Vec<Dim>::Zero();
  u(0) = 1.0;
  const auto U = Eq::to_conserved(Eq::primitive(2.0, u, 0.4), gas);
  CHECK(U(Eq::i_energy) == Approx(1.0 + 1.0));
  CHECK(U(1) == Approx(2.0));
  CHECK(Eq::sound_speed(U, gas) == Approx(std::sqrt(1.4 * 0.4 / 2.0)));
}

TEMPLATE_TEST_CASE("Euler flux and ALE flux (Eq. 1, 5)", "[physics]", DimTag<1>, DimTag<2>,
                   DimTag<3>) {
  constexpr int Dim = TestType::value;
  using Eq = Euler<Dim>;
  const IdealGas gas(1.4);
  RandomStates rs(2);
  for (int t = 0; t < 50; ++t) {
    const auto q = rs.primitive<Dim>();
    const auto U = Eq::to_conserved(q, gas);
    const Vec<Dim> n = rs.unit_normal<Dim>();
    const Vec<Dim> w = rs.vector<Dim>(-3.0, 3.0);
    const Vec<Dim> u = Eq::velocity(q);
    const Real rho = q(0), p = q(Dim + 1), un = u.dot(n);
    typename Eq::State F;
    F(0) = rho * un;
    F.template segment<Dim>(1) = rho * u * un + p * n;
    F(Dim + 1) = (U(Dim + 1) + p) * un;
    CHECK(Eq::flux(U, n, gas).isApprox(F, 1e-14));
    CHECK(Eq::ale_flux(U, n, w, gas).isApprox(F - w.dot(n) * U, 1e-14));
    // F_w·n with w = u carries no mass, only pressure work: the Lagrangian flux.
    const auto FL = Eq::ale_flux(U, n, u, gas);
    CHECK(std::abs(FL(0)) <= 1e-14 * rho * u.norm());
    CHECK(FL.template segment<Dim>(1).isApprox(p * n, 1e-12));
    CHECK(FL(Dim + 1) == Approx(p * un).margin(1e-12));
  }
}

TEMPLATE_TEST_CASE("flux Jacobian matches central finite differences", "[physics]", DimTag<1>,
                   DimTag<2>, DimTag<3>) {
  constexpr int Dim = TestType::value;
  using Eq = Euler<Dim>;
  const IdealGas gas(1.4);
  RandomStates rs(3);
  for (int t = 0; t < 100; ++t) {
    const auto U = rs.state<Dim>(gas);
    const Vec<Dim> n = rs.unit_normal<Dim>();
    const Vec<Dim> w = rs.vector<Dim>(-3.0, 3.0);
    const typename Eq::Jacobian A = Eq::flux_jacobian(U, n, gas);
    typename Eq::Jacobian Afd;
    for (int k = 0; k < Eq::nvar; ++k) {
      const Real h = 1e-5 * std::max(1.0, std::abs(U(k)));
      typename Eq::State Up = U, Um = U;
      Up(k) += h;
      Um(k) -= h;
      Afd.col(k) = (Eq::flux(Up, n, gas) - Eq::flux(Um, n, gas)) / (2.0 * h);
    }
    const Real rel = (A - Afd).cwiseAbs().maxCoeff() / A.cwiseAbs().maxCoeff();
    CHECK(rel < 1e-7);
    const auto Aw = Eq::ale_flux_jacobian(U, n, w, gas);
    CHECK((Aw - (A - w.dot(n) * Eq::Jacobian::Identity())).cwiseAbs().maxCoeff() == 0.0);
    // Its spectrum is u·n − w·n + {−c, 0, …, 0, +c}: max |λ| is max_wave_speed.
    Eigen::EigenSolver<typename Eq::Jacobian> es(Aw);
    const Real lmax = es.eigenvalues().cwiseAbs().maxCoeff();
    CHECK(lmax == Approx(Eq::max_wave_speed(U, n, w, gas)).epsilon(1e-10));
  }
}

TEST_CASE("admissibility checks report bad density and pressure", "[physics]") {
  using Eq = Euler<2>;
  const IdealGas gas(1.4);
  const auto U = Eq::to_conserved(Eq::primitive(1.0, Vec<2>(0.5, -0.2), 1.0), gas);
  CHECK(Eq::check(U, gas));
  CHECK(Eq::check_primitive(Eq::to_primitive(U, gas)));
  auto Ub = U;
  Ub(0) = -1.0;
  CHECK_FALSE(Eq::check(Ub, gas));
  CHECK_FALSE(Eq::positive_density(Ub));
  Ub = U;
  Ub(3) = 0.5 * Eq::momentum(U).squaredNorm() / U(0) - 1e-3;  // kinetic energy exceeds ρE
  CHECK_FALSE(Eq::check(Ub, gas));
  CHECK_FALSE(Eq::positive_pressure(Ub, gas));
  CHECK(Eq::positive_density(Ub));
  Ub = U;
  Ub(1) = std::numeric_limits<Real>::quiet_NaN();
  CHECK_FALSE(Eq::check(Ub, gas));
  CHECK_FALSE(Eq::check_primitive(Eq::primitive(1.0, Vec<2>::Zero(), 0.0)));
  CHECK_FALSE(Eq::check_primitive(Eq::primitive(0.0, Vec<2>::Zero(), 1.0)));
}
