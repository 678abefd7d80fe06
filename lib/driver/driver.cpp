#include "driver/driver.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>

#include <unistd.h>

#include "analysis/convergence_table.hpp"
#include "core/errors.hpp"
#include "core/timer.hpp"
#include "core/version.hpp"
#include "driver/flow_physics_params.hpp"
#include "driver/output_settings.hpp"
#include "driver/plots.hpp"
#include "driver/restart.hpp"
#include "observers/checkpoint.hpp"
#include "parallel/communicator.hpp"
#include "scheme/scheme_settings.hpp"
#include "time/integrator_settings.hpp"

namespace mlsale {

namespace {

void print_usage(const DriverSpec& spec, const Params& p) {
  std::cout
      << spec.name << ": " << spec.description << "\n\n"
      << "usage: " << spec.name
      << " [--case FILE] [--set key=value]... [--scheme PRESET] [--out DIR] [--force]\n"
      << "       [--restart FILE[:INDEX]] [--summary-json] [--check] [--plot] [--help]\n\n"
      << "  --case FILE       TOML case file (cases/" << spec.name << "/*.toml)\n"
      << "  --set key=value   override one parameter (repeatable, applied after --case)\n"
      << "  --scheme PRESET   same as --set scheme.preset=PRESET\n"
      << "  --out DIR         write DIR/" << spec.name
      << ".h5 (+ .xdmf, .csv where the case has tables)\n"
      << "  --force           overwrite existing output files\n"
      << "  --restart FILE[:INDEX]  continue from the last (or INDEX-th) complete snapshot of\n"
      << "                    FILE, with its parameters (--set still applies); exact with\n"
      << "                    integrator.fixed_dt\n"
      << "  --summary-json    print the run summary as one JSON line on stdout\n"
      << "  --check           exit with code 7 if the case's accuracy check fails\n"
      << "  --ladder N1,N2,.. rerun at these resolutions and print errors with observed orders\n"
      << "  --plot            after the run, DIR/" << spec.name
      << "_field.png (speed on the last snapshot) and\n"
      << "                    DIR/" << spec.name
      << "_series.png (the stored series), drawn by tools/mlsale_tools\n"
      << "  --plot-field NAME the same, coloured by NAME (density, pressure, ...)\n\n"
      << "parameters:\n"
      << p.help();
}

std::string value_text(const Params& p, const std::string& key) {
  switch (p.type(key)) {
    case Params::Type::Real:
      return std::to_string(p.get_real(key));
    case Params::Type::Int:
      return std::to_string(p.get_int(key));
    case Params::Type::Bool:
      return p.get_bool(key) ? "true" : "false";
    default:
      return p.get_string(key);
  }
}

std::string need_value(int& a, int argc, char** argv) {
  if (a + 1 >= argc) throw ConfigError(std::string("option ") + argv[a] + " needs a value");
  return argv[++a];
}

std::vector<long> parse_ladder(const std::string& s) {
  std::vector<long> v;
  std::size_t pos = 0;
  while (pos < s.size()) {
    const std::size_t comma = s.find(',', pos);
    const std::string item =
        s.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    char* end = nullptr;
    const long n = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || n < 2)
      throw ConfigError("--ladder expects resolutions like 32,64,128; got '" + s + "'");
    v.push_back(n);
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  if (v.size() < 2) throw ConfigError("--ladder needs at least two resolutions");
  return v;
}

// Reruns the case at each resolution (no files, so the runs do not overwrite each other) and
// prints every metric with its observed order, h = 1 / resolution.
bool run_ladder(const DriverSpec& spec, DriverContext& ctx, const std::vector<long>& ladder) {
  std::unique_ptr<ConvergenceTable> table;
  std::vector<std::string> names;
  bool passed = true;
  const std::string out_dir = ctx.out_dir;
  ctx.out_dir.clear();
  JsonValue runs = JsonValue::array();
  for (long n : ladder) {
    ctx.params.apply_override("resolution=" + std::to_string(n));
    ctx.metrics.clear();
    passed = spec.run(ctx) && passed;
    if (!table) {
      for (auto& m : ctx.metrics) names.push_back(m.first);
      table = std::make_unique<ConvergenceTable>(std::vector<std::string>{}, names);
    }
    std::vector<Real> values;
    JsonValue run = JsonValue::object();
    run.set("resolution", n);
    for (auto& m : ctx.metrics) {
      values.push_back(m.second);
      run.set(m.first, m.second);
    }
    if (values.size() != names.size()) throw Error("metrics changed between ladder runs");
    runs.push(run);
    table->add_row({}, 1.0 / static_cast<Real>(n), n, values);
  }
  std::ostream& out = ctx.report();
  out << "\nconvergence ladder (h = 1 / resolution; `particles` column = resolution)\n";
  table->print(out);
  if (!out_dir.empty()) {
    ctx.out_dir = out_dir;
    table->write_csv(ctx.output_path("ladder.csv"));
    out << "wrote " << ctx.output_path("ladder.csv") << "\n";
  }
  JsonValue orders = JsonValue::object();
  const Real min_order =
      ctx.params.is_declared("check.min_order") ? ctx.params.get_real("check.min_order") : 0.0;
  for (std::size_t c = 0; c < names.size(); ++c) {
    const Real order = table->order(table->rows() - 1, c);
    orders.set(names[c], order);
    if (min_order > 0) {
      const bool ok = order >= min_order;
      out << "check: observed order of " << names[c] << " " << order << (ok ? " >= " : " < ")
          << min_order << "\n";
      passed = passed && ok;
    }
  }
  ctx.summary.set("ladder", runs);
  ctx.summary.set("observed_orders", orders);
  return passed;
}

}  // namespace

std::string DriverContext::output_path(const std::string& ext) const {
  if (out_dir.empty()) throw Error("output_path called without --out");
  return (std::filesystem::path(out_dir) / (name + "." + ext)).string();
}

std::ostream& DriverContext::report() const {
  if (quiet) {
    static std::ostream null_stream(nullptr);  // badbit: every output is dropped
    return null_stream;
  }
  return summary_json ? std::cerr : std::cout;
}

void declare_common_parameters(Params& p, long resolution, double t_end) {
  p.declare_int("resolution", resolution,
                "particles across the case's reference length (see the driver's --help)", 2,
                100000);
  p.declare_real("t_end", t_end, "final time", 0.0, 1e12);
  p.declare_real("jitter", 0.0, "initial random displacement, fraction of the spacing", 0.0, 0.49);
  p.declare_int("seed", 1, "random seed of the jitter", 0, 1L << 62);
  p.declare_real("check.min_order", 0.0,
                 "--check with --ladder: smallest observed order of every error measure over the "
                 "last two resolutions (0: not checked)",
                 0.0, 20.0);
  p.declare_string("initial_from", "",
                   "HDF5 output of an earlier run of this case: its last snapshot, interpolated "
                   "onto this cloud, replaces the initial condition (grid sequencing; t restarts "
                   "at 0)");
  declare_scheme_parameters(p);
  // The struct's defaults are the declared ones (integrator_settings.hpp).
  integrator_settings_table().declare(p, IntegratorSettings{});
  pseudo_transient_settings_table().declare(p, PseudoTransientSettings{});
  output_settings_table().declare(p, OutputSettings{});
}

void declare_viscous_parameters(Params& p, double re, const std::string& re_doc,
                                const std::string& mach_doc, double check_velocity_rel) {
  FlowPhysicsKeys keys;  // the common ranges, mach 0.1
  keys.re = re;
  keys.re_doc = re_doc;
  keys.mach_doc = mach_doc;
  declare_flow_physics_parameters(p, keys);
  p.declare_real("check.velocity_rel", check_velocity_rel,
                 "--check: largest relative velocity L2 error", 0.0, 1e3);
}

void declare_channel_parameters(Params& p) {
  p.declare_real("t_diffusion", 0.1, "final time in diffusion times H^2/nu (if t_end = 0)", 0.0,
                 1e6);
  p.declare_real("wall_temperature", 0.0, "wall temperature (<= 0: adiabatic walls)", 0.0, 1e6);
  p.declare_int("strip_width", 6, "particles along the periodic direction", 4, 64);
}

void declare_steady_parameters(Params& p, double tolerance, double interval) {
  steady_settings_table().declare(p, SteadySettings{tolerance, interval});
}

void resolve_diffusion_time(Params& p, double diffusion_time) {
  if (p.get_real("t_end") > 0) return;
  char buf[64];
  std::snprintf(buf, sizeof buf, "t_end=%.17g", p.get_real("t_diffusion") * diffusion_time);
  p.apply_override(buf);
}

namespace {

// What the command line asks for besides the context's fields (design §2: --case, --set,
// --scheme, --out, --check, ...). The --set and --scheme overrides keep their order.
struct CommandLine {
  std::vector<std::string> sets;
  bool help = false;
  std::vector<long> ladder;
  std::string plot_field;  // --plot / --plot-field: the field of the picture (empty: no pictures)
};

CommandLine parse_command_line(int argc, char** argv, DriverContext& ctx) {
  CommandLine cl;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--help" || arg == "-h")
      cl.help = true;
    else if (arg == "--case")
      ctx.case_file = need_value(a, argc, argv);
    else if (arg == "--set")
      cl.sets.push_back(need_value(a, argc, argv));
    else if (arg == "--scheme")
      cl.sets.push_back("scheme.preset=" + need_value(a, argc, argv));
    else if (arg == "--out")
      ctx.out_dir = need_value(a, argc, argv);
    else if (arg == "--force")
      ctx.force = true;
    else if (arg == "--restart")
      ctx.restart = need_value(a, argc, argv);
    else if (arg == "--summary-json")
      ctx.summary_json = true;
    else if (arg == "--check")
      ctx.check = true;
    else if (arg == "--ladder")
      cl.ladder = parse_ladder(need_value(a, argc, argv));
    else if (arg == "--plot")
      cl.plot_field = "speed";
    else if (arg == "--plot-field")
      cl.plot_field = need_value(a, argc, argv);
    else
      throw ConfigError("unknown option '" + arg + "' (see --help)");
  }
  return cl;
}

// The parameters of the run: the restart file's or the case file's, then the --set overrides;
// then the output directory, created.
void resolve_parameters(const DriverSpec& spec, DriverContext& ctx, const CommandLine& cl) {
  if (!ctx.restart.empty()) {
    if (!spec.time_dependent) throw ConfigError("--restart: " + spec.name + " has no time loop");
    if (!ctx.case_file.empty())
      throw ConfigError(
          "--restart takes the parameters from the restart file; drop --case "
          "and change single keys with --set");
    if (!cl.ladder.empty()) throw ConfigError("--restart and --ladder exclude each other");
    ctx.params.load_string(restart_parameters(ctx.restart),
                           parse_restart(ctx.restart).path + ":/@parameters");
  }
  if (!cl.plot_field.empty() && ctx.out_dir.empty())
    throw ConfigError("--plot draws from the run's file: give --out DIR as well");
  if (!ctx.case_file.empty()) ctx.params.load_file(ctx.case_file);
  // The cloud of a restart comes from the file: keys that built it cannot change.
  std::vector<std::pair<std::string, std::string>> frozen;
  if (!ctx.restart.empty())
    for (const char* k : {"resolution", "jitter", "seed", "strip_width"})
      if (ctx.params.is_declared(k)) frozen.emplace_back(k, value_text(ctx.params, k));
  for (const auto& s : cl.sets) ctx.params.apply_override(s);
  for (const auto& [k, v] : frozen)
    if (value_text(ctx.params, k) != v)
      throw ConfigError("--restart: " + k + " = " + v + " in the restart file cannot change (got " +
                        value_text(ctx.params, k) + "); the particles come from the file");
  if (!ctx.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(ctx.out_dir, ec);
    if (ec || !std::filesystem::is_directory(ctx.out_dir))
      throw IoError("cannot create output directory '" + ctx.out_dir +
                    "': " + (ec ? ec.message() : "not a directory"));
    if (::access(ctx.out_dir.c_str(), W_OK | X_OK) != 0)
      throw IoError("output directory '" + ctx.out_dir + "' is not writable");
  }
}

}  // namespace

