// Implicit (diffusive) right-hand side f_I of the MLS-SPH-ALE operator, the pair table and its
// batched kernel (diffusive_term_batch.hpp) against the per-pair loop it replaced, in one binary
// (DiffusiveTerm::batched_kernels), alternately, on the jittered periodic cloud and smooth
// state of bench_rhs.cpp with mu = 0.01 (default scheme: compact interface flux, g - F_i).
// One thread. Usage: bench_diffusive [max_particles=1000000] [rounds=2] [paths=both|table|per-pair]
// (one path alone: for a profile of it)
// cpu_s is the process CPU time per f_I evaluation (gradients of (u, T), the per-particle D_i,
// the pair sum); ns/pair divides it by the pairs i < j. Both paths must give the same bits:
// "same" reports a byte comparison of their f_I.
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/timer.hpp"
#include "particles/generators.hpp"
#include "semidiscrete/operator.hpp"

using namespace mlsale;

int main(int argc, char** argv) {
  const Index max_n = argc > 1 ? std::atol(argv[1]) : 1000000;
  const int rounds = argc > 2 ? std::atoi(argv[2]) : 2;
  const std::string paths = argc > 3 ? argv[3] : "both";
  omp_set_num_threads(1);
  using Model = Euler<2>;
  IdealGas gas;
  std::printf("%10s %10s %10s %12s %12s %10s %6s\n", "particles", "pairs/2", "path", "cpu_s",
              "wall_s", "ns/pair", "same");
  for (Index n = 10000; n <= max_n; n *= 10) {
    const Index side = static_cast<Index>(std::llround(std::sqrt(static_cast<double>(n))));
    LatticeSpec<2> spec;
    spec.box.periodic.fill(true);
    spec.n.fill(side);
    spec.h_over_dx = 1.3;
    spec.jitter = 0.25;
    auto p = make_lattice(spec);
    for (Index i = 0; i < p.size(); ++i) {
      const Vec<2> x = p.x.col(i);
      const Vec<2> u(0.2 * std::cos(2 * M_PI * x[1]), 0.1);
      p.U.col(i) =
          Model::to_conserved(Model::primitive(1 + 0.1 * std::sin(2 * M_PI * x[0]), u,
                                               1 + 0.05 * std::cos(2 * M_PI * (x[0] + x[1]))),
                              gas);
    }
    FlowPhysics<2> phys{gas};
    phys.mu = 0.01;
    SchemeSettings s;
    SemiDiscreteOperator<2> op(p, spec.box, Boundary<2>{}, s, phys);
    auto y = op.initial_state();
    std::vector<Real> f(y.size()), g(y.size());
    const auto& nl = op.geometry().neighbors();
    const Index half_pairs = (nl.pairs() - p.size()) / 2;
    const int reps = n <= 10000 ? 200 : (n <= 100000 ? 20 : 3);
    for (int r = 0; r < rounds; ++r)
      for (bool batched : {false, true}) {
        if (paths != "both" && paths != (batched ? "table" : "per-pair")) continue;
        DiffusiveTerm<2>::batched_kernels = batched;
        op.rhs_implicit(0, y.data(), batched ? f.data() : g.data());  // warm up, table built
        Timer t;
        const double c0 = cpu_seconds();
        for (int k = 0; k < reps; ++k) op.rhs_implicit(0, y.data(), batched ? f.data() : g.data());
        const double dc = (cpu_seconds() - c0) / reps, dt = t.seconds() / reps;
        const bool same = batched && paths == "both" &&
                          std::memcmp(f.data(), g.data(), f.size() * sizeof(Real)) == 0;
        std::printf("%10ld %10ld %10s %12.4e %12.4e %10.2f %6s\n", static_cast<long>(p.size()),
                    static_cast<long>(half_pairs), batched ? "table" : "per-pair", dc, dt,
                    1e9 * dc / static_cast<double>(half_pairs),
                    batched && paths == "both" ? (same ? "yes" : "NO") : "-");
        std::fflush(stdout);
      }
  }
  return 0;
}
