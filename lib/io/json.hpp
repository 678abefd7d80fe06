#pragma once
// JSON value for the one-line run summary (`--summary-json`), written by nlohmann::json (Debian's
// nlohmann-json3-dev; docs/design-notes.md). Objects keep insertion order so the line reads the
// way the driver built it. The library stays behind this pimpl: only json.cpp includes its
// 24k-line header (1.6 CPU s per translation unit), not the drivers that include driver.hpp.
#include <cstdint>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>  // kept: includers of driver.hpp have long had it from here

namespace mlsale {

class JsonValue {
 public:
  JsonValue();  // null
  JsonValue(bool v);
  JsonValue(double v);
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  JsonValue(T v) : JsonValue(Integer{static_cast<std::int64_t>(v)}) {}
  JsonValue(const char* v);
  JsonValue(std::string v);
  JsonValue(const JsonValue& o);
  JsonValue(JsonValue&& o) noexcept;
  JsonValue& operator=(const JsonValue& o);
  JsonValue& operator=(JsonValue&& o) noexcept;
  ~JsonValue();

  static JsonValue object();
  static JsonValue array();

  // Object member (replaces an existing key in place); throws Error on a non-object.
  JsonValue& set(const std::string& key, JsonValue value);
  // Array element; throws Error on a non-array.
  JsonValue& push(JsonValue value);

  // Compact, one line. Numbers are the shortest text that reads back as the same double;
  // NaN and infinities have no JSON spelling and become null; invalid UTF-8 bytes in strings
  // become U+FFFD, so the line is always valid JSON.
  std::string dump() const;

 private:
  struct Integer {
    std::int64_t v;
  };
  explicit JsonValue(Integer v);
  struct Node;
  Node& node();
  std::unique_ptr<Node> node_;  // null after a move; reads as JSON null
};

// "..." with JSON escapes; valid UTF-8 passes through, invalid bytes become U+FFFD.
std::string json_quote(const std::string& s);
// The shortest text that round-trips (e.g. 0.1, 1.0, 1e+21); NaN and infinities become null.
std::string json_number(double v);

}  // namespace mlsale
