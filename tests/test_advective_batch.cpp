// The batched pair kernel of AdvectiveTerm (four pairs in vector lanes, advective_term.cpp)
// against the per-pair path it replaces: the explicit right-hand side must have the same bits,
// on states that take every branch of the kernel (subsonic and supersonic pairs in both
// directions, so that HLLC returns each of its four fan regions; moving interfaces, xi != 0;
// extrapolations that fail the positivity check and fall back to first order), in 2D and 3D.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>

#include "semidiscrete/operator.hpp"
#include "support/bitwise.hpp"
#include "support/clouds.hpp"

using namespace mlsale;

namespace {

// Random smooth background with strong random jumps: density and pressure ratios up to ~50,
// speeds up to Mach ~3 in every direction, and some near-vacuum particles whose neighbours'
// extrapolated states go negative.
template <int Dim>
void rough_state(ParticleSet<Dim>& p, const IdealGas& gas, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<Real> u01(0, 1);
  for (Index i = 0; i < p.size(); ++i) {
    const Real x = p.x(0, i), y = p.x(1, i);
    const Real z = Dim == 3 ? p.x(Dim - 1, i) : 0.0;
    Real rho = 1 + 0.5 * std::sin(2 * M_PI * x) * std::cos(2 * M_PI * y);
    Real pr = 1 + 0.4 * std::cos(2 * M_PI * (x + y + z));
    Vec<Dim> u = Vec<Dim>::Zero();
    u[0] = 3 * std::cos(2 * M_PI * y);
    u[1] = -2.5 * std::sin(2 * M_PI * x);
    if constexpr (Dim == 3) u[2] = 2 * std::sin(2 * M_PI * (x - z));
    if (u01(rng) < 0.15) {
      rho *= 0.02 + 2 * u01(rng);
      pr *= 0.02 + 2 * u01(rng);
      for (int a = 0; a < Dim; ++a) u[a] += 4 * (u01(rng) - 0.5);
    }
    p.U.col(i) = Euler<Dim>::to_conserved(Euler<Dim>::primitive(rho, u, pr), gas);
  }
}

template <int Dim>
std::vector<Real> rhs(const ParticleSet<Dim>& p, const SchemeSettings& s, const IdealGas& gas,
                      bool batched) {
  AdvectiveTerm<Dim>::batched_kernels = batched;
  SemiDiscreteOperator<Dim> op(p, testing::unit_box<Dim>(true), Boundary<Dim>{}, s, {gas});
  auto y = op.initial_state();
  std::vector<Real> f(y.size());
  op.rhs_explicit(0.0, y.data(), f.data());
  AdvectiveTerm<Dim>::batched_kernels = true;
  return f;
}

// Every scheme the kernel covers, batched against per pair, byte for byte.
template <int Dim>
void compare_paths(const ParticleSet<Dim>& p, const IdealGas& gas) {
  for (auto recon : {Reconstruction::first_order, Reconstruction::linear})
    for (auto lm : {LowMachFix::none, LowMachFix::thornber})
      for (auto tr : {Transport::eulerian, Transport::lagrangian, Transport::ale})
        for (auto flux : {FluxForm::g_minus_fi, FluxForm::g}) {
          SchemeSettings s;
          s.reconstruction = recon;
          s.low_mach = lm;
          s.transport = tr;
          s.flux = flux;
          CAPTURE(Dim, to_string(recon), static_cast<int>(lm), to_string(tr), to_string(flux));
          const auto a = rhs<Dim>(p, s, gas, true), b = rhs<Dim>(p, s, gas, false);
          CHECK(testing::differing_entries(a, b) == 0);
        }
}

}  // namespace

TEST_CASE("advective batched kernel: the same bits as the per-pair path", "[advective]") {
  const IdealGas gas;
  auto p = testing::unit_cloud<2>(23, 0.3, true, 1.3);  // 529 particles: a partial last batch
  rough_state(p, gas, 11);
  compare_paths(p, gas);
}

TEST_CASE("advective batched kernel: the same bits as the per-pair path in 3D", "[advective]") {
  const IdealGas gas;
  auto p = testing::unit_cloud<3>(7, 0.3, true, 1.3);  // 343 particles
  rough_state(p, gas, 13);
  compare_paths(p, gas);
}

TEST_CASE("advective batched kernel: a limiter's factors enter both paths alike", "[advective]") {
  const IdealGas gas;
  auto p = testing::unit_cloud<2>(20, 0.3, true, 1.3);
  rough_state(p, gas, 5);
  auto p3 = testing::unit_cloud<3>(7, 0.3, true, 1.3);
  rough_state(p3, gas, 6);
  SchemeSettings s;
  s.limiter = Limiter::barth_jespersen;
  const auto a = rhs(p, s, gas, true), b = rhs(p, s, gas, false);
  const auto a3 = rhs(p3, s, gas, true), b3 = rhs(p3, s, gas, false);
#if defined(__FMA__)
  Real scale = 0, scale3 = 0;
  for (Real v : a) scale = std::max(scale, std::abs(v));
  for (Real v : a3) scale3 = std::max(scale3, std::abs(v));
  for (std::size_t k = 0; k < a.size(); ++k) CHECK(std::abs(a[k] - b[k]) <= 1e-12 * scale);
  for (std::size_t k = 0; k < a3.size(); ++k) CHECK(std::abs(a3[k] - b3[k]) <= 1e-12 * scale3);
#else
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(Real)) == 0);
  CHECK(std::memcmp(a3.data(), b3.data(), a3.size() * sizeof(Real)) == 0);
#endif
}
