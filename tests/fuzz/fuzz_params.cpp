// libFuzzer target: the case-file parser. The input is written to a file and loaded with
// Params::load_file into a registry like a flow driver's (every type, ranges, choices, nested
// tables). Expected failures are mlsale::Error (ConfigError, IoError); anything else escaping,
// a crash, or a to_toml text that does not load back to itself is a bug.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/errors.hpp"
#include "params/params.hpp"

using mlsale::Params;

namespace {

Params registry() {
  Params p;
  p.declare_int("resolution", 100, "particles", 2, 100000);
  p.declare_real("t_end", 0.2, "final time", 0.0, 1e12);
  p.declare_real("jitter", 0.0, "jitter", 0.0, 0.49);
  p.declare_int("seed", 1, "seed", 0, 1L << 62);
  p.declare_int("strip_width", 8, "strip", 6, 64);
  p.declare_bool("periodic", false, "periodic box");
  p.declare_real("check.density_l1", 3e-3, "check", 0.0, 1e3);
  p.declare_string("scheme.preset", "mls-sph-ale", "preset", {"mls-sph-ale", "sph", "fpm"});
  p.declare_string("scheme.riemann", "hllc", "solver", {"hllc", "roe", "rusanov", "central"});
  p.declare_string("scheme.limiter", "none", "limiter", {"none", "barth_jespersen", "venkat"});
  p.declare_real("scheme.h_over_dx", 0.0, "h/dx", 0.0, 10.0);
  p.declare_int("scheme.degree", 1, "degree", 0, 3);
  p.declare_string("integrator.method", "auto", "method", {"auto", "explicit", "imex"});
  p.declare_string("integrator.table", "", "ARKODE table");
  p.declare_real("integrator.rtol", 1e-6, "rtol", 1e-14, 1.0);
  p.declare_real("integrator.fixed_dt", 0.0, "fixed step", 0.0, 1e12);
  p.declare_int("integrator.max_steps", 10000000, "steps", 1, 1L << 40);
  p.declare_real("output.interval", 0.0, "interval", 0.0, 1e12);
  p.declare_real("physics.viscosity.mu", 0.0, "viscosity (three levels)", 0.0, Params::kInf);
  return p;
}

std::string temp_path() {
  static std::string path = [] {
    char buf[] = "/tmp/mlsale_fuzz_params_XXXXXX";
    const int fd = mkstemp(buf);
    if (fd < 0) std::abort();
    close(fd);
    return std::string(buf);
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = temp_path();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) std::abort();
  if (size) std::fwrite(data, 1, size, f);
  std::fclose(f);

  Params p = registry();
  const std::string before = p.to_toml();
  try {
    p.load_file(path);
  } catch (const mlsale::Error&) {
    if (p.to_toml() != before) std::abort();  // all-or-nothing: a failed load changes nothing
    return 0;
  }
  // Round trip: the resolved values as TOML load back to the same values.
  const std::string text = p.to_toml();
  Params q = registry();
  q.load_string(text, "round trip");
  if (q.to_toml() != text) {
    std::fprintf(stderr, "round trip differs:\n%s\n---\n%s\n", text.c_str(), q.to_toml().c_str());
    std::abort();
  }
  // The last line as a --set assignment.
  const std::string in(reinterpret_cast<const char*>(data), size);
  const std::size_t nl = in.rfind('\n');
  try {
    p.apply_override(nl == std::string::npos ? in : in.substr(nl + 1));
  } catch (const mlsale::Error&) {
  }
  return 0;
}
