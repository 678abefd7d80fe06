#include "params/params.hpp"

#include <toml++/toml.h>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "core/errors.hpp"

namespace mlsale {

const char* type_name(Params::Type type) {
  switch (type) {
    case Params::Type::Real:
      return "real";
    case Params::Type::Int:
      return "int";
    case Params::Type::Bool:
      return "bool";
    case Params::Type::String:
      return "string";
  }
  return "?";
}

namespace {

// Shortest text that reads back to the same double, so messages and help stay readable.
std::string format_real(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*g", prec, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string format_int(std::int64_t v) { return std::to_string(v); }

std::string join(const std::vector<std::string>& items, const std::string& sep) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? sep : "") + items[i];
  return out;
}

std::string format_range_real(double lo, double hi) {
  return "[" + format_real(lo) + ", " + format_real(hi) + "]";
}

std::string format_range_int(std::int64_t lo, std::int64_t hi) {
  return "[" + format_int(lo) + ", " + format_int(hi) + "]";
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1])});
      diag = up;
    }
  }
  return row[b.size()];
}

void check_key_syntax(const std::string& key) {
  if (key.empty() || key.front() == '.' || key.back() == '.' || key.find("..") != std::string::npos)
    throw Error("Params: malformed key '" + key + "'");
  for (char c : key)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      throw Error("Params: key '" + key + "' has a character TOML would need to quote");
}

std::string describe(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::string:
      return "string \"" + *node.value<std::string>() + "\"";
    case toml::node_type::integer:
      return "integer " + format_int(*node.value<std::int64_t>());
    case toml::node_type::floating_point:
      return "real " + format_real(*node.value<double>());
    case toml::node_type::boolean:
      return std::string("bool ") + (*node.value<bool>() ? "true" : "false");
    case toml::node_type::array:
      return "an array";
    case toml::node_type::table:
      return "a table";
    default:
      return "a date/time";
  }
}

}  // namespace

// ---- declaration ----------------------------------------------------------------------------

Params::Entry& Params::declare(const std::string& key, Type type, const std::string& doc) {
  check_key_syntax(key);
  if (entries_.count(key)) throw Error("Params: '" + key + "' declared twice");
  // A key cannot be both a value and a table: TOML could not express both.
  for (const auto& [other, e] : entries_) {
    if (other.rfind(key + ".", 0) == 0 || key.rfind(other + ".", 0) == 0)
      throw Error("Params: '" + key + "' and '" + other + "' would need '" +
                  (other.size() < key.size() ? other : key) + "' to be both a value and a table");
  }
  Entry& e = entries_[key];
  e.type = type;
  e.doc = doc;
  return e;
}

namespace {
// The same checks guard declarations, set_default, files and overrides; `where` says which.
template <class Throw>
void check_real(const std::string& key, double v, double lo, double hi, const std::string& where,
                Throw fail) {
  if (!(v >= lo && v <= hi))
    fail(where + "parameter '" + key + "' = " + format_real(v) + " is outside the allowed range " +
         format_range_real(lo, hi));
}
template <class Throw>
void check_int(const std::string& key, std::int64_t v, std::int64_t lo, std::int64_t hi,
               const std::string& where, Throw fail) {
  if (v < lo || v > hi)
    fail(where + "parameter '" + key + "' = " + format_int(v) + " is outside the allowed range " +
         format_range_int(lo, hi));
}
template <class Throw>
void check_choice(const std::string& key, const std::string& v,
                  const std::vector<std::string>& choices, const std::string& where, Throw fail) {
  if (!choices.empty() && std::find(choices.begin(), choices.end(), v) == choices.end())
    fail(where + "parameter '" + key + "' = \"" + v +
         "\" is not one of the allowed choices: " + join(choices, ", "));
}
const auto throw_error = [](const std::string& m) { throw Error("Params: " + m); };
const auto throw_config = [](const std::string& m) { throw ConfigError(m); };
}  // namespace

