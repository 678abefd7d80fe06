#include "io/snapshot.hpp"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "core/errors.hpp"
#include "io/h5_detail.hpp"
#include "io/h5file.hpp"

namespace mlsale {

namespace fs = std::filesystem;
using h5::checked;
using h5::Handle;
using h5::Where;

namespace {

std::string snapshot_name(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06zu", index);
  return buf;
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string full_precision(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void check_output_directory(const std::string& path) {
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::exists(dir, ec))
    throw IoError("output directory '" + dir.string() + "' does not exist (writing " + path + ")");
  if (!fs::is_directory(dir, ec))
    throw IoError("output directory '" + dir.string() + "' is not a directory (writing " + path +
                  ")");
  if (::access(dir.c_str(), W_OK) != 0)
    throw IoError("output directory '" + dir.string() + "' is not writable (writing " + path + ")");
}

void write_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                   hid_t file_type, hid_t mem_type, const void* data, const Where& w) {
  Handle space = checked(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
                         H5Sclose, w, "cannot create dataspace");
  Handle dset = checked(
      H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose, w, "cannot create dataset");
  // Zero rows: nothing to write, and some HDF5 versions reject a null buffer.
  if (dims[0] > 0)
    checked(H5Dwrite(dset.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), w,
            "cannot write dataset");
}

// What the XDMF sidecar needs to describe one snapshot without reading the file back.
struct XdmfSnapshot {
  double time;
  std::string group;
  std::size_t rows;
  std::vector<std::pair<std::string, int>> fields;  // name, components
  std::vector<std::string> int_fields;
};

// A group counts only if its marker says so and every object in it opens: a kill inside a
// flush can leave the marker readable but a dataset header past the end of the file's
// allocated space.
bool snapshot_is_complete(hid_t snaps, const std::string& name) {
  hid_t g = H5Gopen2(snaps, name.c_str(), H5P_DEFAULT);
  if (g < 0) return false;
  Handle group(g, H5Gclose);
  long long marker = 0;
  if (H5Aexists(g, "complete") <= 0) return false;
  hid_t a = H5Aopen(g, "complete", H5P_DEFAULT);
  if (a < 0) return false;
  Handle attr(a, H5Aclose);
  if (H5Aread(a, H5T_NATIVE_LLONG, &marker) < 0 || marker != 1) return false;
  H5G_info_t info;
  if (H5Gget_info(g, &info) < 0) return false;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    hid_t obj = H5Oopen_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, H5P_DEFAULT);
    if (obj < 0) return false;
    H5Oclose(obj);
  }
  return true;
}

}  // namespace

// ---- writer ---------------------------------------------------------------------------------

struct SnapshotWriter::Impl {
  H5File file;
  std::string xdmf_path;
  int dim;
  std::size_t next = 0;
  Handle snapshots;
  std::vector<XdmfSnapshot> xdmf;
  std::map<std::string, std::vector<std::string>> series_columns;

  Impl(H5File f, std::string x, int d) : file(std::move(f)), xdmf_path(std::move(x)), dim(d) {}

  Where where(const std::string& object) const { return {file.path(), object}; }

  void write_xdmf() const;
};

SnapshotWriter::SnapshotWriter(const std::string& path, const RootAttributes& attrs, bool force) {
  if (attrs.dim < 1 || attrs.dim > 3)
    throw Error("SnapshotWriter: dim must be 1, 2 or 3, got " + std::to_string(attrs.dim));
  check_output_directory(path);
  std::error_code ec;
  if (fs::exists(path, ec) && !force) throw IoError(path + " exists; pass --force to overwrite");
  const fs::path xdmf = fs::path(path).replace_extension(".xdmf");
  H5File file(path, force ? H5File::Mode::CreateTruncate : H5File::Mode::CreateExclusive);
  impl_ = std::make_unique<Impl>(std::move(file), xdmf.string(), attrs.dim);

  const hid_t root = impl_->file.id();
  const Where w = impl_->where("/");
  h5::write_string_attr(root, "case", attrs.case_name, w);
  h5::write_int_attr(root, "dim", attrs.dim, w);
  h5::write_string_attr(root, "scheme", attrs.scheme_toml, w);
  h5::write_string_attr(root, "version", attrs.version, w);
  h5::write_string_attr(root, "parameters", attrs.parameters_toml, w);
  {
    // A heap big enough for thousands of snapshot names is never relocated, so appending a
    // snapshot rewrites less of the shared /snapshots index.
    const Where ws = impl_->where("/snapshots");
    Handle gcpl = checked(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, ws, "cannot create properties");
    checked(H5Pset_local_heap_size_hint(gcpl.get(), 64 * 1024), ws, "cannot size group heap");
    impl_->snapshots = checked(H5Gcreate2(root, "snapshots", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT),
                               H5Gclose, ws, "cannot create group");
  }
  impl_->file.flush();
  impl_->write_xdmf();
}

