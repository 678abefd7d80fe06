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

#include "core/errors.hpp"
#include "params/params.hpp"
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
  CHECK(s.area == AreaForm::consistent);
  s = scheme_preset("fvpm");
  CHECK(s.approx.gradient == GradientStrategy::shepard);
  CHECK(s.approx.degree == 0);
  CHECK(s.flux == FluxForm::g);
  CHECK(s.area == AreaForm::antisymmetric);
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
  CHECK(s.riemann == "roe");
  CHECK(s.transport == Transport::ale);
  CHECK(s.shifting == 0.05);
  CHECK(s.approx.gradient == GradientStrategy::shepard);  // from the preset
  CHECK(s.flux == FluxForm::g);                           // from the preset

  // The order of the assignments does not matter: the preset never overwrites a set key.
  SchemeSettings t =
      resolve({"scheme.riemann=roe", "scheme.reconstruction=linear", "scheme.transport=ale",
               "scheme.shifting=0.05", "scheme.preset=fvpm"});
  CHECK(t.to_toml() == s.to_toml());

  // The default preset's consistent areas stay on fixed clouds; moving clouds get the closed
  // areas unless scheme.area is given.
  CHECK(resolve({}).area == AreaForm::consistent);
  CHECK(resolve({"scheme.transport=ale"}).area == AreaForm::closed);
  CHECK(resolve({"scheme.transport=lagrangian"}).area == AreaForm::closed);
  CHECK(resolve({"scheme.transport=ale"}).volume_relaxation == 0.05);
  CHECK(resolve({"scheme.preset=fvpm"}).volume_relaxation == 0.0);
  CHECK(resolve({"scheme.transport=ale", "scheme.area=consistent"}).area == AreaForm::consistent);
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

  // Gizmo-MFV, made Eulerian: a user-level variant the equivalence tests also use.
  s = resolve({"scheme.preset=gizmo-mfv", "scheme.transport=eulerian", "scheme.riemann=rusanov",
               "scheme.kernel=gaussian", "scheme.h_over_dx=1.5"});
  CHECK(s.transport == Transport::eulerian);
  CHECK(s.riemann == "rusanov");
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
  CHECK(s.area == AreaForm::consistent);  // the advective areas stay the preset's
}
