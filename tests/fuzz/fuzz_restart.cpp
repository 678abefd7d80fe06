// libFuzzer target: the HDF5 restart reader (SnapshotReader and read_restart<2>).
//
// Default mode, structure-aware: the input drives the HDF5 API to write a well-formed HDF5
// file with arbitrary *content*: root attributes (dim, parameters) present, absent or of the
// wrong type; snapshot groups with gaps, odd names, missing or wrong `complete` / `time` /
// `steps` / `last_dt` attributes; datasets with the restart field names or others, float, int
// or string types, ranks 1-3, any shape, NaNs. Everything our reader decides is exercised;
// expected failures are mlsale::Error.
//
// MLSALE_FUZZ_RAW=1: the input bytes are the file. That mode mostly fuzzes libhdf5's decoder,
// which is not ours: HDF5 1.10.8 crashes within seconds (NULL dereference in H5A__close from
// H5Aget_name_by_idx on a corrupted attribute table; see docs/exit-codes.md), so CI runs the
// structure-aware mode only.
#include <fuzzer/FuzzedDataProvider.h>
#include <hdf5.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "driver/restart.hpp"
#include "io/snapshot.hpp"
#include "observers/checkpoint.hpp"

namespace {

std::string temp_path() {
  static std::string path = [] {
    char buf[] = "/tmp/mlsale_fuzz_restart_XXXXXX";
    const int fd = mkstemp(buf);
    if (fd < 0) std::abort();
    close(fd);
    return std::string(buf);
  }();
  return path;
}

const char* const kNames[] = {"position",       "volume",  "smoothing_length", "conserved", "kind",
                              "position_state", "density", "velocity",         "pressure"};
const char* const kAttrs[] = {"time", "complete", "steps", "last_dt", "dim", "parameters"};

void write_attr(FuzzedDataProvider& in, hid_t obj, const std::string& name) {
  const int kind = in.ConsumeIntegralInRange(0, 3);
  hid_t space = H5Screate(H5S_SCALAR);
  if (kind == 0) {  // float64
    const double v = in.ConsumeBool() ? in.ConsumeFloatingPoint<double>()
                                      : static_cast<double>(in.ConsumeIntegralInRange(-2, 100));
    hid_t a = H5Acreate2(obj, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT);
    if (a >= 0) H5Awrite(a, H5T_NATIVE_DOUBLE, &v), H5Aclose(a);
  } else if (kind == 1) {  // int64
    const long long v = in.ConsumeIntegralInRange<long long>(-3, 5);
    hid_t a = H5Acreate2(obj, name.c_str(), H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT);
    if (a >= 0) H5Awrite(a, H5T_NATIVE_LLONG, &v), H5Aclose(a);
  } else if (kind == 2) {  // variable-length string
    const std::string s = in.ConsumeRandomLengthString(200);
    const char* p = s.c_str();
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    hid_t a = H5Acreate2(obj, name.c_str(), t, space, H5P_DEFAULT, H5P_DEFAULT);
    if (a >= 0) H5Awrite(a, t, &p), H5Aclose(a);
    H5Tclose(t);
  }  // kind 3: absent
  H5Sclose(space);
}

void write_dataset(FuzzedDataProvider& in, hid_t g, const std::string& name) {
  const int rank = in.ConsumeIntegralInRange(1, 3);
  hsize_t dims[3] = {1, 1, 1};
  std::size_t count = 1;
  for (int r = 0; r < rank; ++r) {
    dims[r] = in.ConsumeIntegralInRange<hsize_t>(0, r == 0 ? 40 : 5);
    count *= dims[r];
  }
  const bool as_int = in.ConsumeIntegralInRange(0, 3) == 0;
  hid_t space = H5Screate_simple(rank, dims, nullptr);
  hid_t d = H5Dcreate2(g, name.c_str(), as_int ? H5T_STD_I32LE : H5T_IEEE_F64LE, space, H5P_DEFAULT,
                       H5P_DEFAULT, H5P_DEFAULT);
  if (d >= 0 && count > 0) {
    if (as_int) {
      std::vector<int> v(count);
      for (auto& x : v) x = in.ConsumeIntegralInRange(-1, 3);
      H5Dwrite(d, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    } else {
      std::vector<double> v(count);
      const bool raw = in.ConsumeBool();
      for (auto& x : v)
        x = raw ? in.ConsumeFloatingPoint<double>() : in.ConsumeFloatingPointInRange(0.01, 2.0);
      H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    }
  }
  if (d >= 0) H5Dclose(d);
  H5Sclose(space);
}

bool build_file(FuzzedDataProvider& in, const std::string& path) {
  hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) return false;
  write_attr(in, f, "dim");
  write_attr(in, f, "parameters");
  if (in.ConsumeBool()) {
    hid_t snaps = H5Gcreate2(f, "snapshots", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const int groups = in.ConsumeIntegralInRange(0, 4);
    for (int k = 0; k < groups; ++k) {
      char name[16];
      std::snprintf(name, sizeof name, "%06d", in.ConsumeIntegralInRange(0, 20));
      const std::string gname = in.ConsumeIntegralInRange(0, 15) == 0 ? "x" : name;
      hid_t g = H5Gcreate2(snaps, gname.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      if (g < 0) continue;
      for (const char* a : kAttrs)
        if (in.ConsumeIntegralInRange(0, 4) != 0) write_attr(in, g, a);
      const int fields = in.ConsumeIntegralInRange(0, 8);
      for (int j = 0; j < fields; ++j) {
        const std::string fname = in.ConsumeIntegralInRange(0, 10) == 0
                                      ? in.ConsumeRandomLengthString(12)
                                      : kNames[in.ConsumeIntegralInRange(0, 8)];
        if (!fname.empty() && fname.find('/') == std::string::npos && fname != "." &&
            H5Lexists(g, fname.c_str(), H5P_DEFAULT) <= 0)
          write_dataset(in, g, fname);
      }
      H5Gclose(g);
    }
    H5Gclose(snaps);
  }
  H5Fclose(f);
  return true;
}

void read_everything(const std::string& path) {
  mlsale::SnapshotReader r(path);
  try {
    (void)r.dim();
    (void)r.root_attribute("parameters");
  } catch (const mlsale::Error&) {
  }
  (void)r.summary();
  for (std::size_t i = 0; i < r.count(); ++i) {
    try {
      (void)r.time(i);
      (void)r.has_attribute(i, "steps");
    } catch (const mlsale::Error&) {
    }
    for (const auto& name : r.field_names(i)) {
      try {
        (void)r.read_field(i, name);
      } catch (const mlsale::Error&) {
        try {
          (void)r.read_int_field(i, name);
        } catch (const mlsale::Error&) {
        }
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // the fuzzer's own writes may fail quietly
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = temp_path();
  static const bool raw = std::getenv("MLSALE_FUZZ_RAW") != nullptr;
  if (raw) {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) std::abort();
    if (size) std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    FuzzedDataProvider in(data, size);
    if (!build_file(in, path)) return 0;
  }
  try {
    read_everything(path);
  } catch (const mlsale::Error&) {
  }
  try {
    (void)mlsale::read_restart<2>(path);
    (void)mlsale::read_restart<2>(path + ":0");
  } catch (const mlsale::Error&) {
  }
  return 0;
}