void Params::declare_real(const std::string& key, double def, const std::string& doc, double lo,
                          double hi) {
  if (!(lo <= hi)) throw Error("Params: empty range for '" + key + "'");
  check_real(key, def, lo, hi, "default: ", throw_error);
  Entry& e = declare(key, Type::Real, doc);
  e.real = e.real_default = def;
  e.lo = lo;
  e.hi = hi;
}

void Params::declare_int(const std::string& key, std::int64_t def, const std::string& doc,
                         std::int64_t lo, std::int64_t hi) {
  if (lo > hi) throw Error("Params: empty range for '" + key + "'");
  check_int(key, def, lo, hi, "default: ", throw_error);
  Entry& e = declare(key, Type::Int, doc);
  e.integer = e.int_default = def;
  e.ilo = lo;
  e.ihi = hi;
}

void Params::declare_bool(const std::string& key, bool def, const std::string& doc) {
  Entry& e = declare(key, Type::Bool, doc);
  e.boolean = e.bool_default = def;
}

void Params::declare_string(const std::string& key, const std::string& def, const std::string& doc,
                            const std::vector<std::string>& choices) {
  check_choice(key, def, choices, "default: ", throw_error);
  Entry& e = declare(key, Type::String, doc);
  e.str = e.str_default = def;
  e.choices = choices;
}

// ---- lookup ---------------------------------------------------------------------------------

const Params::Entry& Params::entry(const std::string& key, Type type) const {
  auto it = entries_.find(key);
  if (it == entries_.end()) throw Error("Params: '" + key + "' was never declared");
  if (it->second.type != type)
    throw Error("Params: '" + key + "' is " + type_name(it->second.type) + ", asked for " +
                type_name(type));
  return it->second;
}

Params::Entry& Params::entry(const std::string& key, Type type) {
  return const_cast<Entry&>(static_cast<const Params&>(*this).entry(key, type));
}

double Params::get_real(const std::string& key) const { return entry(key, Type::Real).real; }
std::int64_t Params::get_int(const std::string& key) const { return entry(key, Type::Int).integer; }
bool Params::get_bool(const std::string& key) const { return entry(key, Type::Bool).boolean; }
const std::string& Params::get_string(const std::string& key) const {
  return entry(key, Type::String).str;
}

bool Params::is_declared(const std::string& key) const { return entries_.count(key) != 0; }

bool Params::is_set(const std::string& key) const {
  auto it = entries_.find(key);
  if (it == entries_.end()) throw Error("Params: '" + key + "' was never declared");
  return it->second.set;
}

Params::Type Params::type(const std::string& key) const {
  auto it = entries_.find(key);
  if (it == entries_.end()) throw Error("Params: '" + key + "' was never declared");
  return it->second.type;
}

std::vector<std::string> Params::keys() const {
  std::vector<std::string> out;
  for (const auto& kv : entries_) out.push_back(kv.first);
  return out;
}

// ---- presets --------------------------------------------------------------------------------

void Params::set_default(const std::string& key, double value) {
  Entry& e = entry(key, Type::Real);
  check_real(key, value, e.lo, e.hi, "set_default: ", throw_error);
  e.real_default = value;
  if (!e.set) e.real = value;
}

void Params::set_default(const std::string& key, int value) {
  set_default(key, static_cast<std::int64_t>(value));
}

void Params::set_default(const std::string& key, std::int64_t value) {
  // Presets write `1` for reals too; accept it the way a case file would.
  if (type(key) == Type::Real) return set_default(key, static_cast<double>(value));
  Entry& e = entry(key, Type::Int);
  check_int(key, value, e.ilo, e.ihi, "set_default: ", throw_error);
  e.int_default = value;
  if (!e.set) e.integer = value;
}

void Params::set_default(const std::string& key, bool value) {
  Entry& e = entry(key, Type::Bool);
  e.bool_default = value;
  if (!e.set) e.boolean = value;
}

void Params::set_default(const std::string& key, const std::string& value) {
  Entry& e = entry(key, Type::String);
  check_choice(key, value, e.choices, "set_default: ", throw_error);
  e.str_default = value;
  if (!e.set) e.str = value;
}

