#include "params/settings_table.hpp"

#include <cstdio>

namespace mlsale {

std::string toml_text(const SettingValue& v) {
  if (const auto* r = std::get_if<double>(&v)) {
    // What std::ostream writes with precision 17 (the scheme TOML stored in every output file
    // was written that way, so the text stays byte-identical).
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", *r);
    return buf;
  }
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  if (const auto* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  std::string out = "\"";
  for (char c : std::get<std::string>(v)) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

SettingValue param_value(const Params& p, const std::string& key) {
  switch (p.type(key)) {
    case Params::Type::Real:
      return p.get_real(key);
    case Params::Type::Int:
      return p.get_int(key);
    case Params::Type::Bool:
      return p.get_bool(key);
    case Params::Type::String:
      return p.get_string(key);
  }
  throw Error("param_value: unknown type of '" + key + "'");
}

void declare_param(Params& p, const std::string& key, Params::Type type, const SettingValue& def,
                   const std::string& help, double lo, double hi, std::int64_t ilo,
                   std::int64_t ihi, const std::vector<std::string>& choices) {
  switch (type) {
    case Params::Type::Real:
      return p.declare_real(key, std::get<double>(def), help, lo, hi);
    case Params::Type::Int:
      return p.declare_int(key, std::get<std::int64_t>(def), help, ilo, ihi);
    case Params::Type::Bool:
      return p.declare_bool(key, std::get<bool>(def), help);
    case Params::Type::String:
      return p.declare_string(key, std::get<std::string>(def), help, choices);
  }
}

}  // namespace mlsale