SnapshotWriter::~SnapshotWriter() = default;
SnapshotWriter::SnapshotWriter(SnapshotWriter&&) noexcept = default;
SnapshotWriter& SnapshotWriter::operator=(SnapshotWriter&&) noexcept = default;

const std::string& SnapshotWriter::path() const { return impl_->file.path(); }
const std::string& SnapshotWriter::xdmf_path() const { return impl_->xdmf_path; }
std::size_t SnapshotWriter::count() const { return impl_->next; }

std::size_t SnapshotWriter::write_snapshot(double time, const SnapshotData& data) {
  // Validate everything before touching the file, so a bad call leaves no half snapshot.
  std::set<std::string> names;
  std::size_t rows = 0;
  bool have_rows = false;
  auto check_name = [&](const std::string& name, std::size_t n) {
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
      throw Error("SnapshotWriter: bad field name '" + name + "'");
    if (!names.insert(name).second) throw Error("SnapshotWriter: field '" + name + "' twice");
    if (have_rows && n != rows)
      throw Error("SnapshotWriter: field '" + name + "' has " + std::to_string(n) +
                  " rows, others have " + std::to_string(rows));
    rows = n;
    have_rows = true;
  };
  for (const auto& f : data.fields) {
    if (f.components < 1 || f.data.size() % f.components != 0)
      throw Error("SnapshotWriter: field '" + f.name + "' has " + std::to_string(f.data.size()) +
                  " values, not a multiple of " + std::to_string(f.components) + " components");
    if (f.name == "position" && f.components != impl_->dim)
      throw Error("SnapshotWriter: position has " + std::to_string(f.components) +
                  " components, the file is " + std::to_string(impl_->dim) + "-D");
    check_name(f.name, f.rows());
  }
  for (const auto& f : data.int_fields) check_name(f.name, f.data.size());
  for (const auto& a : data.attributes)
    if (a.first.empty() || a.first == "time" || a.first == "complete")
      throw Error("SnapshotWriter: bad snapshot attribute name '" + a.first + "'");

  // The index is used even if writing fails, so a retry never collides with a half group.
  const std::size_t index = impl_->next++;
  const std::string group_name = snapshot_name(index);
  const std::string group_path = "/snapshots/" + group_name;
  Handle group = h5::create_group(impl_->snapshots.get(), group_name, impl_->where(group_path));
  h5::write_double_attr(group.get(), "time", time, impl_->where(group_path));
  for (const auto& a : data.attributes)
    h5::write_double_attr(group.get(), a.first, a.second, impl_->where(group_path));

  XdmfSnapshot xs{time, group_path, rows, {}, {}};
  for (const auto& f : data.fields) {
    std::vector<hsize_t> dims{f.rows()};
    if (f.components > 1) dims.push_back(static_cast<hsize_t>(f.components));
    write_dataset(group.get(), f.name, dims, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, f.data.data(),
                  impl_->where(group_path + "/" + f.name));
    xs.fields.emplace_back(f.name, f.components);
  }
  for (const auto& f : data.int_fields) {
    write_dataset(group.get(), f.name, {f.data.size()}, H5T_STD_I32LE, H5T_NATIVE_INT,
                  f.data.data(), impl_->where(group_path + "/" + f.name));
    xs.int_fields.push_back(f.name);
  }
  // Two flushes: HDF5 writes the superblock (with the end-of-allocation address) last, so a
  // kill inside a flush can leave metadata on disk that points past it (the kill test hit
  // this). Making the datasets durable before the marker exists confines that window to a
  // group that is not yet marked complete; the marker's own flush touches only its header.
  impl_->file.flush();
  h5::write_int_attr(group.get(), "complete", 1, impl_->where(group_path));
  group.reset();
  impl_->file.flush();
  impl_->xdmf.push_back(std::move(xs));
  impl_->write_xdmf();
  return index;
}

