#pragma once
// run_driver(): the command line, parameter resolution, error-to-exit-code mapping and the run
// summary shared by every executable in drivers/. A driver supplies its parameters and a body;
// it never parses argv or writes its own time loop.
#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "io/json.hpp"
#include "params/params.hpp"

namespace mlsale {

// Exit codes (docs/exit-codes.md): 0 success, 1 internal error, 2 configuration, 3 I/O,
// 4 geometry (MLS basis, neighbours), 5 numerical failure during a run, 6 interrupted by a
// signal (checkpoint written), 7 --check failed (the run completed but missed its tolerance).
constexpr int exit_check_failed = 7;

struct DriverContext {
  std::string name;
  Params params;
  std::string case_file;
  std::string out_dir;  // empty: no files written
  bool force = false;
  std::string restart;  // --restart FILE[:INDEX] (empty: start from the initial condition)
  bool check = false;
  JsonValue summary = JsonValue::object();  // drivers add error norms and statistics
  // Named error measures of this run (e.g. density_l2), tabulated with observed orders by
  // --ladder, which reruns the case at several resolutions.
  std::vector<std::pair<std::string, double>> metrics;

  // out_dir/<name>.<ext>; throws if no output directory was given.
  std::string output_path(const std::string& ext) const;
  bool writes_output() const { return !out_dir.empty(); }
  // Human-readable report: stdout, or stderr when --summary-json keeps stdout for the JSON line.
  std::ostream& report() const;
  bool summary_json = false;
  // MPI runs: ranks other than 0 report nothing (report() is a null stream), print no summary
  // and write no files; rank 0 speaks for the run.
  bool quiet = false;
};

struct DriverSpec {
  std::string name;
  std::string description;     // first line of --help
  bool time_dependent = true;  // declares t_end, scheme.*, integrator.*, output.*
  std::function<void(Params&)> declare;
  // Runs the case; returns whether the --check criteria hold (ignored without --check).
  std::function<bool(DriverContext&)> run;
};

int run_driver(int argc, char** argv, const DriverSpec& spec);

// Keys every time-dependent driver accepts (resolution, t_end, jitter, seed, scheme.*,
// integrator.*, output.*), with the given defaults for resolution and t_end.
void declare_common_parameters(Params& p, long resolution, double t_end);

// Keys of the viscous drivers: re (Reynolds number, re_doc names its velocity and length), mach
// (mach_doc names its velocity), prandtl, and check.velocity_rel (relative L2 velocity error).
void declare_viscous_parameters(Params& p, double re, const std::string& re_doc,
                                const std::string& mach_doc, double check_velocity_rel);
// Keys of the channel drivers (walls at y = 0 and H, periodic in x): t_diffusion,
// wall_temperature, strip_width.
void declare_channel_parameters(Params& p);
// Keys of steady-state runs: steady.tolerance (stop when the relative change of the velocity
// field per unit time, ||u(t) - u(t - dt_s)|| / (dt_s ||u(t)||), falls below it; 0: run to
// t_end) and steady.interval (dt_s, the time between checks). t_end becomes the time limit.
void declare_steady_parameters(Params& p, double tolerance, double interval);
// Sets t_end = t_diffusion * diffusion_time unless the user gave t_end > 0.
void resolve_diffusion_time(Params& p, double diffusion_time);

}  // namespace mlsale
