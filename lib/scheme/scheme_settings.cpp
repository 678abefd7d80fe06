#include "scheme/scheme_settings.hpp"

#include <sstream>

#include "core/errors.hpp"
#include "params/params.hpp"

namespace mlsale {

namespace {

template <class E>
struct Names {
  std::vector<std::pair<E, const char*>> table;
  E parse(const std::string& key, const std::string& s) const {
    for (auto& [e, n] : table)
      if (s == n) return e;
    std::string all;
    for (auto& [e, n] : table) all += (all.empty() ? "" : ", ") + std::string(n);
    throw ConfigError("scheme." + key + " = '" + s + "' is not one of: " + all);
  }
  std::string name(E e) const {
    for (auto& [v, n] : table)
      if (v == e) return n;
    return "?";
  }
  std::vector<std::string> all() const {
    std::vector<std::string> v;
    for (auto& [e, n] : table) v.push_back(n);
    return v;
  }
};

const Names<FluxForm> flux_names{{{FluxForm::g_minus_fi, "g_minus_fi"}, {FluxForm::g, "g"}}};
const Names<AreaForm> area_names{{{AreaForm::antisymmetric, "antisymmetric"},
                                  {AreaForm::consistent, "consistent"},
                                  {AreaForm::consistent_walls, "consistent_walls"},
                                  {AreaForm::consistent_walls_closed, "consistent_walls_closed"},
                                  {AreaForm::closed, "closed"},
                                  {AreaForm::collocation, "collocation"}}};
const Names<Transport> transport_names{{{Transport::eulerian, "eulerian"},
                                        {Transport::lagrangian, "lagrangian"},
                                        {Transport::ale, "ale"}}};
const Names<Reconstruction> recon_names{{{Reconstruction::first_order, "first_order"},
                                         {Reconstruction::linear, "linear"},
                                         {Reconstruction::quadratic, "quadratic"}}};
const Names<Limiter> limiter_names{{{Limiter::none, "none"},
                                    {Limiter::barth_jespersen, "barth_jespersen"},
                                    {Limiter::venkatakrishnan, "venkatakrishnan"}}};
const Names<ViscousFlux> viscous_names{
    {{ViscousFlux::average, "average"}, {ViscousFlux::compact, "compact"}}};
const Names<LowMachFix> low_mach_names{{{LowMachFix::none, "none"},
                                        {LowMachFix::thornber, "thornber"},
                                        {LowMachFix::thornber_pairs, "thornber_pairs"}}};
const std::vector<std::string> gradient_names = {"mls", "shepard", "kernel", "renormalized_kernel"};
const std::vector<std::string> kernel_names = {"wendland_c2", "wendland_c4", "quintic_spline",
                                               "gaussian"};
const std::vector<std::string> riemann_names = {"central", "rusanov", "hllc", "roe"};

}  // namespace

std::string to_string(FluxForm v) { return flux_names.name(v); }
std::string to_string(AreaForm v) { return area_names.name(v); }
std::string to_string(Transport v) { return transport_names.name(v); }
std::string to_string(ViscousFlux v) { return viscous_names.name(v); }
std::string to_string(LowMachFix v) { return low_mach_names.name(v); }

Real SchemeSettings::effective_h_over_dx() const {
  if (h_over_dx > 0) return h_over_dx;
  // Smallest ratios that keep every moment matrix of the degree well conditioned on clouds
  // jittered by up to 0.45 of the spacing, next to walls included (tests/test_mls.cpp).
  const int p = approx.gradient == GradientStrategy::mls ? approx.degree : 0;
  return p <= 1 ? 1.3 : (p == 2 ? 1.6 : 2.0);
}

int SchemeSettings::effective_viscous_degree() const {
  return viscous_degree > 0 ? viscous_degree : approx.degree;
}

void SchemeSettings::validate() const {
  auto fail = [](const std::string& m) { throw ConfigError("inconsistent scheme: " + m); };
  if (approx.gradient == GradientStrategy::mls && approx.degree < 1)
    fail("scheme.gradient = mls needs scheme.degree >= 1 (degree 0 is scheme.gradient = shepard)");
  if (approx.degree < 0 || approx.degree > 3) fail("scheme.degree must be 0..3");
  if (approx.gradient != GradientStrategy::mls && approx.degree != 0)
    fail("scheme.gradient = " + to_string(approx.gradient) +
         " has no polynomial basis: needs scheme.degree = 0 (got " + std::to_string(approx.degree) +
         "; scheme.gradient = mls takes a degree)");
  if (reconstruction == Reconstruction::quadratic &&
      !(approx.gradient == GradientStrategy::mls && approx.degree >= 2))
    fail("scheme.reconstruction = quadratic needs scheme.gradient = mls with scheme.degree >= 2");
  if (area == AreaForm::collocation && transport != Transport::eulerian)
    fail(
        "scheme.area = collocation (FPM, Eq. 113) needs scheme.transport = eulerian: "
        "collocation points do not move");
  if (area == AreaForm::collocation && flux != FluxForm::g_minus_fi)
    fail(
        "scheme.area = collocation (FPM, Eq. 113) needs scheme.flux = g_minus_fi: the "
        "collocation form is the strong-form derivative 2 grad N_ji . (G_ij - F_i), not a "
        "conservative pair sum");
  if (area == AreaForm::collocation && evolve_volume)
    fail(
        "scheme.area = collocation (FPM) needs scheme.evolve_volume = false: FPM carries no "
        "volumes");
  if (transport != Transport::eulerian && !evolve_volume)
    fail("scheme.transport = " + to_string(transport) +
         " needs scheme.evolve_volume = true: moving particles change volume (Eq. 20)");
  if (limiter != Limiter::none && reconstruction == Reconstruction::first_order)
    fail("scheme.limiter = " + std::string(to_string(limiter)) +
         " has nothing to limit with scheme.reconstruction = first_order");
  if (viscous_area && (*viscous_area == AreaForm::collocation || area == AreaForm::collocation) &&
      *viscous_area != area)
    fail("scheme.viscous_area = " + to_string(*viscous_area) +
         " with scheme.area = " + to_string(area) +
         ": collocation areas are not antisymmetric and cannot be mixed with pair-sum areas");
  if (viscous_degree < 0 || viscous_degree > 3) fail("scheme.viscous_degree must be 0..3");
  if (viscous_degree > 0 && approx.gradient != GradientStrategy::mls)
    fail("scheme.viscous_degree = " + std::to_string(viscous_degree) +
         " needs scheme.gradient = mls (got " + to_string(approx.gradient) +
         "): the viscous gradients are MLS gradients of that degree");
  if (shifting < 0) fail("scheme.shifting must be >= 0");
  if (volume_relaxation < 0) fail("scheme.volume_relaxation must be >= 0");
}

std::string SchemeSettings::to_toml() const {
  std::ostringstream o;
  o.precision(17);
  o << "[scheme]\n"
    << "preset = \"" << preset << "\"\n"
    << "kernel = \"" << to_string(approx.kernel) << "\"\n"
    << "degree = " << approx.degree << "\n"
    << "gradient = \"" << to_string(approx.gradient) << "\"\n"
    << "h_over_dx = " << effective_h_over_dx() << "\n"
    << "flux = \"" << to_string(flux) << "\"\n"
    << "area = \"" << to_string(area) << "\"\n"
    << "transport = \"" << to_string(transport) << "\"\n"
    << "shifting = " << shifting << "\n"
    << "evolve_volume = " << (evolve_volume ? "true" : "false") << "\n"
    << "volume_relaxation = " << volume_relaxation << "\n"
    << "riemann = \"" << riemann << "\"\n"
    << "reconstruction = \"" << to_string(reconstruction) << "\"\n"
    << "limiter = \"" << to_string(limiter) << "\"\n"
    << "venkat_k = " << venkat_k << "\n"
    << "viscous_flux = \"" << to_string(viscous_flux) << "\"\n"
    << "viscous_degree = " << viscous_degree << "\n"
    << "viscous_area = \"" << (viscous_area ? to_string(*viscous_area) : "same") << "\"\n"
    << "low_mach = \"" << to_string(low_mach) << "\"\n"
    << "skin_factor = " << skin_factor << "\n";
  return o.str();
}

std::vector<std::string> scheme_preset_names() {
  return {"mls-sph-ale", "fvpm", "sph-ale", "gizmo-mfv", "fpm"};
}

SchemeSettings scheme_preset(const std::string& name) {
  SchemeSettings s;
  s.preset = name;
  if (name == "mls-sph-ale") {  // Eq. 13-20, with the areas of Eq. 81 made linearly consistent
    s.area = AreaForm::consistent;
    // Used on moving clouds only (like the shifting): without it the 40^2 ALE vortex failed at
    // t = 33 with a zero volume; with 0.05 or 0.2 it runs 20 periods (docs/verification.md).
    s.volume_relaxation = 0.05;
    return s;
  }
  if (name == "fvpm") {  // Eq. 73, 78, 81: Shepard particle functions, plain G_ij
    s.approx.gradient = GradientStrategy::shepard;
    s.approx.degree = 0;
    s.flux = FluxForm::g;
    s.transport = Transport::lagrangian;
    s.reconstruction = Reconstruction::first_order;
    return s;
  }
  if (name == "sph-ale") {  // Eq. 82, 86: kernel gradients, plain G_ij, Lagrangian
    s.approx.gradient = GradientStrategy::kernel;
    s.approx.degree = 0;
    s.flux = FluxForm::g;
    s.transport = Transport::lagrangian;
    s.reconstruction = Reconstruction::first_order;
    return s;
  }
  if (name == "gizmo-mfv") {  // Eq. 91, 102, 103: renormalised kernel gradients, Riemann G_ij
    s.approx.gradient = GradientStrategy::renormalized_kernel;
    s.approx.degree = 0;
    s.flux = FluxForm::g;
    s.transport = Transport::lagrangian;
    return s;
  }
  if (name == "fpm") {  // Eq. 113, 115: MLS collocation on a fixed cloud
    s.area = AreaForm::collocation;
    s.transport = Transport::eulerian;
    s.evolve_volume = false;
    return s;
  }
  std::string all;
  for (auto& n : scheme_preset_names()) all += (all.empty() ? "" : ", ") + n;
  throw ConfigError("scheme.preset = '" + name + "' is not one of: " + all);
}

void declare_scheme_parameters(Params& p) {
  const SchemeSettings d = scheme_preset("mls-sph-ale");
  p.declare_string("scheme.preset", d.preset,
                   "named setting of the operator; fields below override it",
                   scheme_preset_names());
  p.declare_string("scheme.kernel", to_string(d.approx.kernel), "smoothing kernel", kernel_names);
  p.declare_int("scheme.degree", d.approx.degree, "MLS polynomial degree", 0, 3);
  p.declare_string("scheme.gradient", to_string(d.approx.gradient),
                   "shape-function gradient strategy (Eq. 81, 84, 102)", gradient_names);
  p.declare_real("scheme.h_over_dx", 0.0,
                 "smoothing length / particle spacing (0: 1.3, 1.6, 2.0 for degree <=1, 2, 3)", 0.0,
                 6.0);
  p.declare_string("scheme.flux", to_string(d.flux), "pair flux: G_ij - F_i (Eq. 15) or G_ij",
                   flux_names.all());
  p.declare_string("scheme.area", to_string(d.area),
                   "effective area: Eq. 81 (antisymmetric), Eq. 81 with the smallest antisymmetric "
                   "correction that makes its first moment exact away from boundaries (consistent; "
                   "the mls-sph-ale preset uses it on fixed clouds and closed on moving ones, "
                   "where the areas are re-solved at every position update), the same on the wall "
                   "rows too (consistent_walls), and those rows closed as well "
                   "(consistent_walls_closed), Eq. 81 corrected so that every row's areas and "
                   "boundary term sum to zero (closed: exact conservation, the Eq. 20 volumes "
                   "keep their total), or FPM collocation 2 V_i grad N_ji (Eq. 113)",
                   area_names.all());
  p.declare_string("scheme.transport", to_string(d.transport),
                   "transport velocity w: 0, u, or u + shifting", transport_names.all());
  p.declare_real("scheme.shifting", d.shifting, "ALE particle-shifting coefficient", 0.0, 1.0);
  p.declare_bool("scheme.evolve_volume", d.evolve_volume, "evolve V_i by Eq. 20");
  p.declare_real("scheme.volume_relaxation", d.volume_relaxation,
                 "moving clouds: interface velocity kappa c_ij (r_j - r_i) n_ij that evens out "
                 "r_i = V_i sum_j W_ij between neighbours (0: Eq. 20 alone)",
                 0.0, 10.0);
  p.declare_string("scheme.riemann", d.riemann, "Riemann solver for the advective flux",
                   riemann_names);
  p.declare_string("scheme.reconstruction", to_string(d.reconstruction),
                   "left/right states at the pair midpoint", recon_names.all());
  p.declare_string("scheme.limiter", to_string(d.limiter), "slope limiter for shocked scenes",
                   limiter_names.all());
  p.declare_real("scheme.venkat_k", d.venkat_k, "Venkatakrishnan limiter constant K", 0.0, 1e6);
  p.declare_string("scheme.low_mach", to_string(d.low_mach),
                   "low-Mach correction of the advective flux (Thornber et al. 2008)",
                   low_mach_names.all());
  p.declare_string("scheme.viscous_flux", to_string(d.viscous_flux),
                   "interface value of the diffusive flux", viscous_names.all());
  p.declare_int("scheme.viscous_degree", d.viscous_degree,
                "MLS degree of the gradients in the diffusive flux (0: scheme.degree)", 0, 3);
  std::vector<std::string> vareas{"same"};
  for (const auto& a : area_names.all()) vareas.push_back(a);
  p.declare_string("scheme.viscous_area", "same",
                   "effective areas of the diffusive pair sum (same: scheme.area)", vareas);
  p.declare_real("scheme.skin_factor", d.skin_factor, "Verlet skin / h for moving clouds", 0.0,
                 2.0);
}

void store_scheme_parameters(const SchemeSettings& s, Params& p) {
  // to_toml() lists every [scheme] key with its resolved value (tests/test_scheme.cpp).
  p.load_string(s.to_toml(), "resolved scheme");
}

// The preset fills every field; only keys given in a case file or with --set override it (a
// driver's set_default on a scheme key would be silently ignored, so drivers leave them alone).
SchemeSettings scheme_from_parameters(const Params& p) {
  SchemeSettings s = scheme_preset(p.get_string("scheme.preset"));
  auto set = [&](const char* k) { return p.is_set(std::string("scheme.") + k); };
  if (set("kernel")) s.approx.kernel = kernel_type_from_string(p.get_string("scheme.kernel"));
  if (set("degree")) s.approx.degree = static_cast<int>(p.get_int("scheme.degree"));
  if (set("gradient")) {
    s.approx.gradient = gradient_strategy_from_string(p.get_string("scheme.gradient"));
    // A gradient strategy chosen without a degree brings its own: 0 for the kernel and Shepard
    // strategies, the default degree for MLS when the preset had none. An explicit degree stays
    // and validate() rejects a contradiction, naming both fields.
    if (!set("degree")) {
      if (s.approx.gradient != GradientStrategy::mls)
        s.approx.degree = 0;
      else if (s.approx.degree < 1)
        s.approx.degree = ApproxSettings{}.degree;
    }
  }
  if (set("h_over_dx")) s.h_over_dx = p.get_real("scheme.h_over_dx");
  if (set("flux")) s.flux = flux_names.parse("flux", p.get_string("scheme.flux"));
  if (set("area")) s.area = area_names.parse("area", p.get_string("scheme.area"));
  if (set("transport"))
    s.transport = transport_names.parse("transport", p.get_string("scheme.transport"));
  // On moving clouds the preset's areas are the closed ones unless asked for: with Eq. 81 the
  // G_ij - F_i totals drift with the disorder the motion brings (mass +61 % on the 40^2 ALE
  // vortex over 20 periods), and the consistent areas failed sooner there (docs/schemes.md).
  if (!set("area") && s.area == AreaForm::consistent && s.transport != Transport::eulerian)
    s.area = AreaForm::closed;
  if (set("shifting")) s.shifting = p.get_real("scheme.shifting");
  if (set("evolve_volume")) s.evolve_volume = p.get_bool("scheme.evolve_volume");
  if (set("volume_relaxation")) s.volume_relaxation = p.get_real("scheme.volume_relaxation");
  if (set("riemann")) s.riemann = p.get_string("scheme.riemann");
  if (set("reconstruction"))
    s.reconstruction = recon_names.parse("reconstruction", p.get_string("scheme.reconstruction"));
  if (set("limiter")) s.limiter = limiter_names.parse("limiter", p.get_string("scheme.limiter"));
  if (set("venkat_k")) s.venkat_k = p.get_real("scheme.venkat_k");
  if (set("low_mach"))
    s.low_mach = low_mach_names.parse("low_mach", p.get_string("scheme.low_mach"));
  if (set("viscous_flux"))
    s.viscous_flux = viscous_names.parse("viscous_flux", p.get_string("scheme.viscous_flux"));
  if (set("viscous_degree"))
    s.viscous_degree = static_cast<int>(p.get_int("scheme.viscous_degree"));
  if (set("viscous_area")) {
    const std::string v = p.get_string("scheme.viscous_area");
    if (v == "same")
      s.viscous_area.reset();
    else
      s.viscous_area = area_names.parse("viscous_area", v);
  }
  if (set("skin_factor")) s.skin_factor = p.get_real("scheme.skin_factor");
  s.approx.hessian = s.reconstruction == Reconstruction::quadratic;
  s.validate();
  return s;
}

}  // namespace mlsale