void Params::set_default(const std::string& key, const char* value) {
  set_default(key, std::string(value));
}

// ---- case files -----------------------------------------------------------------------------

struct Params::FileWalker {
  const std::map<std::string, Params::Entry>* declared;
  std::map<std::string, Params::Entry>* target;
  std::string path;

  std::string where(const toml::source_region& src) const {
    std::string w = path;
    if (src.begin.line) w += ":" + std::to_string(src.begin.line);
    return w + ": ";
  }

  bool is_table_prefix(const std::string& prefix) const {
    auto it = declared->lower_bound(prefix + ".");
    return it != declared->end() && it->first.rfind(prefix + ".", 0) == 0;
  }

  std::string suggestion(const std::string& key) const {
    std::string best;
    std::size_t best_d = std::max<std::size_t>(2, key.size() / 4) + 1;
    for (const auto& kv : *declared) {
      std::size_t d = edit_distance(key, kv.first);
      if (d < best_d) best_d = d, best = kv.first;
    }
    return best.empty() ? "" : " (did you mean '" + best + "'?)";
  }

  void walk(const toml::table& table, const std::string& prefix) {
    for (auto&& [k, node] : table) {
      const std::string key =
          prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      auto it = target->find(key);
      if (it == target->end()) {
        if (node.is_table() && is_table_prefix(key)) {
          walk(*node.as_table(), key);
          continue;
        }
        throw ConfigError(where(k.source()) + "unknown parameter '" + key + "'" + suggestion(key));
      }
      assign(key, it->second, node);
    }
  }

  void assign(const std::string& key, Params::Entry& e, const toml::node& node) const {
    const std::string w = where(node.source());
    auto wrong = [&] {
      throw ConfigError(w + "parameter '" + key + "' expects " + type_name(e.type) + ", got " +
                        describe(node));
    };
    switch (e.type) {
      case Params::Type::Real:
        if (node.is_floating_point())
          e.real = *node.value<double>();
        else if (node.is_integer())
          e.real = static_cast<double>(*node.value<std::int64_t>());
        else
          wrong();
        check_real(key, e.real, e.lo, e.hi, w, throw_config);
        break;
      case Params::Type::Int:
        if (!node.is_integer()) wrong();
        e.integer = *node.value<std::int64_t>();
        check_int(key, e.integer, e.ilo, e.ihi, w, throw_config);
        break;
      case Params::Type::Bool:
        if (!node.is_boolean()) wrong();
        e.boolean = *node.value<bool>();
        break;
      case Params::Type::String:
        if (!node.is_string()) wrong();
        e.str = *node.value<std::string>();
        check_choice(key, e.str, e.choices, w, throw_config);
        break;
    }
    e.set = true;
  }
};

void Params::load_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw IoError("case file '" + path + "' does not exist or is not a regular file");
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& err) {
    const auto& b = err.source().begin;
    throw ConfigError(path + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                      ": TOML syntax error: " + std::string(err.description()));
  }
  auto staged = entries_;  // all-or-nothing
  FileWalker walker{&entries_, &staged, path};
  walker.walk(root, "");
  entries_.swap(staged);
}

void Params::load_string(const std::string& text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& err) {
    const auto& b = err.source().begin;
    throw ConfigError(source + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                      ": TOML syntax error: " + std::string(err.description()));
  }
  auto staged = entries_;  // all-or-nothing
  FileWalker walker{&entries_, &staged, source};
  walker.walk(root, "");
  entries_.swap(staged);
}

