#pragma once
// SettingsTable<T>: a settings struct described once, as a list of entries {key, field, type,
// default, range or names, help}. Everything that used to repeat the fields comes from that one
// list: declaring the keys in Params (and so `--help`), reading them back into the struct, the
// struct's TOML text, and the parameters stored with a run for restarts.
//
//   const auto table = SettingsTable<Gas>("physics")
//       .real("gamma", &Gas::gamma, "ratio of specific heats", 1.0, 5.0 / 3.0)
//       .choice("law", &Gas::law, law_names, "equation of state");
//   table.declare(p, Gas{});     // the struct's own defaults are the declared ones
//   Gas g;
//   table.read_all(p, g);        // or read_set: only keys a file or --set gave
//
// Enums are C++ enums in the struct and names in Params (a String key whose choices are the
// enum's EnumNames), so a case file says `law = "ideal"` and the code never compares strings.
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "core/errors.hpp"
#include "params/params.hpp"

namespace mlsale {

// One value of a setting as Params holds it; enums are held by name.
using SettingValue = std::variant<double, std::int64_t, bool, std::string>;

// The TOML text of a value: reals with 17 significant digits (%.17g, which always reads back
// to the same double), strings quoted.
std::string toml_text(const SettingValue& v);
// The value of a declared key, by the type it was declared with.
SettingValue param_value(const Params& p, const std::string& key);
// Declares `key` in p with the default `def` (whose alternative must match `type`).
void declare_param(Params& p, const std::string& key, Params::Type type, const SettingValue& def,
                   const std::string& help, double lo, double hi, std::int64_t ilo,
                   std::int64_t ihi, const std::vector<std::string>& choices);

// The one name table of an enum: the names a case file uses, in the order `--help` lists them.
template <class E>
class EnumNames {
 public:
  EnumNames(std::initializer_list<std::pair<E, std::string>> names) : names_(names) {}
  explicit EnumNames(std::vector<std::pair<E, std::string>> names) : names_(std::move(names)) {}

  // The names a module already gives its enum (its to_string), so they exist only there.
  template <class Name>
  static EnumNames from(std::initializer_list<E> values, Name name) {
    std::vector<std::pair<E, std::string>> names;
    for (const E& v : values) names.emplace_back(v, std::string(name(v)));
    return EnumNames(std::move(names));
  }

  // The same names for a std::optional<E>, with `none_name` (listed first) for no value.
  EnumNames<std::optional<E>> with_none(const std::string& none_name) const {
    std::vector<std::pair<std::optional<E>, std::string>> names{{std::nullopt, none_name}};
    for (const auto& [v, n] : names_) names.emplace_back(v, n);
    return EnumNames<std::optional<E>>(std::move(names));
  }

  const std::string& name(const E& v) const {
    for (const auto& [e, n] : names_)
      if (e == v) return n;
    throw Error("EnumNames: a value without a name");
  }

  // `key` names the setting in the message, e.g. "scheme.flux = 'x' is not one of: g, ...".
  E parse(const std::string& key, const std::string& text) const {
    for (const auto& [e, n] : names_)
      if (n == text) return e;
    std::string all;
    for (const auto& [e, n] : names_) all += (all.empty() ? "" : ", ") + n;
    throw ConfigError(key + " = '" + text + "' is not one of: " + all);
  }

  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& [e, n] : names_) out.push_back(n);
    return out;
  }

 private:
  std::vector<std::pair<E, std::string>> names_;
};

template <class T>
class SettingsTable {
 public:
  struct Entry {
    std::string key;   // as Params knows it: "scheme.flux"
    std::string leaf;  // inside the TOML section: "flux"
    Params::Type type = Params::Type::Real;
    std::string help;
    double lo = -Params::kInf, hi = Params::kInf;               // Real, inclusive
    std::int64_t ilo = Params::kIntMin, ihi = Params::kIntMax;  // Int, inclusive
    std::vector<std::string> choices;  // String: enum names or allowed texts (empty: any text)
    std::function<SettingValue(const T&)> get;
    std::function<void(T&, const SettingValue&)> set;  // ConfigError naming key: unknown name
    std::function<SettingValue(const T&)> written;     // to_toml and restart files
  };

