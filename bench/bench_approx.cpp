// Throughput of neighbour search and shape-function construction (pairs per second) on jittered
// 2D clouds, for 1 and 2 threads. Usage: bench_approx [max_particles=1000000] [degree=1]
#include <omp.h>

#include <cstdio>
#include <cstdlib>

#include "approx/mls.hpp"
#include "core/timer.hpp"
#include "particles/generators.hpp"

using namespace mlsale;

int main(int argc, char** argv) {
  const Index max_n = argc > 1 ? std::atol(argv[1]) : 1000000;
  const int degree = argc > 2 ? std::atoi(argv[2]) : 1;
  std::printf("%10s %8s %10s %14s %14s %14s\n", "particles", "threads", "pairs", "search_s",
              "search_pairs/s", "shape_pairs/s");
  for (Index n = 10000; n <= max_n; n *= 10) {
    const Index side = static_cast<Index>(std::llround(std::sqrt(static_cast<double>(n))));
    Box<2> box;
    box.periodic = {true, true};
    LatticeSpec<2> spec;
    spec.box = box;
    spec.n = {side, side};
    spec.h_over_dx = degree <= 1 ? 1.3 : (degree == 2 ? 1.6 : 2.0);
    spec.jitter = 0.25;
    auto p = make_lattice(spec);
    Kernel W(KernelType::wendland_c4, 2);
    ApproxSettings s;
    s.degree = degree;
    for (int threads : {1, 2}) {
      omp_set_num_threads(threads);
      NeighborList<2> nl;
      ShapeFunctions<2> sf;
      const int reps = n <= 100000 ? 5 : 1;
      double ts = 1e30, tm = 1e30;
      for (int r = 0; r < reps; ++r) {
        Timer t;
        nl.build(box, p.x, p.h, W.kappa(), 0.0);
        ts = std::min(ts, t.seconds());
        t.reset();
        compute_shape_functions<2>(p.x, p.volume, p.h, nl, W, s, sf);
        tm = std::min(tm, t.seconds());
      }
      std::printf("%10ld %8d %10ld %14.4f %14.3e %14.3e\n", static_cast<long>(p.size()), threads,
                  static_cast<long>(nl.pairs()), ts, nl.pairs() / ts, nl.pairs() / tm);
    }
  }
  return 0;
}
