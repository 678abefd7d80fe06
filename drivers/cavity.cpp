// cavity: lid-driven square cavity [0, L]^2 (L = 1), no-slip isothermal walls at the initial
// temperature, the lid y = L moving with u = U = 1 (or the regularised profile
// u = 16 U x^2 (L - x)^2 / L^4 with `lid = regularized`, which removes the corner velocity
// jumps), the fluid at rest at t = 0. Re = U L / nu (key `re`), lid Mach number `mach`.
// `resolution` particles across the side (a resolution^2 lattice; walls weakly, no ghosts).
//
// Runs until the steady-state criterion holds (steady.tolerance: relative change of the velocity
// field per unit time, checked every steady.interval) or t_end, the time limit. Then:
//  - u(0.5, y) and v(x, 0.5), interpolated with the run's MLS shape functions, against Ghia,
//    Ghia & Shin (1982) at their interior points (Re 100, 400, 1000; tables in reference_dir);
//    ghia_max_deviation = max |numerical - Ghia| / U over both centrelines;
//  - the primary vortex centre: the minimum of the stream function psi(x, y) = int_0^y u dy'
//    on a 129^2 grid, refined by a quadratic fit;
//  - series centreline_u, centreline_v (129 points), ghia_u, ghia_v, stream_function_min in the
//    HDF5 output (tools/plot_cavity.py draws them).
// --check: steady state reached and ghia_max_deviation <= check.ghia_max_deviation.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

#include "analysis/probe.hpp"
#include "core/data_dir.hpp"
#include "core/errors.hpp"
#include "driver/flow_case.hpp"
#include "driver/flow_physics_params.hpp"
#include "io/snapshot.hpp"
#include "scheme/scheme_settings.hpp"

using namespace mlsale;

namespace {

// Ghia et al. (1982), Table I/II: coordinate and one Reynolds-number column.
struct GhiaProfile {
  std::vector<Real> s, value;
};

GhiaProfile read_ghia(const std::string& path, Real re) {
  std::ifstream in(path);
  if (!in) throw IoError("cavity: cannot read the Ghia table '" + path + "' (key reference_dir)");
  const std::string column = std::to_string(static_cast<long>(std::lround(re)));
  std::string line;
  int col = -1;
  GhiaProfile g;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (col < 0) {  // header: s,u_Re100,u_Re400,u_Re1000
      for (std::size_t k = 1; k < cells.size(); ++k)
        if (cells[k].size() > column.size() + 3 &&
            cells[k].compare(cells[k].size() - column.size() - 2, std::string::npos,
                             "Re" + column) == 0)
          col = static_cast<int>(k);
      if (col < 0) return {};  // no column for this Reynolds number
      continue;
    }
    if (static_cast<int>(cells.size()) <= col)
      throw IoError("cavity: malformed line in '" + path + "': " + line);
    g.s.push_back(std::stod(cells[0]));
    g.value.push_back(std::stod(cells[static_cast<std::size_t>(col)]));
  }
  return g;
}

// Minimum of a function sampled on a uniform grid, refined by a quadratic through the minimum
// and its neighbours in each direction (the grid spacing bounds the correction).
struct GridMin {
  Real value = 0, x = 0, y = 0;
};

GridMin refined_min(const Eigen::MatrixXd& f, Real d) {
  Index im = 0, jm = 0;
  const Real fmin = f.minCoeff(&im, &jm);
  GridMin m{fmin, im * d, jm * d};
  auto shift = [](Real a, Real b, Real c) {
    const Real den = a - 2 * b + c;
    return den > 0 ? std::clamp(0.5 * (a - c) / den, -1.0, 1.0) : 0.0;
  };
  if (im > 0 && im + 1 < f.rows()) m.x += d * shift(f(im - 1, jm), fmin, f(im + 1, jm));
  if (jm > 0 && jm + 1 < f.cols()) m.y += d * shift(f(im, jm - 1), fmin, f(im, jm + 1));
  return m;
}

// The velocity of the final state at arbitrary points, with the run's MLS shape functions.
struct VelocitySampler {
  const ParticleSet<2>& ps;
  Box<2> box;
  Kernel W;
  int degree;
  Eigen::MatrixXd vel;
  VelocitySampler(const ParticleSet<2>& ps, const Box<2>& box, const SchemeSettings& scheme)
      : ps(ps), box(box), W(scheme.approx.kernel, 2), degree(std::max(1, scheme.approx.degree)) {
    vel.resize(2, ps.size());
    for (Index i = 0; i < ps.size(); ++i) vel.col(i) = ps.U.col(i).segment<2>(1) / ps.U(0, i);
  }
  Eigen::MatrixXd operator()(const std::vector<Vec<2>>& pts) const {
    return interpolate_at<2>(ps.x, ps.h, box, W, degree, vel, pts);
  }
};