void SnapshotWriter::write_series(const std::string& name, const std::vector<std::string>& columns,
                                  const std::vector<std::vector<double>>& rows) {
  const std::string obj = "/series/" + name;
  const Where w = impl_->where(obj);
  if (name.empty() || name.find('/') != std::string::npos)
    throw Error("SnapshotWriter: bad series name '" + name + "'");
  if (columns.empty()) throw Error("SnapshotWriter: series '" + name + "' has no columns");
  for (const auto& r : rows)
    if (r.size() != columns.size())
      throw Error("SnapshotWriter: series '" + name + "' row has " + std::to_string(r.size()) +
                  " values for " + std::to_string(columns.size()) + " columns");
  const hid_t root = impl_->file.id();
  const hsize_t ncol = columns.size();

  auto known = impl_->series_columns.find(name);
  Handle dset;
  if (known == impl_->series_columns.end()) {
    Handle series = h5::link_exists(root, "series")
                        ? h5::open_group(root, "series", impl_->where("/series"))
                        : h5::create_group(root, "series", impl_->where("/series"));
    hsize_t dims[2] = {0, ncol}, maxdims[2] = {H5S_UNLIMITED, ncol}, chunk[2] = {64, ncol};
    Handle space = checked(H5Screate_simple(2, dims, maxdims), H5Sclose, w, "cannot create space");
    Handle dcpl = checked(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, w, "cannot create properties");
    checked(H5Pset_chunk(dcpl.get(), 2, chunk), w, "cannot set chunking");
    dset = checked(H5Dcreate2(series.get(), name.c_str(), H5T_IEEE_F64LE, space.get(), H5P_DEFAULT,
                              dcpl.get(), H5P_DEFAULT),
                   H5Dclose, w, "cannot create dataset");
    h5::write_string_array_attr(dset.get(), "columns", columns, w);
    impl_->series_columns[name] = columns;
  } else {
    if (known->second != columns)
      throw Error("SnapshotWriter: series '" + name + "' was created with other columns");
    dset = checked(H5Dopen2(root, obj.c_str(), H5P_DEFAULT), H5Dclose, w, "cannot open dataset");
  }
  if (!rows.empty()) {
    Handle old_space = checked(H5Dget_space(dset.get()), H5Sclose, w, "cannot read dataspace");
    hsize_t dims[2];
    H5Sget_simple_extent_dims(old_space.get(), dims, nullptr);
    const hsize_t start[2] = {dims[0], 0}, count[2] = {rows.size(), ncol};
    const hsize_t new_dims[2] = {dims[0] + rows.size(), ncol};
    checked(H5Dset_extent(dset.get(), new_dims), w, "cannot extend dataset");
    Handle fspace = checked(H5Dget_space(dset.get()), H5Sclose, w, "cannot read dataspace");
    checked(H5Sselect_hyperslab(fspace.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), w,
            "cannot select rows");
    Handle mspace =
        checked(H5Screate_simple(2, count, nullptr), H5Sclose, w, "cannot create space");
    std::vector<double> flat;
    flat.reserve(rows.size() * ncol);
    for (const auto& r : rows) flat.insert(flat.end(), r.begin(), r.end());
    checked(H5Dwrite(dset.get(), H5T_NATIVE_DOUBLE, mspace.get(), fspace.get(), H5P_DEFAULT,
                     flat.data()),
            w, "cannot append rows");
  }
  dset.reset();
  impl_->file.flush();
}

