// Throughput of the moving-interface Riemann fluxes (2D), ns per flux, through the runtime
// dispatch numerical_flux<2>. Random pairs (Mach 0–40, random w): branches mispredict more
// than in a smooth flow, so this is an upper bound for a pair loop.
#include <chrono>
#include <iostream>
#include <random>
#include <vector>

#include "riemann/riemann.hpp"

using namespace mlsale;

int main() {
  const IdealGas gas(1.4);
  std::mt19937_64 gen(1);
  std::uniform_real_distribution<Real> U01(0.0, 1.0);
  const int M = 4096;
  std::vector<Euler<2>::State> UL(M), UR(M);
  std::vector<Vec<2>> n(M), w(M);
  auto state = [&]() {
    return Euler<2>::to_conserved(
        Euler<2>::primitive(0.1 + 10 * U01(gen), Vec<2>(6 * U01(gen) - 3, 6 * U01(gen) - 3),
                            0.1 + 10 * U01(gen)),
        gas);
  };
  for (int i = 0; i < M; ++i) {
    UL[i] = state();
    UR[i] = state();
    const Real a = 6.283185307179586 * U01(gen);
    n[i] = Vec<2>(std::cos(a), std::sin(a));
    w[i] = Vec<2>(2 * U01(gen) - 1, 2 * U01(gen) - 1);
  }
  for (auto s :
       {RiemannSolver::central, RiemannSolver::rusanov, RiemannSolver::hllc, RiemannSolver::roe}) {
    Euler<2>::State acc = Euler<2>::State::Zero();
    const int R = 500;
    const auto t0 = std::chrono::steady_clock::now();
    for (int r = 0; r < R; ++r)
      for (int i = 0; i < M; ++i) acc += numerical_flux<2>(s, UL[i], UR[i], n[i], w[i], gas);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << to_string(s) << ": " << dt / (double(R) * M) * 1e9 << " ns/flux (checksum "
              << acc.sum() << ")\n";
  }
}
