#pragma once
// RAII handle on an HDF5 file. The public surface carries no HDF5 types (hid_t is exposed as a
// plain 64-bit integer for lib/io internals only), so nothing outside lib/io includes hdf5.h.
#include <cstdint>
#include <string>

namespace mlsale {

class H5File {
 public:
  enum class Mode {
    ReadOnly,         // existing file; fails with IoError if missing or not HDF5
    CreateExclusive,  // fails if the file exists
    CreateTruncate,   // replaces an existing file
  };

  H5File(const std::string& path, Mode mode);
  ~H5File();
  H5File(H5File&& other) noexcept;
  H5File& operator=(H5File&& other) noexcept;
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;

  const std::string& path() const { return path_; }
  // The hid_t, for lib/io implementation files.
  std::int64_t id() const { return id_; }
  // Everything written so far reaches the file, so a process killed later leaves it readable.
  void flush();

 private:
  void close() noexcept;

  std::int64_t id_ = -1;
  std::string path_;
};

}  // namespace mlsale