void SnapshotWriter::write_summary(const std::map<std::string, double>& numbers,
                                   const std::map<std::string, std::string>& strings) {
  const hid_t root = impl_->file.id();
  const Where w = impl_->where("/summary");
  Handle group = h5::link_exists(root, "summary") ? h5::open_group(root, "summary", w)
                                                  : h5::create_group(root, "summary", w);
  for (const auto& [k, v] : numbers) h5::write_double_attr(group.get(), k, v, w);
  for (const auto& [k, v] : strings) h5::write_string_attr(group.get(), k, v, w);
  group.reset();
  impl_->file.flush();
}

void SnapshotWriter::Impl::write_xdmf() const {
  // Paths inside the XDMF are relative, so the .h5/.xdmf pair can be moved together.
  const std::string h5name = xml_escape(fs::path(file.path()).filename().string());
  const std::string tmp = xdmf_path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw IoError(tmp + ": cannot write XDMF sidecar");
    out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
        << "<Xdmf Version=\"3.0\">\n <Domain>\n"
        << "  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    auto item = [&](const std::string& dims, const char* type, int precision,
                    const std::string& object) {
      out << "     <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type
          << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << h5name << ":"
          << xml_escape(object) << "</DataItem>\n";
    };
    for (const auto& s : xdmf) {
      // ParaView needs geometry; XDMF has no 1-D point geometry, and a snapshot without
      // positions has nothing to place. Those stay in the .h5 only.
      bool has_position = false;
      for (const auto& f : s.fields) has_position |= f.first == "position";
      if (!has_position || dim < 2) continue;
      const std::string n = std::to_string(s.rows);
      out << "   <Grid Name=\"" << s.group.substr(s.group.rfind('/') + 1)
          << "\" GridType=\"Uniform\">\n"
          << "    <Time Value=\"" << full_precision(s.time) << "\"/>\n"
          << "    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
          << "\" NodesPerElement=\"1\"/>\n"
          << "    <Geometry GeometryType=\"" << (dim == 2 ? "XY" : "XYZ") << "\">\n";
      item(n + " " + std::to_string(dim), "Float", 8, s.group + "/position");
      out << "    </Geometry>\n";
      for (const auto& [name, comps] : s.fields) {
        if (name == "position") continue;
        const char* type = comps == 1 ? "Scalar" : comps == dim ? "Vector" : "Matrix";
        out << "    <Attribute Name=\"" << xml_escape(name) << "\" AttributeType=\"" << type
            << "\" Center=\"Node\">\n";
        item(comps == 1 ? n : n + " " + std::to_string(comps), "Float", 8, s.group + "/" + name);
        out << "    </Attribute>\n";
      }
      for (const auto& name : s.int_fields) {
        out << "    <Attribute Name=\"" << xml_escape(name)
            << "\" AttributeType=\"Scalar\" Center=\"Node\">\n";
        item(n, "Int", 4, s.group + "/" + name);
        out << "    </Attribute>\n";
      }
      out << "   </Grid>\n";
    }
    out << "  </Grid>\n </Domain>\n</Xdmf>\n";
    out.flush();
    if (!out) throw IoError(tmp + ": cannot write XDMF sidecar");
  }
  // rename() replaces atomically, so ParaView never sees a half-written sidecar.
  if (std::rename(tmp.c_str(), xdmf_path.c_str()) != 0)
    throw IoError(xdmf_path + ": cannot replace XDMF sidecar");
}

// ---- reader ---------------------------------------------------------------------------------

struct SnapshotReader::Impl {
  H5File file;
  std::vector<std::string> complete;
  std::size_t incomplete = 0;

  explicit Impl(H5File f) : file(std::move(f)) {}
  Where where(const std::string& object) const { return {file.path(), object}; }

  std::string group_path(std::size_t i) const {
    if (i >= complete.size())
      throw Error(file.path() + ": snapshot " + std::to_string(i) + " requested, file has " +
                  std::to_string(complete.size()));
    return "/snapshots/" + complete[i];
  }

