#pragma once
// Minimal JSON value for the one-line run summary (`--summary-json`). Objects keep insertion
// order so the line reads the way the driver built it.
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace mlsale {

class JsonValue {
 public:
  JsonValue() = default;  // null
  JsonValue(bool v) : kind_(Kind::Bool), bool_(v) {}
  JsonValue(double v) : kind_(Kind::Real), real_(v) {}
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  JsonValue(T v) : kind_(Kind::Int), int_(static_cast<std::int64_t>(v)) {}
  JsonValue(const char* v) : kind_(Kind::String), str_(v) {}
  JsonValue(std::string v) : kind_(Kind::String), str_(std::move(v)) {}

  static JsonValue object();
  static JsonValue array();

  // Object member (replaces an existing key); throws Error on a non-object.
  JsonValue& set(const std::string& key, JsonValue value);
  // Array element; throws Error on a non-array.
  JsonValue& push(JsonValue value);

  std::string dump() const;

 private:
  enum class Kind { Null, Bool, Real, Int, String, Array, Object };
  void dump_to(std::string& out) const;

  Kind kind_ = Kind::Null;
  bool bool_ = false;
  double real_ = 0;
  std::int64_t int_ = 0;
  std::string str_;
  std::vector<std::string> keys_;  // objects: parallel to items_
  std::vector<JsonValue> items_;
};

// "..." with JSON escapes; bytes >= 0x80 pass through (UTF-8 stays UTF-8).
std::string json_quote(const std::string& s);
// %.17g so the value round-trips; NaN and infinities have no JSON spelling and become null.
std::string json_number(double v);

}  // namespace mlsale
