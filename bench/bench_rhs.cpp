// Explicit RHS throughput of the MLS-SPH-ALE operator (particle updates per second) on a
// jittered periodic cloud (2D or 3D) with a smooth state, HLLC and linear MLS reconstruction, for
// 1 and 2 threads. Usage: bench_rhs [max_particles=1000000] [max_threads=2] [dim=2] [per_pair=0]
// (3D: 16^3, 32^3, 64^3 up to max_particles; per_pair=1 sends every pair through the per-pair
// flux code instead of the batched kernel, the A/B of the same binary)
// rhs_s is wall clock per evaluation; cpu_s is the process CPU time per evaluation (all threads),
// the figure to compare on a shared machine; updates/s/thread is particles / cpu_s. nbrs is the
// neighbour-list entries per particle (self included); kB/particle the resident memory the cloud
// and the operator (geometry, shape functions, pair table) added, over the particle count.
#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "core/timer.hpp"
#include "particles/generators.hpp"
#include "semidiscrete/operator.hpp"

using namespace mlsale;

namespace {

double resident_kb() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1024.0;
}

// A smooth state; the 2D one is the one the 2D tables in docs/performance.md were measured with.
template <int Dim>
typename Euler<Dim>::Primitive smooth_state(const Vec<Dim>& x) {
  Vec<Dim> u = Vec<Dim>::Constant(0.1);
  u[0] = 0.2 * std::cos(2 * M_PI * x[1]);
  Real s = 0;
  for (int k = 0; k < Dim; ++k) s += x[k];
  if constexpr (Dim == 3) u[2] = 0.1 * std::sin(2 * M_PI * x[2]);
  return Euler<Dim>::primitive(1 + 0.1 * std::sin(2 * M_PI * x[0]), u,
                               1 + 0.05 * std::cos(2 * M_PI * s));
}

template <int Dim>
void run(Index max_n, int max_threads) {
  using Model = Euler<Dim>;
  IdealGas gas;
  std::printf("%10s %8s %10s %7s %12s %12s %16s %18s %12s\n", "particles", "threads", "pairs",
              "nbrs", "rhs_s", "cpu_s", "updates/s", "updates/s/thread", "kB/particle");
  // 2D: 10^4, 10^5, 10^6 particles; 3D: 16^3, 32^3, 64^3 (issue 20 asks for 32^3).
  for (Index n = Dim == 3 ? 4096 : 10000; n <= max_n; n *= Dim == 3 ? 8 : 10) {
    const Index side =
        static_cast<Index>(std::llround(std::pow(static_cast<double>(n), 1.0 / Dim)));
    const double kb0 = resident_kb();
    LatticeSpec<Dim> spec;
    spec.box.periodic.fill(true);
    spec.n.fill(side);
    spec.h_over_dx = 1.3;
    spec.jitter = 0.25;
    auto p = make_lattice(spec);
    for (Index i = 0; i < p.size(); ++i)
      p.U.col(i) = Model::to_conserved(smooth_state<Dim>(p.x.col(i)), gas);
    SchemeSettings s;
    SemiDiscreteOperator<Dim> op(p, spec.box, Boundary<Dim>{}, s, {gas});
    auto yv = op.initial_state();
    std::vector<Real> f(yv.size());
    const Index pairs = op.geometry().neighbors().pairs();
    for (int threads = 1; threads <= max_threads; ++threads) {
      omp_set_num_threads(threads);
      op.rhs_explicit(0, yv.data(), f.data());  // warm up
      const double kb = (resident_kb() - kb0) / static_cast<double>(p.size());
      const int reps = n <= 10000 ? 100 : (n <= 100000 ? 10 : 2);
      Timer t;
      const double c0 = cpu_seconds();
      for (int r = 0; r < reps; ++r) op.rhs_explicit(0, yv.data(), f.data());
      const double dt = t.seconds() / reps, dc = (cpu_seconds() - c0) / reps;
      std::printf("%10ld %8d %10ld %7.1f %12.4e %12.4e %16.3e %18.3e %12.2f\n",
                  static_cast<long>(p.size()), threads, static_cast<long>(pairs),
                  static_cast<double>(pairs) / static_cast<double>(p.size()), dt, dc, p.size() / dt,
                  p.size() / dc, kb);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Index max_n = argc > 1 ? std::atol(argv[1]) : 1000000;
  const int max_threads = argc > 2 ? std::atoi(argv[2]) : 2;
  const int dim = argc > 3 ? std::atoi(argv[3]) : 2;
  const bool per_pair = argc > 4 && std::atoi(argv[4]) != 0;
  AdvectiveTerm<2>::batched_kernels = !per_pair;
  AdvectiveTerm<3>::batched_kernels = !per_pair;
  if (dim == 3)
    run<3>(max_n, max_threads);
  else
    run<2>(max_n, max_threads);
  return 0;
}