  Handle open_dataset(std::size_t i, const std::string& name, H5T_class_t cls,
                      std::vector<hsize_t>& dims) const {
    const std::string obj = group_path(i) + "/" + name;
    const Where w = where(obj);
    if (!h5::link_exists(file.id(), obj)) h5::fail(w.file, w.object, "no such field");
    Handle dset =
        checked(H5Dopen2(file.id(), obj.c_str(), H5P_DEFAULT), H5Dclose, w, "cannot open dataset");
    Handle type = checked(H5Dget_type(dset.get()), H5Tclose, w, "cannot read type");
    if (H5Tget_class(type.get()) != cls)
      h5::fail(w.file, w.object, cls == H5T_FLOAT ? "is not a real field" : "is not an int field");
    Handle space = checked(H5Dget_space(dset.get()), H5Sclose, w, "cannot read dataspace");
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 1 || rank > 2) h5::fail(w.file, w.object, "is not a 1-D or 2-D dataset");
    dims.assign(static_cast<std::size_t>(rank), 0);
    H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
    return dset;
  }
};

SnapshotReader::SnapshotReader(const std::string& path)
    : impl_(std::make_unique<Impl>(H5File(path, H5File::Mode::ReadOnly))) {
  const hid_t root = impl_->file.id();
  if (!h5::link_exists(root, "snapshots")) return;
  const Where w = impl_->where("/snapshots");
  Handle snaps = h5::open_group(root, "snapshots", w);
  // Probe names in order instead of listing the index: after a kill, the index may be damaged
  // in one place while lookups of the other names still work.
  constexpr int kMaxGap = 16;
  for (std::size_t k = 0, gap = 0; gap < kMaxGap; ++k) {
    const std::string name = snapshot_name(k);
    const htri_t exists = H5Lexists(snaps.get(), name.c_str(), H5P_DEFAULT);
    if (exists <= 0) {
      H5Eclear2(H5E_DEFAULT);
      if (exists < 0) ++impl_->incomplete;
      ++gap;
      continue;
    }
    gap = 0;
    if (snapshot_is_complete(snaps.get(), name))
      impl_->complete.push_back(name);
    else
      ++impl_->incomplete;
    H5Eclear2(H5E_DEFAULT);
  }
}

SnapshotReader::~SnapshotReader() = default;
SnapshotReader::SnapshotReader(SnapshotReader&&) noexcept = default;
SnapshotReader& SnapshotReader::operator=(SnapshotReader&&) noexcept = default;

std::size_t SnapshotReader::count() const { return impl_->complete.size(); }
std::size_t SnapshotReader::incomplete() const { return impl_->incomplete; }

double SnapshotReader::time(std::size_t i) const {
  const std::string obj = impl_->group_path(i);
  Handle g = h5::open_group(impl_->file.id(), obj, impl_->where(obj));
  return h5::read_double_attr(g.get(), "time", impl_->where(obj));
}

bool SnapshotReader::has_attribute(std::size_t i, const std::string& name) const {
  const std::string obj = impl_->group_path(i);
  Handle g = h5::open_group(impl_->file.id(), obj, impl_->where(obj));
  return h5::has_attr(g.get(), name);
}

double SnapshotReader::attribute(std::size_t i, const std::string& name) const {
  const std::string obj = impl_->group_path(i);
  Handle g = h5::open_group(impl_->file.id(), obj, impl_->where(obj));
  if (!h5::has_attr(g.get(), name))
    h5::fail(impl_->file.path(), obj, "no attribute '" + name + "'");
  return h5::read_double_attr(g.get(), name, impl_->where(obj));
}

std::vector<std::string> SnapshotReader::field_names(std::size_t i) const {
  const std::string obj = impl_->group_path(i);
  Handle g = h5::open_group(impl_->file.id(), obj, impl_->where(obj));
  return h5::link_names(g.get(), impl_->where(obj));
}

