#include "io/h5file.hpp"

#include <filesystem>
#include <type_traits>

#include "core/errors.hpp"
#include "io/h5_detail.hpp"

namespace mlsale {

static_assert(std::is_same_v<hid_t, std::int64_t>, "H5File stores hid_t as int64_t (HDF5 >= 1.10)");

namespace h5 {

void silence_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

std::string error_stack() {
  std::vector<std::string> msgs;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned, const H5E_error2_t* err, void* data) -> herr_t {
        auto* out = static_cast<std::vector<std::string>*>(data);
        if (err->desc && *err->desc) out->push_back(err->desc);
        return out->size() >= 3 ? 1 : 0;
      },
      &msgs);
  H5Eclear2(H5E_DEFAULT);
  std::string s;
  for (std::size_t i = 0; i < msgs.size(); ++i) s += (i ? "; " : "") + msgs[i];
  return s;
}

void fail(const std::string& file, const std::string& object, const std::string& what) {
  std::string msg = file;
  if (!object.empty()) msg += ":" + object;
  msg += ": " + what;
  const std::string stack = error_stack();
  if (!stack.empty()) msg += " (HDF5: " + stack + ")";
  throw IoError(msg);
}

hid_t file_access_plist() {
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  if (fapl < 0) return fapl;
  // Readers must be able to open the file while a run holds it; with locking on, HDF5 1.10
  // refuses ("unable to lock file") until the writer exits.
  H5Pset_file_locking(fapl, false, true);
  return fapl;
}

Handle checked(hid_t id, Handle::Closer closer, const Where& w, const std::string& what) {
  if (id < 0) fail(w.file, w.object, what);
  return Handle(id, closer);
}

void checked(herr_t status, const Where& w, const std::string& what) {
  if (status < 0) fail(w.file, w.object, what);
}

bool link_exists(hid_t loc, const std::string& name) {
  return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0;
}

Handle open_group(hid_t loc, const std::string& name, const Where& w) {
  return checked(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), H5Gclose, w, "cannot open group");
}

Handle create_group(hid_t loc, const std::string& name, const Where& w) {
  return checked(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, w,
                 "cannot create group");
}

namespace {

Handle vlen_string_type(const Where& w) {
  Handle t = checked(H5Tcopy(H5T_C_S1), H5Tclose, w, "cannot create string type");
  checked(H5Tset_size(t.get(), H5T_VARIABLE), w, "cannot create string type");
  checked(H5Tset_cset(t.get(), H5T_CSET_UTF8), w, "cannot create string type");
  return t;
}

Handle new_attr(hid_t obj, const std::string& name, hid_t type, hid_t space, const Where& w) {
  // Summaries may be rewritten; attributes cannot be, so replace them.
  if (H5Aexists(obj, name.c_str()) > 0)
    checked(H5Adelete(obj, name.c_str()), w, "cannot replace attribute '" + name + "'");
  return checked(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, w,
                 "cannot create attribute '" + name + "'");
}

Handle open_attr(hid_t obj, const std::string& name, const Where& w) {
  return checked(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose, w,
                 "cannot open attribute '" + name + "'");
}

}  // namespace

void write_string_attr(hid_t obj, const std::string& name, const std::string& value,
                       const Where& w) {
  Handle type = vlen_string_type(w);
  Handle space = checked(H5Screate(H5S_SCALAR), H5Sclose, w, "cannot create dataspace");
  Handle attr = new_attr(obj, name, type.get(), space.get(), w);
  const char* p = value.c_str();
  checked(H5Awrite(attr.get(), type.get(), &p), w, "cannot write attribute '" + name + "'");
}

void write_double_attr(hid_t obj, const std::string& name, double value, const Where& w) {
  Handle space = checked(H5Screate(H5S_SCALAR), H5Sclose, w, "cannot create dataspace");
  Handle attr = new_attr(obj, name, H5T_IEEE_F64LE, space.get(), w);
  checked(H5Awrite(attr.get(), H5T_NATIVE_DOUBLE, &value), w,
          "cannot write attribute '" + name + "'");
}

void write_int_attr(hid_t obj, const std::string& name, long long value, const Where& w) {
  Handle space = checked(H5Screate(H5S_SCALAR), H5Sclose, w, "cannot create dataspace");
  Handle attr = new_attr(obj, name, H5T_STD_I64LE, space.get(), w);
  checked(H5Awrite(attr.get(), H5T_NATIVE_LLONG, &value), w,
          "cannot write attribute '" + name + "'");
}

void write_string_array_attr(hid_t obj, const std::string& name,
                             const std::vector<std::string>& values, const Where& w) {
  Handle type = vlen_string_type(w);
  hsize_t n = values.size();
  Handle space = checked(H5Screate_simple(1, &n, nullptr), H5Sclose, w, "cannot create dataspace");
  Handle attr = new_attr(obj, name, type.get(), space.get(), w);
  std::vector<const char*> ptrs;
  for (const auto& v : values) ptrs.push_back(v.c_str());
  checked(H5Awrite(attr.get(), type.get(), ptrs.data()), w,
          "cannot write attribute '" + name + "'");
}

bool has_attr(hid_t obj, const std::string& name) { return H5Aexists(obj, name.c_str()) > 0; }