  // `section` is the TOML table of the keys ("scheme" gives scheme.flux); "" for top-level keys.
  explicit SettingsTable(std::string section) : section_(std::move(section)) {}

  // `field`: a pointer to a data member of T, or a callable giving a reference to a nested one,
  // `[](auto& s) -> auto& { return s.approx.degree; }` (called with T& and const T&).
  template <class Field>
  SettingsTable& real(const std::string& leaf, Field field, const std::string& help,
                      double lo = -Params::kInf, double hi = Params::kInf) {
    auto acc = access(field);
    using V = field_type<decltype(acc)>;
    Entry& e = add(leaf, Params::Type::Real, help);
    e.lo = lo;
    e.hi = hi;
    e.get = [acc](const T& s) { return SettingValue(static_cast<double>(acc(s))); };
    e.set = [acc](T& s, const SettingValue& v) { acc(s) = static_cast<V>(std::get<double>(v)); };
    e.written = e.get;
    return *this;
  }

  template <class Field>
  SettingsTable& integer(const std::string& leaf, Field field, const std::string& help,
                         std::int64_t lo = Params::kIntMin, std::int64_t hi = Params::kIntMax) {
    auto acc = access(field);
    using V = field_type<decltype(acc)>;
    Entry& e = add(leaf, Params::Type::Int, help);
    e.ilo = lo;
    e.ihi = hi;
    e.get = [acc](const T& s) { return SettingValue(static_cast<std::int64_t>(acc(s))); };
    e.set = [acc](T& s, const SettingValue& v) {
      acc(s) = static_cast<V>(std::get<std::int64_t>(v));
    };
    e.written = e.get;
    return *this;
  }

  template <class Field>
  SettingsTable& boolean(const std::string& leaf, Field field, const std::string& help) {
    auto acc = access(field);
    Entry& e = add(leaf, Params::Type::Bool, help);
    e.get = [acc](const T& s) { return SettingValue(static_cast<bool>(acc(s))); };
    e.set = [acc](T& s, const SettingValue& v) { acc(s) = std::get<bool>(v); };
    e.written = e.get;
    return *this;
  }

  // Free text (a file name, an ARKODE table name), or one of `choices` when they are given.
  template <class Field>
  SettingsTable& text(const std::string& leaf, Field field, const std::string& help,
                      std::vector<std::string> choices = {}) {
    auto acc = access(field);
    Entry& e = add(leaf, Params::Type::String, help);
    e.choices = std::move(choices);
    e.get = [acc](const T& s) { return SettingValue(std::string(acc(s))); };
    e.set = [acc](T& s, const SettingValue& v) { acc(s) = std::get<std::string>(v); };
    e.written = e.get;
    return *this;
  }

  // An enum field (or a std::optional of one, with EnumNames::with_none), held in Params by name.
  template <class Field, class E>
  SettingsTable& choice(const std::string& leaf, Field field, const EnumNames<E>& names,
                        const std::string& help) {
    auto acc = access(field);
    static_assert(std::is_same_v<field_type<decltype(acc)>, E>,
                  "the names table is not the field's enum");
    Entry& e = add(leaf, Params::Type::String, help);
    e.choices = names.names();
    const std::string key = e.key;
    e.get = [acc, names](const T& s) { return SettingValue(names.name(acc(s))); };
    e.set = [acc, names, key](T& s, const SettingValue& v) {
      acc(s) = names.parse(key, std::get<std::string>(v));
    };
    e.written = e.get;
    return *this;
  }

