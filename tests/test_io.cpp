#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

#include "core/errors.hpp"
#include "io/json.hpp"
#include "io/snapshot.hpp"
#include "support/tmp_dir.hpp"

using namespace mlsale;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

fs::path tmp_dir() { return testing::test_tmp_dir("io"); }

fs::path fresh(const std::string& name) {
  fs::path p = tmp_dir() / name;
  fs::remove(p);
  fs::remove(fs::path(p).replace_extension(".xdmf"));
  return p;
}

RootAttributes attrs(int dim = 2) {
  RootAttributes a;
  a.case_name = "taylor_green";
  a.dim = dim;
  a.scheme_toml = "[scheme]\nriemann = 'hllc'\n";
  a.version = "0.1.0-test";
  a.parameters_toml = std::string(100000, 'p');  // bigger than the 64 KiB compact-attr limit
  return a;
}

// Values that depend on snapshot k and particle i, with bits that text formatting would lose.
SnapshotData make_data(int k, std::size_t n, int dim = 2) {
  SnapshotData d;
  auto field = [&](const std::string& name, int comps, double salt) {
    Field f{name, std::vector<double>(n * comps), comps};
    for (std::size_t j = 0; j < f.data.size(); ++j)
      f.data[j] = std::sin(salt + 0.37 * j + 1.1 * k) / 3.0 + k;
    d.fields.push_back(std::move(f));
  };
  field("position", dim, 0.1);
  field("volume", 1, 0.2);
  field("density", 1, 0.3);
  field("velocity", dim, 0.4);
  field("pressure", 1, 0.5);
  field("temperature", 1, 0.6);
  field("smoothing_length", 1, 0.7);
  IntField kind{"kind", std::vector<int>(n)};
  for (std::size_t i = 0; i < n; ++i) kind.data[i] = static_cast<int>((i + k) % 3);
  d.int_fields.push_back(std::move(kind));
  return d;
}

void check_snapshot(const SnapshotReader& r, std::size_t i, const SnapshotData& expect) {
  for (const auto& f : expect.fields) {
    INFO("snapshot " << i << " field " << f.name);
    Field got = r.read_field(i, f.name);
    CHECK(got.components == f.components);
    CHECK(got.data == f.data);
  }
  for (const auto& f : expect.int_fields) CHECK(r.read_int_field(i, f.name).data == f.data);
}

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "<no exception>";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST_CASE("snapshots, root attributes, summary and series round-trip exactly", "[io]") {
  const fs::path path = fresh("roundtrip.h5");
  {
    SnapshotWriter w(path.string(), attrs(), false);
    for (int k = 0; k < 3; ++k)
      CHECK(w.write_snapshot(0.25 * k + 1e-17, make_data(k, 50)) == std::size_t(k));
    // any field names, not just the usual ones; a zero-row snapshot is still a snapshot
    SnapshotData extra;
    extra.fields.push_back(Field{"vorticity", {1.5, -2.5}, 1});
    extra.fields.push_back(Field{"stress", {1, 2, 3, 4, 5, 6, 7, 8}, 4});
    w.write_snapshot(9.0, extra);
    w.write_snapshot(10.0, SnapshotData{});
    w.write_series("forces", {"time", "fx", "fy"}, {{0.0, 1.0, 2.0}, {0.1, 1.5, 2.5}});
    w.write_series("forces", {"time", "fx", "fy"}, {{0.2, 1.75, 2.75}});
    w.write_series("forces", {"time", "fx", "fy"}, {});
    w.write_summary({{"steps", 120}, {"wall_seconds", 1.0 / 3.0}}, {{"status", "ok"}});
    w.write_summary({{"steps", 121}}, {});  // replaces
    CHECK(w.count() == 5);
    CHECK_THROWS_AS(w.write_series("forces", {"time", "fx"}, {}), Error);
    CHECK_THROWS_AS(w.write_series("forces", {"time", "fx", "fy"}, {{1.0}}), Error);
  }
  SnapshotReader r(path.string());
  REQUIRE(r.count() == 5);
  CHECK(r.incomplete() == 0);
  for (int k = 0; k < 3; ++k) {
    CHECK(r.time(k) == 0.25 * k + 1e-17);
    check_snapshot(r, k, make_data(k, 50));
  }
  CHECK(r.field_names(0) == std::vector<std::string>{"density", "kind", "position", "pressure",
                                                     "smoothing_length", "temperature", "velocity",
                                                     "volume"});
  CHECK(r.read_field(3, "stress").components == 4);
  CHECK(r.read_field(3, "vorticity").data == std::vector<double>{1.5, -2.5});
  CHECK(r.field_names(4).empty());
  CHECK(r.time(4) == 10.0);

  CHECK(r.root_attribute("case") == "taylor_green");
  CHECK(r.root_attribute("dim") == "2");
  CHECK(r.dim() == 2);
  CHECK(r.root_attribute("scheme") == attrs().scheme_toml);
  CHECK(r.root_attribute("version") == "0.1.0-test");
  CHECK(r.root_attribute("parameters") == attrs().parameters_toml);
  CHECK_THROWS_AS(r.root_attribute("nope"), IoError);

  Summary s = r.summary();
  CHECK(s.numbers.at("steps") == 121);
  CHECK(s.numbers.at("wall_seconds") == 1.0 / 3.0);
  CHECK(s.strings.at("status") == "ok");

  Series f = r.read_series("forces");
  CHECK(f.columns == std::vector<std::string>{"time", "fx", "fy"});
  CHECK(f.rows ==
        std::vector<std::vector<double>>{{0.0, 1.0, 2.0}, {0.1, 1.5, 2.5}, {0.2, 1.75, 2.75}});

  std::string msg = message_of([&] { r.read_field(0, "missing"); });
  CHECK_THAT(msg, Contains("/snapshots/000000/missing"));
  CHECK_THAT(msg, Contains("roundtrip.h5"));
  CHECK_THROWS_AS(r.read_int_field(0, "density"), IoError);
  CHECK_THROWS_AS(r.read_field(0, "kind"), IoError);
  CHECK_THROWS_AS(r.time(5), Error);
}

