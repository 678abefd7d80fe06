// SchemeSettings and its presets (design §5, paper §5): every preset resolves from
// `scheme.preset` alone and validates, individual keys override the preset, inconsistent
// combinations are rejected with a message naming both fields, and to_toml lists every
// [scheme] key and reads back to the same settings.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>

#include "core/errors.hpp"
#include "params/params.hpp"
#include "params/settings_table.hpp"
#include "scheme/scheme_settings.hpp"
#include "support/tmp_dir.hpp"

using namespace mlsale;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// Resolves the settings exactly as a driver does: declarations, then `--set` assignments in
// order (`--scheme NAME` is the assignment scheme.preset=NAME), then scheme_from_parameters.
SchemeSettings resolve(const std::vector<std::string>& sets) {
  Params p;
  declare_scheme_parameters(p);
  for (const auto& s : sets) p.apply_override(s);
  return scheme_from_parameters(p);
}

std::string error_of(const std::vector<std::string>& sets) {
  try {
    resolve(sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

fs::path tmp_dir() { return testing::test_tmp_dir(); }

// Every data member of SchemeSettings, its ApproxSettings expanded. The structured bindings stop
// compiling when a member is added or removed, so a new field cannot be forgotten here, and the
// field-coverage test below then fails until the table lists it.
auto members(const SchemeSettings& s) {
  const auto& [preset, approx, h_over_dx, irregular_degree, irregularity_limit, flux, area,
               transport, shifting, evolve_volume, volume_relaxation, riemann, reconstruction,
               limiter, venkat_k, gizmo_psi1, gizmo_psi2, gizmo_reach, gizmo_overshoot,
               viscous_flux, viscous_degree, viscous_area, low_mach, skin_factor,
               smoothing_length] = s;
  const auto& [kernel, degree, gradient, hessian, min_rcond] = approx;
  return std::make_tuple(preset, kernel, degree, gradient, hessian, min_rcond, h_over_dx,
                         irregular_degree, irregularity_limit, flux, area, transport, shifting,
                         evolve_volume, volume_relaxation, riemann, reconstruction, limiter,
                         venkat_k, gizmo_psi1, gizmo_psi2, gizmo_reach, gizmo_overshoot,
                         viscous_flux, viscous_degree, viscous_area, low_mach, skin_factor,
                         smoothing_length);
}
const std::vector<std::string> member_names = {"preset",
                                               "approx.kernel",
                                               "approx.degree",
                                               "approx.gradient",
                                               "approx.hessian",
                                               "approx.min_rcond",
                                               "h_over_dx",
                                               "irregular_degree",
                                               "irregularity_limit",
                                               "flux",
                                               "area",
                                               "transport",
                                               "shifting",
                                               "evolve_volume",
                                               "volume_relaxation",
                                               "riemann",
                                               "reconstruction",
                                               "limiter",
                                               "venkat_k",
                                               "gizmo_psi1",
                                               "gizmo_psi2",
                                               "gizmo_reach",
                                               "gizmo_overshoot",
                                               "viscous_flux",
                                               "viscous_degree",
                                               "viscous_area",
                                               "low_mach",
                                               "skin_factor",
                                               "smoothing_length"};

template <class Tuple, std::size_t... I>
std::vector<bool> differing(const Tuple& a, const Tuple& b, std::index_sequence<I...>) {
  return {(std::get<I>(a) != std::get<I>(b))...};
}

std::vector<std::string> changed_members(const SchemeSettings& a, const SchemeSettings& b) {
  const auto ta = members(a), tb = members(b);
  const auto d = differing(ta, tb, std::make_index_sequence<std::tuple_size_v<decltype(ta)>>{});
  REQUIRE(d.size() == member_names.size());
  std::vector<std::string> out;
  for (std::size_t k = 0; k < d.size(); ++k)
    if (d[k]) out.push_back(member_names[k]);
  return out;
}

// A value of the entry other than the one it has in s, inside the entry's range.
SettingValue other_value(const SettingsTable<SchemeSettings>::Entry& e, const SchemeSettings& s) {
  const SettingValue now = e.get(s);
  switch (e.type) {
    case Params::Type::Real: {
      const double v = std::get<double>(now);
      return v != e.hi ? e.hi : e.lo;
    }
    case Params::Type::Int: {
      const std::int64_t v = std::get<std::int64_t>(now);
      return v != e.ihi ? e.ihi : e.ilo;
    }
    case Params::Type::Bool:
      return !std::get<bool>(now);
    case Params::Type::String:
      for (const auto& c : e.choices)
        if (c != std::get<std::string>(now)) return c;
      return std::get<std::string>(now) + "x";
  }
  return now;
}

}  // namespace

TEST_CASE("every preset resolves from scheme.preset alone and validates", "[scheme]") {
  const auto names = scheme_preset_names();
  CHECK(names == std::vector<std::string>{"mls-sph-ale", "fvpm", "sph-ale", "gizmo-mfv", "fpm"});
  for (const auto& name : names) {
    INFO(name);
    const SchemeSettings direct = scheme_preset(name);
    CHECK_NOTHROW(direct.validate());
    const SchemeSettings s = resolve({"scheme.preset=" + name});
    CHECK(s.preset == name);
    CHECK(s.to_toml() == direct.to_toml());
  }
  // The rows of the table in docs/schemes.md.
  auto s = scheme_preset("mls-sph-ale");
  CHECK(s.approx.gradient == GradientStrategy::mls);
  CHECK(s.approx.degree == 1);
  CHECK(s.flux == FluxForm::g_minus_fi);
  CHECK(s.area == AreaForm::consistent_conservative);
  s = scheme_preset("fvpm");
  CHECK(s.approx.gradient == GradientStrategy::shepard);
  CHECK(s.approx.degree == 0);
  CHECK(s.flux == FluxForm::g);
  CHECK(s.area == AreaForm::closed);  // Eq. 81 closed: the Sod middle states (docs/schemes.md)
  CHECK(s.transport == Transport::lagrangian);
  CHECK(s.reconstruction == Reconstruction::first_order);
  s = scheme_preset("sph-ale");
  CHECK(s.approx.gradient == GradientStrategy::kernel);
  CHECK(s.flux == FluxForm::g);
  CHECK(s.transport == Transport::lagrangian);
  CHECK(s.reconstruction == Reconstruction::first_order);
  s = scheme_preset("gizmo-mfv");
  CHECK(s.approx.gradient == GradientStrategy::renormalized_kernel);
  CHECK(s.flux == FluxForm::g);
  CHECK(s.transport == Transport::lagrangian);
  CHECK(s.reconstruction == Reconstruction::linear);
  CHECK(s.limiter == Limiter::gizmo);  // GIZMO's pairwise limiter (Hopkins 2015, Eq. B2-B3)
  CHECK(s.gizmo_reach == 0.0);         // without its cell-wise stage (docs/schemes.md)
  s = scheme_preset("fpm");
  CHECK(s.approx.gradient == GradientStrategy::mls);
  CHECK(s.area == AreaForm::collocation);
  CHECK(s.flux == FluxForm::g_minus_fi);
  CHECK(s.transport == Transport::eulerian);
  CHECK_FALSE(s.evolve_volume);

  CHECK_THAT(error_of({"scheme.preset=sph"}), Contains("mls-sph-ale, fvpm, sph-ale"));
  CHECK_THROWS_AS(scheme_preset("gizmo"), ConfigError);
}

TEST_CASE("individual keys override the preset; the others come from the preset", "[scheme]") {
  // --scheme fvpm --set scheme.reconstruction=linear --set scheme.riemann=roe
  SchemeSettings s =
      resolve({"scheme.preset=fvpm", "scheme.reconstruction=linear", "scheme.riemann=roe",
               "scheme.transport=ale", "scheme.shifting=0.05"});
  CHECK(s.preset == "fvpm");
  CHECK(s.reconstruction == Reconstruction::linear);
  CHECK(s.riemann == RiemannSolver::roe);
  CHECK(s.transport == Transport::ale);
  CHECK(s.shifting == 0.05);
  CHECK(s.approx.gradient == GradientStrategy::shepard);  // from the preset
  CHECK(s.flux == FluxForm::g);                           // from the preset

  // The order of the assignments does not matter: the preset never overwrites a set key.
  SchemeSettings t =
      resolve({"scheme.riemann=roe", "scheme.reconstruction=linear", "scheme.transport=ale",
               "scheme.shifting=0.05", "scheme.preset=fvpm"});
  CHECK(t.to_toml() == s.to_toml());

  // The default preset's consistent (conservative) areas stay on fixed clouds; moving clouds get
  // the closed areas unless scheme.area is given.
  CHECK(resolve({}).area == AreaForm::consistent_conservative);
  CHECK(resolve({"scheme.transport=ale"}).area == AreaForm::closed);
  CHECK(resolve({"scheme.transport=lagrangian"}).area == AreaForm::closed);
  CHECK(resolve({"scheme.transport=ale"}).volume_relaxation == 0.05);
  CHECK(resolve({"scheme.preset=fvpm"}).volume_relaxation == 0.0);
  CHECK(resolve({"scheme.transport=ale", "scheme.area=consistent"}).area == AreaForm::consistent);
  CHECK(resolve({"scheme.area=consistent"}).area == AreaForm::consistent);
  CHECK(resolve({"scheme.area=antisymmetric"}).area == AreaForm::antisymmetric);

  // A gradient strategy set without a degree brings its own degree.
  s = resolve({"scheme.preset=mls-sph-ale", "scheme.gradient=kernel"});
  CHECK(s.approx.gradient == GradientStrategy::kernel);
  CHECK(s.approx.degree == 0);
  s = resolve({"scheme.preset=sph-ale", "scheme.gradient=mls"});
  CHECK(s.approx.degree == 1);
  s = resolve({"scheme.preset=sph-ale", "scheme.gradient=mls", "scheme.degree=2",
               "scheme.reconstruction=quadratic"});
  CHECK(s.approx.degree == 2);
  CHECK(s.approx.hessian);

  // First order over gizmo-mfv takes its limiter away with it; asked for together, rejected.
  s = resolve({"scheme.preset=gizmo-mfv", "scheme.reconstruction=first_order"});
  CHECK(s.limiter == Limiter::none);
  CHECK_THROWS_AS(resolve({"scheme.preset=gizmo-mfv", "scheme.reconstruction=first_order",
                           "scheme.limiter=gizmo"}),
                  ConfigError);
  s = resolve({"scheme.preset=gizmo-mfv", "scheme.gizmo_reach=0", "scheme.gizmo_psi2=0.5"});
  CHECK(s.limiter == Limiter::gizmo);
  CHECK(s.gizmo_reach == 0.0);
  CHECK(s.gizmo_psi2 == 0.5);

  // Gizmo-MFV, made Eulerian: a user-level variant the equivalence tests also use.
  s = resolve({"scheme.preset=gizmo-mfv", "scheme.transport=eulerian", "scheme.riemann=rusanov",
               "scheme.kernel=gaussian", "scheme.h_over_dx=1.5"});
  CHECK(s.transport == Transport::eulerian);
  CHECK(s.riemann == RiemannSolver::rusanov);
  CHECK(s.approx.kernel == KernelType::gaussian);
  CHECK(s.effective_h_over_dx() == 1.5);
  CHECK(s.approx.gradient == GradientStrategy::renormalized_kernel);
}

TEST_CASE("inconsistent combinations are rejected with a message naming both fields", "[scheme]") {
  struct Bad {
    std::vector<std::string> sets;
    std::string a, b;
  };
  const std::vector<Bad> bad = {
      {{"scheme.preset=fpm", "scheme.transport=lagrangian"}, "scheme.area", "scheme.transport"},
      {{"scheme.preset=fpm", "scheme.evolve_volume=true"}, "scheme.area", "scheme.evolve_volume"},
      {{"scheme.preset=fpm", "scheme.flux=g"}, "scheme.area", "scheme.flux"},
      {{"scheme.preset=sph-ale", "scheme.evolve_volume=false"},
       "scheme.transport",
       "scheme.evolve_volume"},
      {{"scheme.preset=fvpm", "scheme.limiter=barth_jespersen"},
       "scheme.limiter",
       "scheme.reconstruction"},
      {{"scheme.preset=fvpm", "scheme.degree=2"}, "scheme.gradient", "scheme.degree"},
      {{"scheme.preset=mls-sph-ale", "scheme.gradient=kernel", "scheme.degree=1"},
       "scheme.gradient",
       "scheme.degree"},
      {{"scheme.preset=mls-sph-ale", "scheme.degree=0"}, "scheme.gradient", "scheme.degree"},
      {{"scheme.preset=gizmo-mfv", "scheme.reconstruction=quadratic"},
       "scheme.reconstruction",
       "scheme.gradient"},
      {{"scheme.preset=mls-sph-ale", "scheme.reconstruction=quadratic"},
       "scheme.reconstruction",
       "scheme.degree"},
      {{"scheme.preset=sph-ale", "scheme.viscous_degree=2"},
       "scheme.viscous_degree",
       "scheme.gradient"},
      {{"scheme.preset=fpm", "scheme.viscous_area=consistent"},
       "scheme.viscous_area",
       "scheme.area"},
  };
  for (const auto& c : bad) {
    std::string all;
    for (const auto& s : c.sets) all += s + " ";
    INFO(all);
    const std::string msg = error_of(c.sets);
    CHECK_THAT(msg, Contains("inconsistent scheme"));
    CHECK_THAT(msg, Contains(c.a));
    CHECK_THAT(msg, Contains(c.b));
  }
}

TEST_CASE("to_toml lists every [scheme] key and reads back to the same settings", "[scheme]") {
  Params declared;
  declare_scheme_parameters(declared);
  std::set<std::string> scheme_keys;
  for (const auto& k : declared.keys())
    if (k.rfind("scheme.", 0) == 0) scheme_keys.insert(k.substr(7));
  CHECK(scheme_keys.size() >= 16);

  for (const auto& name : scheme_preset_names()) {
    INFO(name);
    const SchemeSettings s = scheme_preset(name);
    const std::string toml = s.to_toml();
    std::set<std::string> listed;
    std::istringstream in(toml);
    std::string line;
    while (std::getline(in, line)) {
      const auto eq = line.find(" = ");
      if (eq != std::string::npos) listed.insert(line.substr(0, eq));
    }
    CHECK(listed == scheme_keys);

    // Round trip through a case file: the file sets every key, the preset fills nothing.
    const fs::path f = tmp_dir() / ("scheme_" + name + ".toml");
    std::ofstream(f) << toml;
    Params p;
    declare_scheme_parameters(p);
    p.load_file(f.string());
    CHECK(scheme_from_parameters(p).to_toml() == toml);
  }
}

TEST_CASE("viscous gradient degree and viscous areas: unset means the scheme's own", "[scheme]") {
  Params p;
  declare_scheme_parameters(p);
  SchemeSettings s = scheme_from_parameters(p);
  CHECK(s.viscous_degree == 0);
  CHECK(s.effective_viscous_degree() == s.approx.degree);
  CHECK_FALSE(s.viscous_area.has_value());
  CHECK_THAT(s.to_toml(), Contains("viscous_area = \"same\""));
  p.apply_override("scheme.viscous_degree=2");
  p.apply_override("scheme.viscous_area=consistent_walls");
  s = scheme_from_parameters(p);
  CHECK(s.effective_viscous_degree() == 2);
  REQUIRE(s.viscous_area.has_value());
  CHECK(*s.viscous_area == AreaForm::consistent_walls);
  CHECK(s.area == AreaForm::consistent_conservative);  // the advective areas stay the preset's
}

TEST_CASE("the scheme table: every preset round-trips through to_toml and Params", "[scheme]") {
  const auto& table = scheme_settings_table();
  for (const auto& name : scheme_preset_names()) {
    INFO(name);
    SchemeSettings s = scheme_preset(name);
    Params p;
    declare_scheme_parameters(p);
    p.load_string(s.to_toml(), "preset.toml");
    const SchemeSettings back = scheme_from_parameters(p);
    // h_over_dx = 0 ("by the degree") is written as the value it resolves to.
    s.h_over_dx = s.effective_h_over_dx();
    CHECK(table.differences(back, s).empty());
    CHECK(changed_members(back, s).empty());
    CHECK(back.to_toml() == s.to_toml());

    // store_scheme_parameters: every key set, to the resolved value.
    Params stored;
    declare_scheme_parameters(stored);
    store_scheme_parameters(s, stored);
    for (const auto& e : table.entries()) CHECK(stored.is_set(e.key));
    CHECK(scheme_from_parameters(stored).to_toml() == s.to_toml());
  }
}

TEST_CASE("the scheme table lists every field of SchemeSettings once", "[scheme]") {
  const auto& table = scheme_settings_table();
  Params declared;
  declare_scheme_parameters(declared);
  CHECK(declared.keys().size() == table.entries().size());

  // Each entry moves exactly one member, and a non-default value of it survives to_toml and
  // parsing; together the entries move every member but the two that are no case keys.
  const SchemeSettings d = scheme_preset("mls-sph-ale");
  std::set<std::string> covered;
  for (const auto& e : table.entries()) {
    INFO(e.key);
    SchemeSettings s = d;
    e.set(s, other_value(e, d));
    const auto changed = changed_members(s, d);
    REQUIRE(changed.size() == 1);
    CHECK(covered.insert(changed.front()).second);
    CHECK(table.differences(s, d) == std::vector<std::string>{e.key});

    Params p;
    declare_scheme_parameters(p);
    p.load_string(table.to_toml(s), "one_field.toml");
    SchemeSettings back = d;
    table.read_all(p, back);
    SchemeSettings expect = s;  // h_over_dx = 0 reads back as what it resolves to
    expect.h_over_dx = expect.effective_h_over_dx();
    CHECK(changed_members(back, expect).empty());
  }
  // Derived (scheme_from_parameters sets it from the reconstruction) and a numerical guard.
  covered.insert("approx.hessian");
  covered.insert("approx.min_rcond");
  CHECK(covered == std::set<std::string>(member_names.begin(), member_names.end()));
}

TEST_CASE("every enum name of the scheme parses and prints", "[scheme]") {
  const auto& table = scheme_settings_table();
  int enums = 0;
  for (const auto& e : table.entries()) {
    if (e.type != Params::Type::String) continue;
    ++enums;
    REQUIRE_FALSE(e.choices.empty());
    for (const auto& name : e.choices) {
      INFO(e.key << " = " << name);
      Params p;
      declare_scheme_parameters(p);
      p.apply_override(e.key + "=" + name);
      SchemeSettings s;
      table.read_set(p, s);
      CHECK(std::get<std::string>(e.get(s)) == name);
      CHECK_THAT(table.to_toml(s), Contains(e.leaf + " = \"" + name + "\"\n"));
    }
  }
  CHECK(enums == 13);  // the preset and twelve enums
  CHECK(to_string(FluxForm::g) == "g");
  CHECK(to_string(AreaForm::consistent_walls_closed) == "consistent_walls_closed");
  CHECK(to_string(Transport::ale) == "ale");
  CHECK(to_string(SmoothingLength::volume) == "volume");
  CHECK(to_string(ViscousFlux::average) == "average");
  CHECK(to_string(LowMachFix::thornber_pairs) == "thornber_pairs");
}

TEST_CASE("unknown names and values out of range are ConfigErrors naming the key", "[scheme]") {
  CHECK_THAT(error_of({"scheme.area=closd"}), Contains("scheme.area"));
  CHECK_THAT(error_of({"scheme.area=closd"}), Contains("consistent_walls_closed"));
  CHECK_THAT(error_of({"scheme.riemann=exact"}), Contains("scheme.riemann"));
  CHECK_THAT(error_of({"scheme.riemann=exact"}), Contains("central, rusanov, hllc, roe"));
  CHECK_THAT(error_of({"scheme.shifting=1.5"}), Contains("scheme.shifting"));
  CHECK_THAT(error_of({"scheme.shifting=1.5"}), Contains("[0, 1]"));
  CHECK_THAT(error_of({"scheme.degree=4"}), Contains("scheme.degree"));
  CHECK_THAT(error_of({"scheme.degree=4"}), Contains("[0, 3]"));
  Params p;
  declare_scheme_parameters(p);
  CHECK_THROWS_AS(p.load_string("[scheme]\nviscous_area = \"never\"\n", "case.toml"), ConfigError);
  // A name reaching the table without Params' check still names the key.
  for (const auto& e : scheme_settings_table().entries()) {
    if (e.key != "scheme.low_mach") continue;
    SchemeSettings s;
    try {
      e.set(s, std::string("thornbr"));
      FAIL("no exception");
    } catch (const ConfigError& err) {
      CHECK(std::string(err.what()) ==
            "scheme.low_mach = 'thornbr' is not one of: none, thornber, thornber_pairs");
    }
  }
}
