// Test helper for the CLI tests (tests/cli.cmake):
//   snapshot_tool readback FILE [MIN_COUNT]   every complete snapshot's fields read back
//   snapshot_tool compare A B RTOL [FIELD..]  last snapshots of A and B: same time and, per
//                                             field, max |a - b| <= RTOL * max |a| (0: bitwise)
//   snapshot_tool compare_states A B RTOL [FIELD..]  the same at any times (two runs to one
//                                             steady state: a steady solve, a time march)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "io/snapshot.hpp"

using namespace mlsale;

int readback(const std::string& path, long min_count) {
  SnapshotReader r(path);
  std::printf("%s: %zu complete snapshots, %zu incomplete\n", path.c_str(), r.count(),
              r.incomplete());
  for (std::size_t i = 0; i < r.count(); ++i) {
    for (const auto& name : r.field_names(i)) {
      if (name == "kind")
        (void)r.read_int_field(i, name);
      else
        (void)r.read_field(i, name);
    }
    std::printf("  %zu: t = %.17g\n", i, r.time(i));
  }
  if (static_cast<long>(r.count()) < min_count) {
    std::printf("expected at least %ld complete snapshots\n", min_count);
    return 1;
  }
  return 0;
}

int compare(const std::string& a, const std::string& b, double rtol,
            std::vector<std::string> fields, bool same_time = true) {
  SnapshotReader ra(a), rb(b);
  if (ra.count() == 0 || rb.count() == 0) {
    std::printf("no complete snapshots\n");
    return 1;
  }
  const std::size_t ia = ra.count() - 1, ib = rb.count() - 1;
  int rc = 0;
  if (same_time && ra.time(ia) != rb.time(ib)) {
    std::printf("times differ: %.17g vs %.17g\n", ra.time(ia), rb.time(ib));
    rc = 1;
  }
  if (fields.empty()) fields = {"conserved", "position", "volume", "density", "pressure"};
  for (const auto& f : fields) {
    const Field fa = ra.read_field(ia, f), fb = rb.read_field(ib, f);
    if (fa.data.size() != fb.data.size()) {
      std::printf("%s: sizes differ\n", f.c_str());
      rc = 1;
      continue;
    }
    double diff = 0, scale = 0;
    std::size_t differing = 0;
    for (std::size_t k = 0; k < fa.data.size(); ++k) {
      diff = std::max(diff, std::abs(fa.data[k] - fb.data[k]));
      scale = std::max(scale, std::abs(fa.data[k]));
      differing += std::memcmp(&fa.data[k], &fb.data[k], sizeof(double)) != 0;
    }
    const bool ok = rtol == 0 ? differing == 0 : diff <= rtol * scale;
    std::printf("%-10s max |a-b| = %.3e (max |a| %.3e), %zu values not bit-identical: %s\n",
                f.c_str(), diff, scale, differing, ok ? "ok" : "FAIL");
    if (!ok) rc = 1;
  }
  return rc;
}

int main(int argc, char** argv) {
  try {
    if (argc >= 3 && std::string(argv[1]) == "readback")
      return readback(argv[2], argc > 3 ? std::atol(argv[3]) : 1);
    if (argc >= 5 && std::string(argv[1]) == "compare")
      return compare(argv[2], argv[3], std::atof(argv[4]),
                     std::vector<std::string>(argv + 5, argv + argc));
    if (argc >= 5 && std::string(argv[1]) == "compare_states")
      return compare(argv[2], argv[3], std::atof(argv[4]),
                     std::vector<std::string>(argv + 5, argv + argc), false);
  } catch (const std::exception& e) {
    std::printf("error: %s\n", e.what());
    return 2;
  }
  std::printf(
      "usage: snapshot_tool readback FILE [MIN] | compare A B RTOL [FIELD...] | "
      "compare_states A B RTOL [FIELD...]\n");
  return 2;
}
