// mls_convergence: accuracy of the MLS shape functions on jittered clouds.
//
// For f(x, y) = sin(2.1 x + 0.3) cos(1.7 y - 0.2) + 0.3 x y^2 on the unit square (bounded, so
// supports are truncated at the walls, or periodic with a periodic f), this driver builds
// jittered lattices at `levels` resolutions starting from `resolution` particles per side,
// computes the MLS approximation of f and of grad f at every particle for each degree
// 1..degree_max, and prints a convergence table with the observed orders (volume-weighted L2
// and max norms). Expected: value order p + 1, gradient order p (on lattices odd p gains one).
// --check exits with code 7 unless every gradient order is at least p - 0.2.
//
//   mls_convergence --case cases/mls_convergence/default.toml --out out
#include <cmath>
#include <iostream>

#include "analysis/convergence_table.hpp"
#include "analysis/mls_test_function.hpp"
#include "approx/mls.hpp"
#include "driver/driver.hpp"
#include "particles/generators.hpp"
#include "scheme/scheme_settings.hpp"

using namespace mlsale;

namespace {

bool run(DriverContext& ctx) {
  const Params& p = ctx.params;
  const int degree_max = static_cast<int>(p.get_int("degree_max"));
  const Index n0 = p.get_int("resolution");
  const int levels = static_cast<int>(p.get_int("levels"));
  const bool periodic = p.get_bool("periodic");
  const MlsTestFunction f{periodic};
  const Kernel W(kernel_type_from_string(p.get_string("kernel")), 2);

  ConvergenceTable table({"degree"}, {"L2(value)", "L2(grad)", "Linf(grad)"});
  for (int degree = 1; degree <= degree_max; ++degree) {
    SchemeSettings s;
    s.approx.degree = degree;
    s.h_over_dx = p.get_real("h_over_dx");
    for (int level = 0; level < levels; ++level) {
      const Index n = n0 << level;
      LatticeSpec<2> spec;
      spec.box.periodic = {periodic, periodic};
      spec.n = {n, n};
      spec.h_over_dx = s.effective_h_over_dx();
      spec.jitter = p.get_real("jitter");
      spec.seed = static_cast<std::uint64_t>(p.get_int("seed"));
      const auto cloud = make_lattice(spec);
      NeighborList<2> nl;
      nl.build(spec.box, cloud.x, cloud.h, W.kappa(), 0.0);
      ShapeFunctions<2> sf;
      s.approx.kernel = W.type();
      compute_shape_functions<2>(cloud.x, cloud.volume, cloud.h, nl, W, s.approx, sf);
      Real ev = 0, eg = 0, eg_max = 0, vol = 0;
      for (Index i = 0; i < cloud.size(); ++i) {
        Real v = 0;
        Vec<2> g = Vec<2>::Zero();
        for (Index k = nl.begin(i); k < nl.end(i); ++k) {
          const Real fj = f.value(cloud.x.col(nl.neighbor(k)));
          v += sf.value[k] * fj;
          g += sf.grad.col(k) * fj;
        }
        const Vec<2> xi = cloud.x.col(i);
        ev += cloud.volume[i] * std::pow(v - f.value(xi), 2);
        const Real e = (g - f.gradient(xi)).norm();
        eg += cloud.volume[i] * e * e;
        eg_max = std::max(eg_max, e);
        vol += cloud.volume[i];
      }
      table.add_row({std::to_string(degree)}, 1.0 / static_cast<Real>(n), cloud.size(),
                    {std::sqrt(ev / vol), std::sqrt(eg / vol), eg_max});
    }
  }
  std::cout << "MLS approximation of f and grad f on " << (periodic ? "periodic" : "bounded")
            << " jittered clouds (jitter " << p.get_real("jitter") << ", kernel "
            << p.get_string("kernel") << ")\n\n";
  table.print(std::cout);
  if (ctx.writes_output()) {
    table.write_csv(ctx.output_path("csv"));
    std::cout << "\nwrote " << ctx.output_path("csv") << "\n";
  }
  bool ok = true;
  JsonValue orders = JsonValue::object();
  for (int degree = 1; degree <= degree_max; ++degree) {
    const Real og = table.final_order({std::to_string(degree)}, 1);
    const Real ov = table.final_order({std::to_string(degree)}, 0);
    JsonValue o = JsonValue::object();
    o.set("value", ov);
    o.set("gradient", og);
    orders.set("degree_" + std::to_string(degree), o);
    if (!(og >= degree - 0.2)) {
      ok = false;
      std::cerr << "check: degree " << degree << " gradient order " << og << " < " << degree - 0.2
                << "\n";
    }
  }
  ctx.summary.set("observed_orders", orders);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "mls_convergence";
  spec.description = "convergence of MLS values and gradients on jittered clouds, per degree";
  spec.time_dependent = false;
  spec.declare = [](Params& p) {
    p.declare_int("resolution", 12, "particles per side of the coarsest cloud", 4, 4096);
    p.declare_int("levels", 4, "number of resolutions (each doubles the previous)", 2, 8);
    p.declare_int("degree_max", 3, "highest MLS degree (tables for 1..degree_max)", 1, 3);
    p.declare_real("jitter", 0.25, "random displacement, fraction of the spacing", 0.0, 0.49);
    p.declare_int("seed", 1, "random seed of the jitter", 0, 1L << 62);
    p.declare_bool("periodic", false, "periodic box (else bounded: truncated supports at walls)");
    p.declare_string("kernel", "wendland_c4", "smoothing kernel",
                     {"wendland_c2", "wendland_c4", "quintic_spline", "gaussian"});
    p.declare_real("h_over_dx", 0.0, "smoothing length / spacing (0: per-degree default)", 0.0,
                   6.0);
  };
  spec.run = run;
  return run_driver(argc, argv, spec);
}