Field SnapshotReader::read_field(std::size_t i, const std::string& name) const {
  std::vector<hsize_t> dims;
  Handle dset = impl_->open_dataset(i, name, H5T_FLOAT, dims);
  Field f{name, {}, dims.size() == 2 ? static_cast<int>(dims[1]) : 1};
  f.data.resize(static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(f.components));
  if (!f.data.empty())
    checked(H5Dread(dset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, f.data.data()),
            impl_->where(impl_->group_path(i) + "/" + name), "cannot read dataset");
  return f;
}

IntField SnapshotReader::read_int_field(std::size_t i, const std::string& name) const {
  std::vector<hsize_t> dims;
  Handle dset = impl_->open_dataset(i, name, H5T_INTEGER, dims);
  IntField f{name, {}};
  f.data.resize(static_cast<std::size_t>(dims[0]) * (dims.size() == 2 ? dims[1] : 1));
  if (!f.data.empty())
    checked(H5Dread(dset.get(), H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, f.data.data()),
            impl_->where(impl_->group_path(i) + "/" + name), "cannot read dataset");
  return f;
}

std::string SnapshotReader::root_attribute(const std::string& name) const {
  const hid_t root = impl_->file.id();
  const Where w = impl_->where("/");
  if (!h5::has_attr(root, name)) h5::fail(w.file, "/", "no root attribute '" + name + "'");
  Handle attr = checked(H5Aopen(root, name.c_str(), H5P_DEFAULT), H5Aclose, w, "cannot open");
  Handle type = checked(H5Aget_type(attr.get()), H5Tclose, w, "cannot read type");
  switch (H5Tget_class(type.get())) {
    case H5T_STRING:
      return h5::read_string_attr(root, name, w);
    case H5T_INTEGER:
      return std::to_string(h5::read_int_attr(root, name, w));
    case H5T_FLOAT:
      return full_precision(h5::read_double_attr(root, name, w));
    default:
      h5::fail(w.file, "/", "root attribute '" + name + "' has an unsupported type");
  }
}

int SnapshotReader::dim() const {
  return static_cast<int>(h5::read_int_attr(impl_->file.id(), "dim", impl_->where("/")));
}

Summary SnapshotReader::summary() const {
  Summary s;
  const hid_t root = impl_->file.id();
  if (!h5::link_exists(root, "summary")) return s;
  const Where w = impl_->where("/summary");
  Handle g = h5::open_group(root, "summary", w);
  for (const auto& name : h5::attr_names(g.get(), w)) {
    Handle attr = checked(H5Aopen(g.get(), name.c_str(), H5P_DEFAULT), H5Aclose, w, "cannot open");
    Handle type = checked(H5Aget_type(attr.get()), H5Tclose, w, "cannot read type");
    if (H5Tget_class(type.get()) == H5T_STRING)
      s.strings[name] = h5::read_string_attr(g.get(), name, w);
    else
      s.numbers[name] = h5::read_double_attr(g.get(), name, w);
  }
  return s;
}

Series SnapshotReader::read_series(const std::string& name) const {
  const std::string obj = "/series/" + name;
  const Where w = impl_->where(obj);
  if (!h5::link_exists(impl_->file.id(), "series") || !h5::link_exists(impl_->file.id(), obj))
    h5::fail(w.file, w.object, "no such series");
  Handle dset = checked(H5Dopen2(impl_->file.id(), obj.c_str(), H5P_DEFAULT), H5Dclose, w,
                        "cannot open dataset");
  Series s;
  s.columns = h5::read_string_array_attr(dset.get(), "columns", w);
  Handle space = checked(H5Dget_space(dset.get()), H5Sclose, w, "cannot read dataspace");
  hsize_t dims[2] = {0, 0};
  if (H5Sget_simple_extent_ndims(space.get()) != 2) h5::fail(w.file, w.object, "is not 2-D");
  H5Sget_simple_extent_dims(space.get(), dims, nullptr);
  std::vector<double> flat(dims[0] * dims[1]);
  if (!flat.empty())
    checked(H5Dread(dset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, flat.data()), w,
            "cannot read dataset");
  for (hsize_t r = 0; r < dims[0]; ++r)
    s.rows.emplace_back(flat.begin() + r * dims[1], flat.begin() + (r + 1) * dims[1]);
  return s;
}

}  // namespace mlsale
