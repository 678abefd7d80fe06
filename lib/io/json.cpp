#include "io/json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/errors.hpp"

namespace mlsale {

using Json = nlohmann::ordered_json;  // insertion order, linear lookup: a summary has ~50 keys

struct JsonValue::Node {
  Json j;
};

namespace {

// NaN and infinities are written as null by the library too; mapping them here keeps dump()
// independent of that choice.
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::string to_text(const Json& j) {
  return j.dump(-1, ' ', /*ensure_ascii=*/false, Json::error_handler_t::replace);
}

}  // namespace

JsonValue::JsonValue() : node_(std::make_unique<Node>()) {}
JsonValue::JsonValue(bool v) : node_(std::make_unique<Node>(Node{Json(v)})) {}
JsonValue::JsonValue(double v) : node_(std::make_unique<Node>(Node{number(v)})) {}
JsonValue::JsonValue(Integer v) : node_(std::make_unique<Node>(Node{Json(v.v)})) {}
JsonValue::JsonValue(const char* v) : node_(std::make_unique<Node>(Node{Json(v)})) {}
JsonValue::JsonValue(std::string v) : node_(std::make_unique<Node>(Node{Json(std::move(v))})) {}
JsonValue::JsonValue(const JsonValue& o)
    : node_(o.node_ ? std::make_unique<Node>(*o.node_) : nullptr) {}
JsonValue::JsonValue(JsonValue&& o) noexcept = default;
JsonValue& JsonValue::operator=(const JsonValue& o) {
  if (this != &o) node_ = o.node_ ? std::make_unique<Node>(*o.node_) : nullptr;
  return *this;
}
JsonValue& JsonValue::operator=(JsonValue&& o) noexcept = default;
JsonValue::~JsonValue() = default;

JsonValue::Node& JsonValue::node() {
  if (!node_) node_ = std::make_unique<Node>();
  return *node_;
}

JsonValue JsonValue::object() {
  JsonValue v;
  v.node_->j = Json::object();
  return v;
}

JsonValue JsonValue::array() {
  JsonValue v;
  v.node_->j = Json::array();
  return v;
}

// The library would turn a null into an object or array on first use; the summary code relies
// on a wrong call being an error instead.
JsonValue& JsonValue::set(const std::string& key, JsonValue value) {
  Json& j = node().j;
  if (!j.is_object()) throw Error("JsonValue::set on a non-object");
  j[key] = std::move(value.node().j);
  return *this;
}

JsonValue& JsonValue::push(JsonValue value) {
  Json& j = node().j;
  if (!j.is_array()) throw Error("JsonValue::push on a non-array");
  j.push_back(std::move(value.node().j));
  return *this;
}

std::string JsonValue::dump() const { return node_ ? to_text(node_->j) : "null"; }

std::string json_quote(const std::string& s) { return to_text(Json(s)); }

std::string json_number(double v) { return to_text(number(v)); }

}  // namespace mlsale