int run_driver(int argc, char** argv, const DriverSpec& spec) {
  // Under mpirun (a build with MLSALE_MPI): MPI for the whole run; rank 0 speaks for it.
  const parallel::Session mpi(&argc, &argv);
  DriverContext ctx;
  ctx.name = spec.name;
  ctx.quiet = !parallel::is_root();
  // Errors are reported by every rank that meets them, marked with its rank.
  const std::string who = parallel::world_size() > 1
                              ? spec.name + " [rank " + std::to_string(parallel::world_rank()) + "]"
                              : spec.name;
  const Timer wall;
  const double cpu0 = cpu_seconds();
  try {
    if (spec.declare) spec.declare(ctx.params);
    const CommandLine cl = parse_command_line(argc, argv, ctx);
    if (cl.help) {
      print_usage(spec, ctx.params);
      return 0;
    }
    resolve_parameters(spec, ctx, cl);
    const bool passed = cl.ladder.empty() ? spec.run(ctx) : run_ladder(spec, ctx, cl.ladder);
    ctx.summary.set("driver", spec.name);
    ctx.summary.set("version", MLSALE_VERSION);
    ctx.summary.set("case_file", ctx.case_file);
    ctx.summary.set("parameters", ctx.params.to_toml());
    ctx.summary.set("wall_seconds", wall.seconds());
    ctx.summary.set("cpu_seconds", cpu_seconds() - cpu0);
    if (ctx.check) ctx.summary.set("check_passed", passed);
    if (ctx.summary_json && !ctx.quiet) std::cout << ctx.summary.dump() << std::endl;
    // Pictures also of a run that missed its check: they show how.
    if (!cl.plot_field.empty() && !ctx.quiet) plot_run(ctx, cl.plot_field);
    if (ctx.check && !passed) {
      if (!ctx.quiet) std::cerr << spec.name << ": check failed (see the error report above)\n";
      return exit_check_failed;
    }
    return 0;
  } catch (const Error& e) {
    // Exit code 6 is an orderly stop (checkpoint written), not an error.
    std::cerr << who << (e.exit_code() == 6 ? ": " : ": error: ") << e.what() << "\n";
    return e.exit_code();
  } catch (const std::exception& e) {
    std::cerr << who << ": internal error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace mlsale
