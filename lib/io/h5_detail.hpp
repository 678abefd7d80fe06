#pragma once
// lib/io internals: the only header that includes hdf5.h. Every HDF5 id lives in a Handle, and
// every failing call becomes an IoError naming the file and the object inside it.
#include <hdf5.h>

#include <string>
#include <utility>
#include <vector>

namespace mlsale::h5 {

// Keeps HDF5 from printing its error stack to stderr; we report failures as exceptions instead.
void silence_errors();

// The most specific messages on HDF5's error stack, for the exception text.
std::string error_stack();

[[noreturn]] void fail(const std::string& file, const std::string& object, const std::string& what);

// File-access properties shared by writer and reader: no file locking, so the file can be read
// while a run writes it (the writer refuses to clobber, which is the protection we need).
hid_t file_access_plist();

class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, -1)), closer_(o.closer_) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, -1);
      closer_ = o.closer_;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  void reset() noexcept {
    if (id_ >= 0 && closer_) closer_(id_);
    id_ = -1;
  }

 private:
  hid_t id_ = -1;
  Closer closer_ = nullptr;
};

// Where a failure happened, carried into every helper so messages name file and object.
struct Where {
  std::string file;
  std::string object;
};

Handle checked(hid_t id, Handle::Closer closer, const Where& w, const std::string& what);
void checked(herr_t status, const Where& w, const std::string& what);

Handle open_group(hid_t loc, const std::string& name, const Where& w);
Handle create_group(hid_t loc, const std::string& name, const Where& w);
bool link_exists(hid_t loc, const std::string& name);

void write_string_attr(hid_t obj, const std::string& name, const std::string& value,
                       const Where& w);
void write_double_attr(hid_t obj, const std::string& name, double value, const Where& w);
void write_int_attr(hid_t obj, const std::string& name, long long value, const Where& w);
void write_string_array_attr(hid_t obj, const std::string& name,
                             const std::vector<std::string>& values, const Where& w);
bool has_attr(hid_t obj, const std::string& name);
std::string read_string_attr(hid_t obj, const std::string& name, const Where& w);
double read_double_attr(hid_t obj, const std::string& name, const Where& w);
long long read_int_attr(hid_t obj, const std::string& name, const Where& w);
std::vector<std::string> read_string_array_attr(hid_t obj, const std::string& name, const Where& w);
std::vector<std::string> attr_names(hid_t obj, const Where& w);
std::vector<std::string> link_names(hid_t group, const Where& w);

}  // namespace mlsale::h5