  // The last entry writes f(settings) to TOML and restart files instead of its field: a value
  // whose default means "resolved later" (0: by the degree) is stored as what it resolved to.
  template <class F>
  SettingsTable& written_as(F f) {
    Entry& e = entries_.back();
    const Params::Type type = e.type;
    e.written = [f, type](const T& s) -> SettingValue {
      const auto v = std::invoke(f, s);
      if constexpr (std::is_arithmetic_v<decltype(v)>) {
        if (type == Params::Type::Real) return static_cast<double>(v);
        if (type == Params::Type::Int) return static_cast<std::int64_t>(v);
        if (type == Params::Type::Bool) return static_cast<bool>(v);
        throw Error("SettingsTable::written_as: a number for a string key");
      } else {
        return std::string(v);
      }
    };
    return *this;
  }

  // What one driver declares differently for a leaf: its own help text (what `re` is measured
  // on) or range (a low-Mach case's Mach number); unset members keep the table's.
  struct Override {
    std::optional<std::string> help;
    std::optional<double> lo, hi;  // Int keys take them as integers
  };

  // Declares every key with the value of its field in `defaults` as default, so the struct's
  // defaults and the declared ones cannot disagree.
  void declare(Params& p, const T& defaults,
               const std::map<std::string, Override>& overrides = {}) const {
    for (const Entry& e : entries_) {
      auto it = overrides.find(e.leaf);
      if (it == overrides.end()) {
        declare_param(p, e.key, e.type, e.get(defaults), e.help, e.lo, e.hi, e.ilo, e.ihi,
                      e.choices);
        continue;
      }
      const Override& o = it->second;
      declare_param(p, e.key, e.type, e.get(defaults), o.help.value_or(e.help), o.lo.value_or(e.lo),
                    o.hi.value_or(e.hi), o.lo ? static_cast<std::int64_t>(*o.lo) : e.ilo,
                    o.hi ? static_cast<std::int64_t>(*o.hi) : e.ihi, e.choices);
    }
  }

  // Every field from p (the declared defaults where nothing set a key).
  void read_all(const Params& p, T& s) const {
    for (const Entry& e : entries_) e.set(s, param_value(p, e.key));
  }
  // Only the fields whose key a case file or --set gave: the others keep what s has (a preset).
  void read_set(const Params& p, T& s) const {
    for (const Entry& e : entries_)
      if (p.is_set(e.key)) e.set(s, param_value(p, e.key));
  }

  // "[section]" and one `leaf = value` line per entry, in the table's order.
  std::string to_toml(const T& s) const {
    std::string out = section_.empty() ? "" : "[" + section_ + "]\n";
    for (const Entry& e : entries_) out += e.leaf + " = " + toml_text(e.written(s)) + "\n";
    return out;
  }

  // Sets every key of p to the value s writes, marked set, so that the parameters stored with a
  // run give back s itself and not the declared defaults over a preset.
  void store(const T& s, Params& p) const {
    p.load_string(to_toml(s), "resolved " + (section_.empty() ? "settings" : section_));
  }

  // The keys whose fields differ between a and b (tests: round trips, field coverage).
  std::vector<std::string> differences(const T& a, const T& b) const {
    std::vector<std::string> out;
    for (const Entry& e : entries_)
      if (e.get(a) != e.get(b)) out.push_back(e.key);
    return out;
  }

  const std::vector<Entry>& entries() const { return entries_; }
  const std::string& section() const { return section_; }

 private:
  template <class Acc>
  using field_type = std::remove_cv_t<
      std::remove_reference_t<decltype(std::declval<const Acc&>()(std::declval<T&>()))>>;

  template <class Field>
  static auto access(Field f) {
    if constexpr (std::is_member_object_pointer_v<Field>) return [f](auto& s) -> auto& {
        return s.*f;
      };
    else
      return f;
  }

  Entry& add(const std::string& leaf, Params::Type type, const std::string& help) {
    for (const Entry& e : entries_)
      if (e.leaf == leaf) throw Error("SettingsTable: '" + leaf + "' listed twice");
    Entry& e = entries_.emplace_back();
    e.leaf = leaf;
    e.key = section_.empty() ? leaf : section_ + "." + leaf;
    e.type = type;
    e.help = help;
    return e;
  }

  std::string section_;
  std::vector<Entry> entries_;
};

}  // namespace mlsale