TEST_CASE("invalid snapshot data is rejected before the file is touched", "[io]") {
  const fs::path path = fresh("invalid.h5");
  SnapshotWriter w(path.string(), attrs(), false);
  SnapshotData bad_rows = make_data(0, 10);
  bad_rows.fields[1].data.pop_back();
  CHECK_THROWS_AS(w.write_snapshot(0, bad_rows), Error);
  SnapshotData bad_comps = make_data(0, 10);
  bad_comps.fields[3].components = 3;  // 20 values are not N×3
  CHECK_THROWS_AS(w.write_snapshot(0, bad_comps), Error);
  SnapshotData dup = make_data(0, 10);
  dup.fields.push_back(dup.fields[1]);
  CHECK_THROWS_AS(w.write_snapshot(0, dup), Error);
  CHECK(w.count() == 0);
  w.write_snapshot(0, make_data(0, 10));
  CHECK(SnapshotReader(path.string()).count() == 1);
}

TEST_CASE("XDMF sidecar describes every snapshot", "[io]") {
  const fs::path path = fresh("sidecar.h5");
  SnapshotWriter w(path.string(), attrs(), false);
  CHECK(w.xdmf_path() == fs::path(path).replace_extension(".xdmf").string());
  w.write_snapshot(0.5, make_data(0, 7));
  w.write_snapshot(1.5, make_data(1, 7));
  const std::string x = slurp(w.xdmf_path());
  CHECK_THAT(x, Contains("CollectionType=\"Temporal\""));
  CHECK_THAT(x, Contains("<Time Value=\"1.5\"/>"));
  CHECK_THAT(x, Contains("TopologyType=\"Polyvertex\" NumberOfElements=\"7\""));
  CHECK_THAT(x, Contains("GeometryType=\"XY\""));
  CHECK_THAT(x, Contains("sidecar.h5:/snapshots/000001/position"));
  CHECK_THAT(x, Contains("Name=\"velocity\" AttributeType=\"Vector\""));
  CHECK_THAT(x, Contains("Name=\"density\" AttributeType=\"Scalar\""));
  CHECK_THAT(x, Contains("Dimensions=\"7\" NumberType=\"Int\""));
  CHECK_FALSE(fs::exists(w.xdmf_path() + ".tmp"));

  const fs::path p3 = fresh("sidecar3.h5");
  SnapshotWriter w3(p3.string(), attrs(3), false);
  w3.write_snapshot(0.0, make_data(0, 4, 3));
  CHECK_THAT(slurp(w3.xdmf_path()), Contains("GeometryType=\"XYZ\""));
  CHECK_THAT(slurp(w3.xdmf_path()), Contains("Dimensions=\"4 3\""));
}

