#pragma once
// Run output (design §7): one HDF5 file per run with root attributes, /snapshots/<6 digits>/,
// /series/<name>, /summary, and an XDMF sidecar so ParaView opens the particles directly.
// A snapshot counts only once its `complete` attribute is written (last, before the flush), so
// a run killed mid-write leaves a file whose earlier snapshots still read back.
#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/version.hpp"

namespace mlsale {

struct RootAttributes {
  std::string case_name;
  int dim = 2;
  std::string scheme_toml;
  std::string version = MLSALE_VERSION;
  std::string parameters_toml;
};

// Real per-particle data, row-major: N rows of `components` values (1 = scalar, dim = vector).
struct Field {
  std::string name;
  std::vector<double> data;
  int components = 1;
  std::size_t rows() const { return components > 0 ? data.size() / components : 0; }
};

struct IntField {
  std::string name;
  std::vector<int> data;
};

// Any set of names; the usual ones are position, volume, density, velocity, pressure,
// temperature, smoothing_length (real) and kind (int). All fields share one row count.
struct SnapshotData {
  std::vector<Field> fields;
  std::vector<IntField> int_fields;
  // Extra float64 attributes of the snapshot group (restart data: last_dt, steps, ...);
  // "time" and "complete" are reserved.
  std::map<std::string, double> attributes;
};

struct Series {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};

struct Summary {
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> strings;
};

class SnapshotWriter {
 public:
  // Creates `path` (and `<stem>.xdmf` beside it). IoError if it exists and !force, or if its
  // directory is missing or not writable.
  SnapshotWriter(const std::string& path, const RootAttributes& attrs, bool force);
  ~SnapshotWriter();
  SnapshotWriter(SnapshotWriter&&) noexcept;
  SnapshotWriter& operator=(SnapshotWriter&&) noexcept;

  // Writes /snapshots/<index>, flushes the file, rewrites the XDMF; returns the index.
  std::size_t write_snapshot(double time, const SnapshotData& data);
  // Appends rows to /series/<name> (created on first use with these column names).
  void write_series(const std::string& name, const std::vector<std::string>& columns,
                    const std::vector<std::vector<double>>& rows);
  // Attributes of /summary; a repeated name replaces the earlier value.
  void write_summary(const std::map<std::string, double>& numbers,
                     const std::map<std::string, std::string>& strings = {});

  const std::string& path() const;
  const std::string& xdmf_path() const;
  std::size_t count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class SnapshotReader {
 public:
  // IoError naming the path if it is missing or not HDF5. Works on files still being written
  // and on files whose writer was killed: only complete snapshots are visible.
  explicit SnapshotReader(const std::string& path);
  ~SnapshotReader();
  SnapshotReader(SnapshotReader&&) noexcept;
  SnapshotReader& operator=(SnapshotReader&&) noexcept;

  std::size_t count() const;
  // Snapshot groups present but never marked complete (0 unless the writer died mid-snapshot).
  std::size_t incomplete() const;
  double time(std::size_t i) const;
  // Attributes written from SnapshotData::attributes (IoError naming it if absent).
  bool has_attribute(std::size_t i, const std::string& name) const;
  double attribute(std::size_t i, const std::string& name) const;
  std::vector<std::string> field_names(std::size_t i) const;
  Field read_field(std::size_t i, const std::string& name) const;
  IntField read_int_field(std::size_t i, const std::string& name) const;
  // String attributes as stored; numeric ones (dim) as decimal text.
  std::string root_attribute(const std::string& name) const;
  int dim() const;
  Summary summary() const;
  Series read_series(const std::string& name) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mlsale
