// Checkpoint/restart building blocks: --restart parsing, output preflight, snapshot restart
// attributes, Params::load_string, the signal flag and the integrator's stop flag.
#include <catch2/catch.hpp>

#include <signal.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/errors.hpp"
#include "driver/restart.hpp"
#include "io/snapshot.hpp"
#include "observers/checkpoint.hpp"
#include "observers/signals.hpp"
#include "params/params.hpp"
#include "support/tmp_dir.hpp"
#include "time/integrator.hpp"

using namespace mlsale;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

// What a default IntegratorSettings was before its defaults became the declared keys' (method
// auto, order 0 = 3, cfl 0.5): these tests were written against explicit, order 4, cfl 1.
IntegratorSettings base_settings() {
  IntegratorSettings s;
  s.method = IntegratorMethod::explicit_;
  s.order = 4;
  s.cfl_safety = 1;
  return s;
}

fs::path tmp_dir() { return testing::test_tmp_dir("checkpoint"); }

struct Decay : OdeSystem {
  Index size() const override { return 1; }
  void rhs_explicit(Real, const Real* y, Real* ydot) override { ydot[0] = -y[0]; }
};

}  // namespace

TEST_CASE("--restart FILE[:INDEX] parsing", "[checkpoint]") {
  CHECK(parse_restart("run.h5").path == "run.h5");
  CHECK(parse_restart("run.h5").index == -1);
  CHECK(parse_restart("run.h5:3").path == "run.h5");
  CHECK(parse_restart("run.h5:3").index == 3);
  CHECK(parse_restart("run.h5:-2").index == -2);
  CHECK(parse_restart("dir:x/run.h5").path == "dir:x/run.h5");  // no index: a colon in a name
  CHECK(parse_restart(":3").path == ":3");                      // a file named ":3"
  CHECK_THROWS_AS(parse_restart(""), ConfigError);
}

TEST_CASE("preflight_output refuses clobbering and unusable directories", "[checkpoint]") {
  const fs::path dir = tmp_dir();
  const fs::path file = dir / "pre.h5";
  fs::remove(file);
  CHECK_NOTHROW(preflight_output(file.string(), false, ""));
  std::ofstream(file) << "x";
  CHECK_THROWS_WITH(preflight_output(file.string(), false, ""), Contains("pass --force"));
  CHECK_NOTHROW(preflight_output(file.string(), true, ""));
  CHECK_THROWS_AS(preflight_output(file.string(), true, file.string()), ConfigError);
  CHECK_THROWS_AS(preflight_output((dir / "missing" / "x.h5").string(), true, ""), IoError);
}

TEST_CASE("snapshot attributes round trip; reserved names are refused", "[checkpoint]") {
  const fs::path file = tmp_dir() / "attrs.h5";
  fs::remove(file);
  fs::remove(fs::path(file).replace_extension(".xdmf"));
  {
    SnapshotWriter w(file.string(), RootAttributes{}, false);
    SnapshotData s;
    s.fields.push_back({"volume", {1.0, 2.0}, 1});
    s.attributes["last_dt"] = 0.125;
    s.attributes["steps"] = 42;
    w.write_snapshot(0.5, s);
    SnapshotData bad = s;
    bad.attributes["complete"] = 1;
    CHECK_THROWS_AS(w.write_snapshot(1.0, bad), Error);
  }
  SnapshotReader r(file.string());
  REQUIRE(r.count() == 1);
  CHECK(r.has_attribute(0, "last_dt"));
  CHECK(!r.has_attribute(0, "nope"));
  CHECK(r.attribute(0, "last_dt") == 0.125);
  CHECK(r.attribute(0, "steps") == 42);
  CHECK_THROWS_AS(r.attribute(0, "nope"), IoError);
  // No restart fields: read_restart says so instead of failing later.
  CHECK_THROWS_WITH(read_restart<2>(file.string()), Contains("restart"));
}

TEST_CASE("a step count outside long's range is a bad restart attribute", "[checkpoint]") {
  // Found by the fuzzer: converting -1.45e308 to long was undefined behaviour.
  for (double steps : {-1.45253e308, 1e300, 2.5, -1.0}) {
    const fs::path file = tmp_dir() / "bad_steps.h5";
    fs::remove(file);
    fs::remove(fs::path(file).replace_extension(".xdmf"));
    {
      SnapshotWriter w(file.string(), RootAttributes{}, false);
      SnapshotData s;
      s.fields.push_back({"volume", {1.0, 2.0}, 1});
      s.attributes["last_dt"] = 0.125;
      s.attributes["steps"] = steps;
      w.write_snapshot(0.5, s);
    }
    INFO("steps = " << steps);
    CHECK_THROWS_WITH(read_restart<2>(file.string()), Contains("bad restart attributes"));
  }
}

TEST_CASE("Params::load_string reads back to_toml", "[checkpoint]") {
  Params p;
  p.declare_real("t_end", 1.0, "t");
  p.declare_string("integrator.method", "auto", "m", {"auto", "explicit"});
  p.apply_override("t_end=0.1");
  p.apply_override("integrator.method=explicit");
  Params q;
  q.declare_real("t_end", 1.0, "t");
  q.declare_string("integrator.method", "auto", "m", {"auto", "explicit"});
  q.load_string(p.to_toml(), "file.h5:/@parameters");
  CHECK(q.to_toml() == p.to_toml());
  CHECK_THROWS_WITH(q.load_string("t_end = [", "file.h5:/@parameters"),
                    Contains("file.h5:/@parameters"));
}

TEST_CASE("SIGTERM sets the interrupt flag and stops the integrator after a step",
          "[checkpoint][signal]") {
  Decay sys;
  IntegratorSettings s = base_settings();
  s.fixed_dt = 0.01;
  Integrator integ(sys, 0.0, {1.0}, s);
  integ.set_stop_flag(interrupt_flag());
  {
    const InterruptHandlers handlers;
    CHECK(interrupt_signal() == 0);
    REQUIRE(raise(SIGTERM) == 0);  // with the handler installed the process survives
    CHECK(interrupt_signal() == SIGTERM);
    const Real t = integ.advance_to(1.0);
    CHECK(t == Approx(0.01));  // one step, then back to the caller
    CHECK(integ.stats().steps == 1);
  }
  clear_interrupt();
  CHECK(integ.advance_to(1.0) == 1.0);
  CHECK(signal_name(SIGINT) == "SIGINT");
}

TEST_CASE("resume_output_clock replays the run loop's output times", "[checkpoint]") {
  Real next = 0.1;
  for (int k = 0; k < 7; ++k) next += 0.1;  // the run loop after 7 outputs
  CHECK(resume_output_clock(0.7 + 1e-15, 0.1, 0.1) == next);
  CHECK(resume_output_clock(0.0, 0.1, 0.1) == 0.1);
  CHECK(resume_output_clock(5.0, 1.0, 0.0) == 1.0);  // no step: no endless loop
}