void Params::apply_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos)
    throw ConfigError("--set expects key=value, got '" + assignment + "'");
  auto trim = [](std::string s) {
    const char* ws = " \t";
    s.erase(0, s.find_first_not_of(ws));
    s.erase(s.find_last_not_of(ws) + 1);
    return s;
  };
  const std::string key = trim(assignment.substr(0, eq));
  const std::string text = trim(assignment.substr(eq + 1));
  auto it = entries_.find(key);
  if (it == entries_.end()) {
    FileWalker w{&entries_, nullptr, ""};
    throw ConfigError("--set: unknown parameter '" + key + "'" + w.suggestion(key));
  }
  Entry& e = it->second;
  const std::string where = "--set " + key + ": ";
  auto wrong = [&] {
    throw ConfigError(where + "parameter '" + key + "' expects " + type_name(e.type) + ", got '" +
                      text + "'");
  };
  Entry staged = e;
  switch (e.type) {
    case Type::Real: {
      char* end = nullptr;
      errno = 0;
      staged.real = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || errno == ERANGE) wrong();
      check_real(key, staged.real, e.lo, e.hi, where, throw_config);
      break;
    }
    case Type::Int: {
      char* end = nullptr;
      errno = 0;
      staged.integer = std::strtoll(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || errno == ERANGE) wrong();
      check_int(key, staged.integer, e.ilo, e.ihi, where, throw_config);
      break;
    }
    case Type::Bool:
      if (text == "true" || text == "1")
        staged.boolean = true;
      else if (text == "false" || text == "0")
        staged.boolean = false;
      else
        wrong();
      break;
    case Type::String:
      staged.str = text;
      check_choice(key, staged.str, e.choices, where, throw_config);
      break;
  }
  staged.set = true;
  e = staged;
}

// ---- output ---------------------------------------------------------------------------------

std::string Params::to_toml() const {
  toml::table root;
  for (const auto& [key, e] : entries_) {
    toml::table* tbl = &root;
    std::size_t start = 0, dot;
    while ((dot = key.find('.', start)) != std::string::npos) {
      auto [it, inserted] = tbl->insert(key.substr(start, dot - start), toml::table{});
      tbl = it->second.as_table();
      start = dot + 1;
    }
    const std::string leaf = key.substr(start);
    switch (e.type) {
      case Type::Real:
        tbl->insert_or_assign(leaf, e.real);
        break;
      case Type::Int:
        tbl->insert_or_assign(leaf, e.integer);
        break;
      case Type::Bool:
        tbl->insert_or_assign(leaf, e.boolean);
        break;
      case Type::String:
        tbl->insert_or_assign(leaf, e.str);
        break;
    }
  }
  std::ostringstream out;
  out << root << "\n";
  return out.str();
}

std::string Params::help() const {
  struct Row {
    std::string key, type, def, allowed, doc;
  };
  std::vector<Row> rows{{"key", "type", "default", "allowed", "description"}};
  for (const auto& [key, e] : entries_) {
    Row r{key, type_name(e.type), "", "", e.doc};
    switch (e.type) {
      case Type::Real:
        r.def = format_real(e.real_default);
        if (e.lo != -kInf || e.hi != kInf) r.allowed = format_range_real(e.lo, e.hi);
        break;
      case Type::Int:
        r.def = format_int(e.int_default);
        if (e.ilo != kIntMin || e.ihi != kIntMax) r.allowed = format_range_int(e.ilo, e.ihi);
        break;
      case Type::Bool:
        r.def = e.bool_default ? "true" : "false";
        r.allowed = "true|false";
        break;
      case Type::String:
        r.def = "\"" + e.str_default + "\"";
        r.allowed = join(e.choices, "|");
        break;
    }
    rows.push_back(r);
  }
  std::size_t w[4] = {0, 0, 0, 0};
  for (const auto& r : rows) {
    w[0] = std::max(w[0], r.key.size());
    w[1] = std::max(w[1], r.type.size());
    w[2] = std::max(w[2], r.def.size());
    w[3] = std::max(w[3], r.allowed.size());
  }
  std::string out;
  auto pad = [](const std::string& s, std::size_t n) { return s + std::string(n - s.size(), ' '); };
  for (const auto& r : rows)
    out += pad(r.key, w[0]) + "  " + pad(r.type, w[1]) + "  " + pad(r.def, w[2]) + "  " +
           pad(r.allowed, w[3]) + "  " + r.doc + "\n";
  return out;
}

}  // namespace mlsale
