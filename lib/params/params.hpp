#pragma once
// Typed parameter registry for drivers: every key a case file or `--set` may touch is declared
// first (type, default, range or choices, doc), so a typo is an error instead of a silently
// ignored setting. Keys are dotted paths ("integrator.rtol") that map to nested TOML tables.
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace mlsale {

class Params {
 public:
  enum class Type { Real, Int, Bool, String };

  static constexpr double kInf = std::numeric_limits<double>::infinity();
  static constexpr std::int64_t kIntMin = std::numeric_limits<std::int64_t>::min();
  static constexpr std::int64_t kIntMax = std::numeric_limits<std::int64_t>::max();

  // Declarations are programming decisions, so misuse (bad key, redeclaration, default outside
  // its own range) throws Error, not ConfigError. Ranges are inclusive.
  void declare_real(const std::string& key, double def, const std::string& doc, double lo = -kInf,
                    double hi = kInf);
  void declare_int(const std::string& key, std::int64_t def, const std::string& doc,
                   std::int64_t lo = kIntMin, std::int64_t hi = kIntMax);
  void declare_bool(const std::string& key, bool def, const std::string& doc);
  void declare_string(const std::string& key, const std::string& def, const std::string& doc,
                      const std::vector<std::string>& choices = {});

  // All-or-nothing: a file with any bad entry leaves the registry unchanged.
  void load_file(const std::string& path);
  // The same for TOML text; `source` names it in messages (e.g. "run.h5:/@parameters").
  void load_string(const std::string& text, const std::string& source);
  // "key=value" from `--set`; the value is parsed by the declared type.
  void apply_override(const std::string& assignment);

  double get_real(const std::string& key) const;
  std::int64_t get_int(const std::string& key) const;
  bool get_bool(const std::string& key) const;
  const std::string& get_string(const std::string& key) const;

  bool is_declared(const std::string& key) const;
  // True once a file or an override gave the key a value; presets fill only the others.
  bool is_set(const std::string& key) const;
  Type type(const std::string& key) const;

  // Changes the default (and the value, unless the user set it).
  void set_default(const std::string& key, double value);
  void set_default(const std::string& key, int value);
  void set_default(const std::string& key, std::int64_t value);
  void set_default(const std::string& key, bool value);
  void set_default(const std::string& key, const std::string& value);
  void set_default(const std::string& key, const char* value);

  // Every resolved value as TOML (nested tables); load_file reads it back to the same values.
  std::string to_toml() const;
  // One row per key: key, type, default, range or choices, doc.
  std::string help() const;
  std::vector<std::string> keys() const;

 private:
  struct Entry {
    Type type = Type::Real;
    std::string doc;
    double real = 0, real_default = 0, lo = -kInf, hi = kInf;
    std::int64_t integer = 0, int_default = 0, ilo = kIntMin, ihi = kIntMax;
    bool boolean = false, bool_default = false;
    std::string str, str_default;
    std::vector<std::string> choices;
    bool set = false;
  };

  struct FileWalker;  // walks a parsed case file against the declarations

  Entry& declare(const std::string& key, Type type, const std::string& doc);
  const Entry& entry(const std::string& key, Type type) const;
  Entry& entry(const std::string& key, Type type);

  std::map<std::string, Entry> entries_;
};

const char* type_name(Params::Type type);

}  // namespace mlsale