// One centreline against Ghia's interior points (walls excluded: there the value is the boundary
// condition): rows (coordinate, Ghia, numerical) and the largest deviation, in units of U.
struct GhiaComparison {
  std::vector<std::vector<double>> rows;
  Real deviation = 0;
  std::string at;  // "u(0.5, y = ...)" or "v(x = ..., 0.5)"
};

GhiaComparison compare_ghia(const VelocitySampler& sample, const GhiaProfile& g, bool vertical,
                            Real L, Real U) {
  GhiaComparison c;
  std::vector<Vec<2>> pts;
  std::vector<Real> ref_values;
  for (std::size_t k = 0; k < g.s.size(); ++k) {
    if (g.s[k] <= 0 || g.s[k] >= 1) continue;
    pts.push_back(vertical ? Vec<2>(0.5 * L, g.s[k] * L) : Vec<2>(g.s[k] * L, 0.5 * L));
    ref_values.push_back(g.value[k]);
  }
  const Eigen::MatrixXd v = sample(pts);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const Real num = v(vertical ? 0 : 1, static_cast<Index>(k)) / U;
    c.rows.push_back({vertical ? pts[k][1] : pts[k][0], ref_values[k], num});
    if (std::abs(num - ref_values[k]) > c.deviation) {
      c.deviation = std::abs(num - ref_values[k]);
      char where[64];
      std::snprintf(where, sizeof where, vertical ? "u(0.5, y = %.4f)" : "v(x = %.4f, 0.5)",
                    vertical ? pts[k][1] : pts[k][0]);
      c.at = where;
    }
  }
  return c;
}

// The primary vortex centre: the minimum of the stream function psi = int_0^y u dy' (trapezoid)
// on a 129^2 grid (clockwise vortex under a lid moving in +x).
GridMin primary_vortex(const VelocitySampler& sample, Real L) {
  const int ng = 129;
  const Real d = L / (ng - 1);
  std::vector<Vec<2>> grid;
  for (int i = 0; i < ng; ++i)
    for (int j = 0; j < ng; ++j) grid.emplace_back(i * d, j * d);
  const Eigen::MatrixXd ug = sample(grid);
  Eigen::MatrixXd psi = Eigen::MatrixXd::Zero(ng, ng);
  for (int i = 0; i < ng; ++i)
    for (int j = 1; j < ng; ++j)
      psi(i, j) = psi(i, j - 1) + 0.5 * d * (ug(0, i * ng + j - 1) + ug(0, i * ng + j));
  return refined_min(psi, d);
}

// The cavity's results from the final state (see the top of this file): centrelines, the
// comparison with Ghia et al., the primary vortex; report, summary and series.
class CavityResults : public Observer<2> {
 public:
  struct Setup {
    Box<2> box;
    Real L = 1, U = 1, re = 100;
    bool regularized = false;
    GhiaProfile gu, gv;  // empty: no Ghia data at this Re
  };
  explicit CavityResults(Setup s) : s_(std::move(s)) {}
  void observe(const RunView<2>&) override {}
  void write_results(const RunView<2>& end, RunOutputs& out) override;
  bool have_ghia() const { return !s_.gu.s.empty() && !s_.gv.s.empty(); }
  // Largest centreline deviation from Ghia (in U) after the run; -1 before or without Ghia.
  Real deviation() const { return deviation_; }

 private:
  void report_vortex(std::ostream& out, const GridMin& vc, Index particles) const;
  Setup s_;
  Real deviation_ = -1;
};