TEST_CASE("existing file is not clobbered without force", "[io]") {
  const fs::path path = fresh("clobber.h5");
  {
    SnapshotWriter w(path.string(), attrs(), false);
    w.write_snapshot(0.0, make_data(0, 5));
  }
  std::string msg = message_of([&] { SnapshotWriter w(path.string(), attrs(), false); });
  CHECK_THAT(msg, Contains("clobber.h5"));
  CHECK_THAT(msg, Contains("exists; pass --force to overwrite"));
  CHECK_THROWS_AS(SnapshotWriter(path.string(), attrs(), false), IoError);
  CHECK(SnapshotReader(path.string()).count() == 1);  // untouched
  { SnapshotWriter w(path.string(), attrs(), true); }
  CHECK(SnapshotReader(path.string()).count() == 0);
}

TEST_CASE("unwritable or missing output directory names the directory", "[io]") {
  const fs::path missing = tmp_dir() / "no_such_dir" / "run.h5";
  std::string msg = message_of([&] { SnapshotWriter w(missing.string(), attrs(), false); });
  CHECK_THAT(msg, Contains((tmp_dir() / "no_such_dir").string()));
  CHECK_THROWS_AS(SnapshotWriter(missing.string(), attrs(), false), IoError);

  const fs::path file = tmp_dir() / "plain_file";
  std::ofstream(file) << "x";
  CHECK_THROWS_AS(SnapshotWriter((file / "run.h5").string(), attrs(), false), IoError);

  const fs::path ro = tmp_dir() / "read_only";
  fs::create_directories(ro);
  ::chmod(ro.c_str(), 0555);
  if (::geteuid() != 0) {  // root writes anywhere; the check above still covers the message
    msg = message_of([&] { SnapshotWriter w((ro / "run.h5").string(), attrs(), false); });
    CHECK_THAT(msg, Contains(ro.string()));
    CHECK_THAT(msg, Contains("not writable"));
  }
  ::chmod(ro.c_str(), 0755);
}

TEST_CASE("reader on a missing or non-HDF5 file names the path", "[io]") {
  const fs::path missing = tmp_dir() / "missing.h5";
  fs::remove(missing);
  CHECK_THROWS_AS(SnapshotReader(missing.string()), IoError);
  CHECK_THAT(message_of([&] { SnapshotReader r(missing.string()); }), Contains(missing.string()));
  const fs::path text = tmp_dir() / "not_hdf5.h5";
  std::ofstream(text) << "this is not HDF5\n";
  CHECK_THROWS_AS(SnapshotReader(text.string()), IoError);
  CHECK_THAT(message_of([&] { SnapshotReader r(text.string()); }), Contains(text.string()));
}

// The writer is SIGKILLed at an arbitrary point while writing snapshot after snapshot; every
// snapshot it marked complete must read back bit for bit. Several kill delays vary where in the
// write the kill lands.
TEST_CASE("a killed writer leaves every complete snapshot readable", "[io][kill]") {
  const std::size_t n = 20000;  // ~2.6 MB per snapshot, so kills often land mid-write
  std::size_t total_incomplete = 0;
  const char* trials_env = std::getenv("MLSALE_KILL_TRIALS");
  const int trials = trials_env ? std::atoi(trials_env) : 4;
  for (int trial = 0; trial < trials; ++trial) {
    const fs::path path = fresh("killed_" + std::to_string(trial) + ".h5");
    const pid_t pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      int code = 0;
      try {
        SnapshotWriter w(path.string(), attrs(), false);
        for (int k = 0;; ++k) {
          w.write_snapshot(0.5 * k, make_data(k, n));
          w.write_series("progress", {"k"}, {{double(k)}});
        }
      } catch (...) {
        code = 3;
      }
      ::_exit(code);  // never return into Catch2 in the child
    }
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    std::size_t seen = 0;
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      REQUIRE(::waitpid(pid, &status, WNOHANG) == 0);  // child still writing
      try {
        seen = SnapshotReader(path.string()).count();
      } catch (const std::exception&) {
        // the file may not exist yet or be mid-update; keep polling
      }
      if (seen >= 3) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(7 * (trial % 8)));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    REQUIRE(seen >= 3);
    CHECK(WIFSIGNALED(status));

    SnapshotReader r(path.string());
    INFO("trial " << trial << ": " << r.count() << " complete, " << r.incomplete()
                  << " incomplete");
    REQUIRE(r.count() >= 3);
    CHECK(r.incomplete() <= 1);
    total_incomplete += r.incomplete();
    for (std::size_t i = 0; i < r.count(); ++i) {
      CHECK(r.time(i) == 0.5 * i);
      check_snapshot(r, i, make_data(static_cast<int>(i), n));
    }
    CHECK(r.root_attribute("case") == "taylor_green");
    if (std::getenv("MLSALE_KILL_REPORT"))
      WARN("kill trial " << trial << ": " << r.count() << " complete snapshots, " << r.incomplete()
                         << " incomplete group(s)");
  }
}

