// The batched pair kernel of AdvectiveTerm (four pairs in vector lanes, advective_term.cpp)
// against the per-pair path it replaces: the explicit right-hand side must have the same bits,
// on states that take every branch of the kernel (subsonic and supersonic pairs in both
// directions, so that HLLC returns each of its four fan regions; moving interfaces, xi != 0;
// extrapolations that fail the positivity check and fall back to first order).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <random>

#include "semidiscrete/operator.hpp"
#include "support/bitwise.hpp"
#include "support/clouds.hpp"

using namespace mlsale;
using Model = Euler<2>;

namespace {

// Random smooth background with strong random jumps: density and pressure ratios up to ~50,
// speeds up to Mach ~3 in every direction, and some near-vacuum particles whose neighbours'
// extrapolated states go negative.
void rough_state(ParticleSet<2>& p, const IdealGas& gas, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<Real> u01(0, 1);
  for (Index i = 0; i < p.size(); ++i) {
    const Real x = p.x(0, i), y = p.x(1, i);
    Real rho = 1 + 0.5 * std::sin(2 * M_PI * x) * std::cos(2 * M_PI * y);
    Real pr = 1 + 0.4 * std::cos(2 * M_PI * (x + y));
    Vec<2> u(3 * std::cos(2 * M_PI * y), -2.5 * std::sin(2 * M_PI * x));
    if (u01(rng) < 0.15) {
      rho *= 0.02 + 2 * u01(rng);
      pr *= 0.02 + 2 * u01(rng);
      u += Vec<2>(4 * (u01(rng) - 0.5), 4 * (u01(rng) - 0.5));
    }
    p.U.col(i) = Model::to_conserved(Model::primitive(rho, u, pr), gas);
  }
}

std::vector<Real> rhs(const ParticleSet<2>& p, const SchemeSettings& s, const IdealGas& gas,
                      bool batched) {
  AdvectiveTerm<2>::batched_kernels = batched;
  SemiDiscreteOperator<2> op(p, testing::unit_box<2>(true), Boundary<2>{}, s, {gas});
  auto y = op.initial_state();
  std::vector<Real> f(y.size());
  op.rhs_explicit(0.0, y.data(), f.data());
  AdvectiveTerm<2>::batched_kernels = true;
  return f;
}

}  // namespace

TEST_CASE("advective batched kernel: the same bits as the per-pair path", "[advective]") {
  const IdealGas gas;
  auto p = testing::unit_cloud<2>(23, 0.3, true, 1.3);  // 529 particles: a partial last batch
  rough_state(p, gas, 11);
  for (auto recon : {Reconstruction::first_order, Reconstruction::linear})
    for (auto lm : {LowMachFix::none, LowMachFix::thornber})
      for (auto tr : {Transport::eulerian, Transport::lagrangian, Transport::ale})
        for (auto flux : {FluxForm::g_minus_fi, FluxForm::g}) {
          SchemeSettings s;
          s.reconstruction = recon;
          s.low_mach = lm;
          s.transport = tr;
          s.flux = flux;
          CAPTURE(to_string(recon), static_cast<int>(lm), to_string(tr), to_string(flux));
          const auto a = rhs(p, s, gas, true), b = rhs(p, s, gas, false);
          CHECK(testing::differing_entries(a, b) == 0);
        }
}

TEST_CASE("advective batched kernel: a limiter's factors enter both paths alike", "[advective]") {
  const IdealGas gas;
  auto p = testing::unit_cloud<2>(20, 0.3, true, 1.3);
  rough_state(p, gas, 5);
  SchemeSettings s;
  s.limiter = Limiter::barth_jespersen;
  const auto a = rhs(p, s, gas, true), b = rhs(p, s, gas, false);
#if defined(__FMA__)
  Real scale = 0;
  for (Real v : a) scale = std::max(scale, std::abs(v));
  for (std::size_t k = 0; k < a.size(); ++k) CHECK(std::abs(a[k] - b[k]) <= 1e-12 * scale);
#else
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(Real)) == 0);
#endif
}