void CavityResults::report_vortex(std::ostream& out, const GridMin& vc, Index particles) const {
  char line[200];
  out << "\ncavity at Re " << s_.re << ", " << (s_.regularized ? "regularized" : "uniform")
      << " lid, " << particles << " particles\n";
  std::snprintf(line, sizeof line, "primary vortex: psi_min %.6f at (%.4f, %.4f)", vc.value, vc.x,
                vc.y);
  out << line;
  // Ghia et al.'s primary vortex (their Table V) at the Reynolds numbers they tabulate.
  struct GhiaVortex {
    Real re, psi, x, y;
  };
  for (const GhiaVortex& g :
       {GhiaVortex{100, -0.103423, 0.6172, 0.7344}, GhiaVortex{400, -0.113909, 0.5547, 0.6055},
        GhiaVortex{1000, -0.117929, 0.5313, 0.5625}})
    if (std::abs(s_.re - g.re) < 1e-9 * g.re) {
      std::snprintf(line, sizeof line, "  [Ghia Re %g: %.6f at (%.4f, %.4f)]", g.re, g.psi, g.x,
                    g.y);
      out << line;
    }
  out << "\n";
}

void CavityResults::write_results(const RunView<2>& end, RunOutputs& out) {
  const ParticleSet<2>& ps = end.particles();
  // The scheme the run resolved for its cloud (its degree may be scheme.irregular_degree).
  const VelocitySampler sample(ps, s_.box, end.op().scheme());
  const Real L = s_.L, U = s_.U;
  // Centrelines on 129 points (Ghia's grid) for the plots.
  const int nc = 129;
  std::vector<Vec<2>> vert, horiz;
  for (int k = 0; k < nc; ++k) {
    const Real s = L * k / (nc - 1);
    vert.emplace_back(0.5 * L, s);
    horiz.emplace_back(s, 0.5 * L);
  }
  const Eigen::MatrixXd uv = sample(vert), uh = sample(horiz);
  std::vector<std::vector<double>> cu, cv;
  for (int k = 0; k < nc; ++k) {
    cu.push_back({vert[k][1], uv(0, k) / U});
    cv.push_back({horiz[k][0], uh(1, k) / U});
  }
  GhiaComparison ghia_u, ghia_v;
  std::string deviation_at;
  if (have_ghia()) {
    ghia_u = compare_ghia(sample, s_.gu, true, L, U);
    ghia_v = compare_ghia(sample, s_.gv, false, L, U);
    const bool v_larger = ghia_v.deviation > ghia_u.deviation;
    deviation_ = v_larger ? ghia_v.deviation : ghia_u.deviation;
    deviation_at = v_larger ? ghia_v.at : ghia_u.at;
  }
  const GridMin vc = primary_vortex(sample, L);

  report_vortex(out.report, vc, ps.size());
  JsonValue centre = JsonValue::array();
  centre.push(vc.x);
  centre.push(vc.y);
  out.summary.set("vortex_center", centre);
  out.summary.set("psi_min", vc.value);
  if (have_ghia()) {
    char line[200];
    out.report << "centreline   coordinate      Ghia  numerical  deviation\n";
    for (auto [name, rows] : {std::pair<const char*, const GhiaComparison*>{"u(0.5,y)", &ghia_u},
                              {"v(x,0.5)", &ghia_v}})
      for (const auto& r : rows->rows) {
        std::snprintf(line, sizeof line, "%-10s %12.4f %9.5f %10.5f %10.5f\n", name, r[0], r[1],
                      r[2], r[2] - r[1]);
        out.report << line;
      }
    out.report << "ghia_max_deviation " << deviation_ << " U at " << deviation_at << "\n";
    out.summary.set("ghia_max_deviation", deviation_);
    out.summary.set("ghia_max_deviation_at", deviation_at);
    out.metrics.push_back({"ghia_max_deviation", deviation_});
  }
  if (out.writer) {
    out.writer->write_series("centreline_u", {"y", "u"}, cu);
    out.writer->write_series("centreline_v", {"x", "v"}, cv);
    if (have_ghia()) {
      out.writer->write_series("ghia_u", {"y", "u_ghia", "u"}, ghia_u.rows);
      out.writer->write_series("ghia_v", {"x", "v_ghia", "v"}, ghia_v.rows);
    }
    std::map<std::string, double> numbers = {
        {"re", s_.re}, {"psi_min", vc.value}, {"vortex_x", vc.x}, {"vortex_y", vc.y}};
    if (have_ghia()) numbers["ghia_max_deviation"] = deviation_;
    out.writer->write_summary(numbers);
  }
}

}  // namespace