TEST_CASE("JSON escaping and number formatting", "[io][json]") {
  CHECK(json_quote("plain") == "\"plain\"");
  CHECK(json_quote("a\"b\\c") == "\"a\\\"b\\\\c\"");
  CHECK(json_quote("line\nnext\ttab\r\b\f") == "\"line\\nnext\\ttab\\r\\b\\f\"");
  CHECK(json_quote(std::string("\x01\x1f", 2)) == "\"\\u0001\\u001f\"");
  CHECK(json_quote("π ≈ 3.14") == "\"π ≈ 3.14\"");
  // Shortest text that reads back as the same double: the summary's readers (bench/, tools/)
  // parse it with Python's json, which must get every bit back.
  CHECK(json_number(0.1) == "0.1");
  CHECK(json_number(1.0) == "1.0");
  CHECK(json_number(-2.5e-300) == "-2.5e-300");
  CHECK(json_number(1e21) == "1e+21");
  for (double v : {1.0 / 3.0, 0.1 + 0.2, 1.5e-4, 2.0 / 3.0 * 1e-17, 6.02214076e23,
                   std::numeric_limits<double>::max(), std::numeric_limits<double>::min(),
                   std::numeric_limits<double>::denorm_min(), -std::nextafter(1.0, 2.0)})
    CHECK(std::strtod(json_number(v).c_str(), nullptr) == v);
  CHECK(json_number(std::numeric_limits<double>::quiet_NaN()) == "null");
  CHECK(json_number(std::numeric_limits<double>::infinity()) == "null");
  CHECK(json_number(-std::numeric_limits<double>::infinity()) == "null");

  JsonValue errors = JsonValue::object();
  errors.set("L2", 1.5e-4).set("Linf", std::numeric_limits<double>::infinity());
  JsonValue orders = JsonValue::array();
  orders.push(2.0).push(JsonValue()).push("x");
  JsonValue root = JsonValue::object();
  root.set("case", "tgv \"2d\"")
      .set("steps", std::size_t{120})
      .set("ok", true)
      .set("errors", errors)
      .set("orders", orders)
      .set("empty", JsonValue::object())
      .set("none", JsonValue::array());
  root.set("ok", false);  // replaces in place
  CHECK(root.dump() ==
        "{\"case\":\"tgv \\\"2d\\\"\",\"steps\":120,\"ok\":false,"
        "\"errors\":{\"L2\":0.00015,\"Linf\":null},"
        "\"orders\":[2.0,null,\"x\"],\"empty\":{},\"none\":[]}");
  CHECK_THROWS_AS(JsonValue(1.0).set("a", 1), Error);
  CHECK_THROWS_AS(JsonValue::object().push(1), Error);
  CHECK_THROWS_AS(JsonValue().set("a", 1), Error);  // a null does not become an object
  CHECK_THROWS_AS(JsonValue().push(1), Error);
  // Invalid UTF-8 is replaced, so the line stays valid JSON; copies are deep.
  CHECK(json_quote("a\xff!") == "\"a\xef\xbf\xbd!\"");
  JsonValue copy = root;
  copy.set("ok", true);
  CHECK(root.dump().find("\"ok\":false") != std::string::npos);
  CHECK(copy.dump().find("\"ok\":true") != std::string::npos);
  JsonValue moved = std::move(copy);
  CHECK(moved.dump() != "null");
}
