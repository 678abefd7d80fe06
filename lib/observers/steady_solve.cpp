#include "observers/steady_solve.hpp"

#include <cstdio>

#include "io/snapshot.hpp"

namespace mlsale {

template <int Dim>
std::vector<std::string> equation_names() {
  std::vector<std::string> n{"mass"};
  const char* axis[] = {"x", "y", "z"};
  for (int a = 0; a < Dim; ++a) n.push_back(std::string("momentum_") + axis[a]);
  n.push_back("energy");
  return n;
}

const char* to_string(SteadyReport::Outcome o) {
  switch (o) {
    case SteadyReport::Outcome::running:
      return "running";
    case SteadyReport::Outcome::converged:
      return "converged";
    case SteadyReport::Outcome::stalled:
      return "stalled";
    case SteadyReport::Outcome::failed:
      return "failed";
  }
  return "unknown";
}

template <int Dim>
void SteadySolve<Dim>::start(const RunView<Dim>&) {
  wall_.reset();
  last_line_ = 0;
}

template <int Dim>
void SteadySolve<Dim>::line(const SteadyReport& r, const IntegratorStats& st) const {
  const auto names = equation_names<Dim>();
  std::fprintf(stderr, "%s: steady iteration %ld, residual %.3e (", driver_.c_str(), r.iterations,
               r.residual);
  for (std::size_t c = 0; c < r.residuals.size(); ++c)
    std::fprintf(stderr, "%s%s %.2e", c ? ", " : "", c < names.size() ? names[c].c_str() : "?",
                 r.residuals[c]);
  std::fprintf(
      stderr,
      "; stop below %.1e), CFL %.3g, GMRES %.1f per iteration, %ld factorisations, wall %.1f s\n",
      tolerance_, r.cfl,
      r.iterations > 0 ? static_cast<double>(st.linear_iters) / r.iterations : 0.0,
      st.linear_setups, wall_.seconds());
}

template <int Dim>
void SteadySolve<Dim>::observe(const RunView<Dim>& v) {
  const SteadyReport* r = v.steady_report();
  if (!r) return;
  done_ = r->done();
  if (!(seconds_ > 0) || wall_.seconds() - last_line_ <= seconds_) return;
  last_line_ = wall_.seconds();
  line(*r, v.stats());
}

template <int Dim>
void SteadySolve<Dim>::finish(const RunView<Dim>& v) {
  if (const SteadyReport* r = v.steady_report()) report_ = *r;
}

template <int Dim>
void SteadySolve<Dim>::write_results(const RunView<Dim>& end, RunOutputs& out) {
  const SteadyReport& r = report_;
  const IntegratorStats st = end.stats();
  out.summary.set("steady", converged());
  out.summary.set("steady_outcome", to_string(r.outcome));
  out.summary.set("steady_iterations", static_cast<double>(r.iterations));
  out.summary.set("steady_residual", r.residual);
  if (!r.reason.empty()) out.summary.set("steady_reason", r.reason);
  char buf[256];
  if (converged())
    std::snprintf(buf, sizeof buf,
                  "steady state: converged in %ld iterations, residual %.3e <= %.1e "
                  "(steady.residual_tolerance); %ld GMRES iterations (%.1f per Newton step), "
                  "%ld factorisations\n",
                  r.iterations, r.residual, tolerance_, st.linear_iters,
                  r.iterations > 0 ? static_cast<double>(st.linear_iters) / r.iterations : 0.0,
                  st.linear_setups);
  else
    std::snprintf(buf, sizeof buf, "steady state NOT reached (%s): ", to_string(r.outcome));
  out.report << buf;
  if (!converged()) {
    out.report << r.reason << "\n";
    // The one known cause of a plateau: a closed domain whose discrete operator does not
    // conserve mass has no steady state at the fixed mass the solve holds (docs/steady.md).
    const SchemeSettings& sc = end.op().scheme();
    if (r.outcome == SteadyReport::Outcome::stalled && end.op().closed_domain() &&
        r.first_equation_imbalance > 0.5 && sc.flux == FluxForm::g_minus_fi &&
        sc.area != AreaForm::closed)
      out.report << "  hint: the mass residual is a net leak (|sum| / sum|.| = "
                 << r.first_equation_imbalance
                 << "): in this closed domain the g_minus_fi flux with scheme.area = '"
                 << to_string(sc.area)
                 << "' does not conserve mass at the walls, so no steady state of the initial "
                    "mass exists; scheme.area = \"closed\" conserves it (docs/steady.md)\n";
  }
  out.metrics.push_back({"steady_iterations", static_cast<double>(r.iterations)});
  if (out.writer && !r.history.empty()) {
    std::vector<std::string> cols{"iteration", "wall_seconds", "cfl", "residual"};
    for (const std::string& n : equation_names<Dim>()) cols.push_back("residual_" + n);
    cols.push_back("gmres_iterations");
    if (r.history.front().size() == cols.size())
      out.writer->write_series("steady_residual_history", cols, r.history);
  }
}

template std::vector<std::string> equation_names<2>();
template std::vector<std::string> equation_names<3>();
template class SteadySolve<2>;
template class SteadySolve<3>;

}  // namespace mlsale