int main(int argc, char** argv) {
  DriverSpec spec;
  spec.name = "cavity";
  spec.description = "lid-driven square cavity to steady state, against Ghia, Ghia & Shin (1982)";
  spec.declare = [](Params& p) {
    declare_common_parameters(p, 64, 200.0);
    declare_flow_physics_parameters(p, {100.0, "Reynolds number U L / nu (lid speed, side)", 1e-3,
                                        1e5, 0.1, "Mach number of the lid speed", 1e-3, 0.3});
    p.declare_string("lid", "uniform", "lid velocity: uniform (Ghia's) or regularized 16x^2(1-x)^2",
                     {"uniform", "regularized"});
    p.declare_string("reference_dir", data_dir() + "/cases/cavity/reference",
                     "folder with ghia1982_u_vertical_centerline.csv and "
                     "ghia1982_v_horizontal_centerline.csv");
    p.declare_real("check.ghia_max_deviation", 0.02,
                   "--check: largest centreline deviation from Ghia, in units of U", 0.0, 10.0);
    declare_steady_parameters(p, 1e-4, 0.5);
  };
  spec.run = [](DriverContext& ctx) {
    Params& p = ctx.params;
    const Real L = 1, U = 1;
    const ReferenceFlow flow = reference_flow_from_parameters(p, U, L);
    const Real re = flow.re, p0 = flow.pressure();
    const bool regularized = p.get_string("lid") == "regularized";
    const std::string ref = p.get_string("reference_dir");
    const GhiaProfile gu = read_ghia(ref + "/ghia1982_u_vertical_centerline.csv", re);
    const GhiaProfile gv = read_ghia(ref + "/ghia1982_v_horizontal_centerline.csv", re);
    const bool have_ghia = !gu.s.empty() && !gv.s.empty();
    if (!have_ghia)
      ctx.report() << "cavity: Ghia et al. tabulate Re 100, 400, 1000 only; no comparison at Re "
                   << re << "\n";
    // The low-Mach correction at the walls lowers their acoustic damping to about rho |u|; on
    // coarse clouds at high Re that breaks the flow (docs/riemann.md): Re 1000 at 64^2 (cell
    // Reynolds number Re/N = 15.6) never gets steady and deviates 0.0665 U from Ghia, at 32^2
    // (31) the vortex sits at the wall; Re 400 at 64^2 (6.25) is fine. cases/cavity/re1000.toml
    // uses thornber_pairs, which keeps the walls' full damping (0.0129 U at 64^2).
    const Real cell_re = re / static_cast<Real>(p.get_int("resolution"));
    if (scheme_from_parameters(p).low_mach == LowMachFix::thornber && cell_re > 10)
      std::cerr << "cavity: warning: Re / resolution = " << cell_re
                << " with scheme.low_mach = thornber: the wall low-Mach correction is known to "
                   "break the cavity flow here (docs/riemann.md); use --set "
                   "scheme.low_mach=thornber_pairs or --case cases/cavity/re1000.toml\n";

    FlowCase<2> fc;
    fc.box.hi = Vec<2>(L, L);
    fc.box.periodic = {false, false};
    fc.reference_length = L;
    fc.physics = flow.physics<2>();  // rho0 = 1
    const Real T0 = flow.temperature();
    for (auto& s : fc.sides) {
      s.type = BoundaryType::no_slip_wall;
      s.temperature = T0;
    }
    fc.sides[3].velocity = Vec<2>(U, 0.0);
    if (regularized)
      fc.wall_velocity = [=](const Vec<2>& x, int side) {
        const Real s = x[0] / L;
        return side == 3 ? Vec<2>(16 * U * s * s * (1 - s) * (1 - s), 0.0) : Vec<2>::Zero();
      };
    fc.initial = [=](const Vec<2>&) { return Euler<2>::primitive(1.0, Vec<2>::Zero(), p0); };

    const auto results = std::make_shared<CavityResults>(
        CavityResults::Setup{fc.box, L, U, re, regularized, gu, gv});
    fc.observers.push_back(results);
    const FlowResult<2> r = run_flow_case<2>(ctx, fc);
    if (!r.steady && r.steady_solve)
      ctx.report() << "check: the steady solve did not converge (see its report above)\n";
    else if (!r.steady)
      ctx.report() << "check: steady state not reached by t_end = " << r.t_end
                   << " (raise t_end or steady.tolerance)\n";
    if (!have_ghia) return r.steady;
    const Real tol = p.get_real("check.ghia_max_deviation"), deviation = results->deviation();
    ctx.report() << "check: ghia_max_deviation " << deviation << (deviation <= tol ? " <= " : " > ")
                 << tol << "\n";
    return r.steady && deviation <= tol;
  };
  return run_driver(argc, argv, spec);
}