std::string read_string_attr(hid_t obj, const std::string& name, const Where& w) {
  Handle attr = open_attr(obj, name, w);
  Handle ftype = checked(H5Aget_type(attr.get()), H5Tclose, w, "cannot read attribute type");
  if (H5Tget_class(ftype.get()) != H5T_STRING)
    fail(w.file, w.object, "attribute '" + name + "' is not a string");
  if (H5Tis_variable_str(ftype.get()) > 0) {
    Handle mtype = vlen_string_type(w);
    char* buf = nullptr;
    checked(H5Aread(attr.get(), mtype.get(), &buf), w, "cannot read attribute '" + name + "'");
    std::string out = buf ? buf : "";
    H5free_memory(buf);
    return out;
  }
  // Fixed-length strings, as other tools (h5py with numpy bytes) may write them.
  const std::size_t size = H5Tget_size(ftype.get());
  Handle mtype = checked(H5Tcopy(ftype.get()), H5Tclose, w, "cannot copy string type");
  std::string out(size, '\0');
  checked(H5Aread(attr.get(), mtype.get(), out.data()), w, "cannot read attribute '" + name + "'");
  out.resize(out.find('\0') == std::string::npos ? size : out.find('\0'));
  return out;
}

double read_double_attr(hid_t obj, const std::string& name, const Where& w) {
  Handle attr = open_attr(obj, name, w);
  double v = 0;
  checked(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &v), w, "cannot read attribute '" + name + "'");
  return v;
}

long long read_int_attr(hid_t obj, const std::string& name, const Where& w) {
  Handle attr = open_attr(obj, name, w);
  long long v = 0;
  checked(H5Aread(attr.get(), H5T_NATIVE_LLONG, &v), w, "cannot read attribute '" + name + "'");
  return v;
}

std::vector<std::string> read_string_array_attr(hid_t obj, const std::string& name,
                                                const Where& w) {
  Handle attr = open_attr(obj, name, w);
  Handle space = checked(H5Aget_space(attr.get()), H5Sclose, w, "cannot read dataspace");
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n < 0) fail(w.file, w.object, "cannot read dataspace of '" + name + "'");
  Handle mtype = vlen_string_type(w);
  std::vector<char*> buf(static_cast<std::size_t>(n), nullptr);
  if (n == 0) return {};
  checked(H5Aread(attr.get(), mtype.get(), buf.data()), w, "cannot read attribute '" + name + "'");
  std::vector<std::string> out;
  for (char* p : buf) out.emplace_back(p ? p : "");
  H5Dvlen_reclaim(mtype.get(), space.get(), H5P_DEFAULT, buf.data());
  return out;
}

std::vector<std::string> attr_names(hid_t obj, const Where& w) {
  H5O_info_t info;
  checked(H5Oget_info2(obj, &info, H5O_INFO_NUM_ATTRS), w, "cannot read object info");
  std::vector<std::string> out;
  for (hsize_t i = 0; i < info.num_attrs; ++i) {
    ssize_t len =
        H5Aget_name_by_idx(obj, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) fail(w.file, w.object, "cannot read attribute name");
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    H5Aget_name_by_idx(obj, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(len));
    out.push_back(name);
  }
  return out;
}

std::vector<std::string> link_names(hid_t group, const Where& w) {
  H5G_info_t info;
  checked(H5Gget_info(group, &info), w, "cannot read group info");
  std::vector<std::string> out;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    ssize_t len =
        H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) fail(w.file, w.object, "cannot read link name");
    std::string name(static_cast<std::size_t>(len) + 1, '\0');
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size(),
                       H5P_DEFAULT);
    name.resize(static_cast<std::size_t>(len));
    out.push_back(name);
  }
  return out;
}

}  // namespace h5

H5File::H5File(const std::string& path, Mode mode) : path_(path) {
  h5::silence_errors();
  const h5::Where w{path, ""};
  h5::Handle fapl = h5::checked(h5::file_access_plist(), H5Pclose, w, "cannot create properties");
  if (mode == Mode::ReadOnly) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw IoError(path + ": no such file");
    if (H5Fis_hdf5(path.c_str()) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      throw IoError(path + ": not an HDF5 file");
    }
    id_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get());
  } else {
    const unsigned flags = mode == Mode::CreateExclusive ? H5F_ACC_EXCL : H5F_ACC_TRUNC;
    id_ = H5Fcreate(path.c_str(), flags, H5P_DEFAULT, fapl.get());
  }
  if (id_ < 0) h5::fail(path, "", mode == Mode::ReadOnly ? "cannot open" : "cannot create");
}

H5File::~H5File() { close(); }

H5File::H5File(H5File&& other) noexcept
    : id_(std::exchange(other.id_, -1)), path_(std::move(other.path_)) {}

H5File& H5File::operator=(H5File&& other) noexcept {
  if (this != &other) {
    close();
    id_ = std::exchange(other.id_, -1);
    path_ = std::move(other.path_);
  }
  return *this;
}

void H5File::close() noexcept {
  if (id_ >= 0) H5Fclose(id_);
  id_ = -1;
}

void H5File::flush() {
  if (H5Fflush(id_, H5F_SCOPE_GLOBAL) < 0) h5::fail(path_, "", "cannot flush");
}

}  // namespace mlsale
