// Cost of the steady preconditioner's Jacobian P (SemiDiscreteOperator::steady_jacobian) against
// one right-hand side, on a jittered lid-driven-cavity cloud (no-slip walls, moving lid) with a
// smooth state: the default scheme (HLLC, linear reconstruction, thornber), inviscid and viscous,
// 1 and 2 threads, the fastest of reps calls. Usage: bench_steady_jacobian [side=64] [reps=20]
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/timer.hpp"
#include "particles/generators.hpp"
#include "semidiscrete/operator.hpp"

using namespace mlsale;

int main(int argc, char** argv) {
  const Index side = argc > 1 ? std::atol(argv[1]) : 64;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 20;
  using Model = Euler<2>;
  IdealGas gas;
  LatticeSpec<2> spec;
  spec.n = {side, side};
  spec.h_over_dx = 1.3;
  spec.jitter = 0.2;
  auto p = make_lattice(spec);
  for (Index i = 0; i < p.size(); ++i) {
    const Real x = p.x(0, i), y = p.x(1, i);
    p.U.col(i) = Model::to_conserved(
        Model::primitive(1 + 0.05 * std::cos(M_PI * x) * std::cos(M_PI * y),
                         Vec<2>(0.3 * std::sin(M_PI * x) * std::sin(2 * M_PI * y), -0.1 * x * y),
                         100.0 / gas.gamma),
        gas);
  }
  std::array<BoundaryCondition<2>, 4> sides{};
  for (auto& b : sides) b.type = BoundaryType::no_slip_wall;
  sides[3].velocity = Vec<2>(1.0, 0.0);
  const auto walls = make_box_boundary(spec.box, 1.0 / side, p.h[0], sides);
  std::printf("%6s %9s %8s %10s %12s %12s %12s %12s %8s\n", "side", "physics", "threads", "nnz(P)",
              "pattern_s", "rhs_s", "rhs_E+I_s", "P_s", "P/rhs");
  for (bool viscous : {false, true}) {
    FlowPhysics<2> ph;
    ph.gas = gas;
    if (viscous) ph.mu = 1e-3;
    SemiDiscreteOperator<2> op(p, spec.box, walls, SchemeSettings{}, ph);
    auto y = op.initial_state();
    std::vector<Real> f(y.size()), g(y.size());
    Timer tp;
    const CsrMatrix& P0 = op.steady_jacobian_pattern();
    const double pattern_s = tp.seconds();
    CsrMatrix P = P0;
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      op.rhs_explicit(0, y.data(), f.data());  // warm up
      op.steady_jacobian(y.data(), P);
      // the fastest of reps calls: the machine may be shared
      auto fastest = [&](auto&& f) {
        double best = 1e300;
        for (int r = 0; r < reps; ++r) {
          Timer t;
          f();
          best = std::min(best, t.seconds());
        }
        return best;
      };
      const double rhs = fastest([&] { op.rhs_explicit(0, y.data(), f.data()); });
      const double rhs_ei = fastest([&] {
        op.rhs_explicit(0, y.data(), f.data());
        if (viscous) op.rhs_implicit(0, y.data(), g.data());
      });
      const double jac = fastest([&] { op.steady_jacobian(y.data(), P); });
      std::printf("%6ld %9s %8d %10ld %12.4e %12.4e %12.4e %12.4e %8.2f\n", static_cast<long>(side),
                  viscous ? "viscous" : "inviscid", threads, static_cast<long>(P.nnz()), pattern_s,
                  rhs, rhs_ei, jac, jac / rhs);
    }
  }
  return 0;
}
