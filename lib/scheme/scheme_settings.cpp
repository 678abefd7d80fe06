#include "scheme/scheme_settings.hpp"

#include "core/errors.hpp"
#include "params/params.hpp"
#include "params/settings_table.hpp"

namespace mlsale {

namespace {

const EnumNames<FluxForm> flux_names{{FluxForm::g_minus_fi, "g_minus_fi"}, {FluxForm::g, "g"}};
const EnumNames<AreaForm> area_names{
    {AreaForm::antisymmetric, "antisymmetric"},
    {AreaForm::consistent, "consistent"},
    {AreaForm::consistent_conservative, "consistent_conservative"},
    {AreaForm::consistent_walls, "consistent_walls"},
    {AreaForm::consistent_walls_closed, "consistent_walls_closed"},
    {AreaForm::consistent_closed, "consistent_closed"},
    {AreaForm::consistent_walls_conservative, "consistent_walls_conservative"},
    {AreaForm::closed, "closed"},
    {AreaForm::collocation, "collocation"}};
const EnumNames<Transport> transport_names{{Transport::eulerian, "eulerian"},
                                           {Transport::lagrangian, "lagrangian"},
                                           {Transport::ale, "ale"}};
const EnumNames<ViscousFlux> viscous_names{{ViscousFlux::average, "average"},
                                           {ViscousFlux::compact, "compact"}};
const EnumNames<LowMachFix> low_mach_names{{LowMachFix::none, "none"},
                                           {LowMachFix::thornber, "thornber"},
                                           {LowMachFix::thornber_pairs, "thornber_pairs"}};
const EnumNames<SmoothingLength> smoothing_length_names{{SmoothingLength::fixed, "fixed"},
                                                        {SmoothingLength::volume, "volume"}};

}  // namespace

std::string to_string(FluxForm v) { return flux_names.name(v); }
std::string to_string(AreaForm v) { return area_names.name(v); }
std::string to_string(Transport v) { return transport_names.name(v); }
std::string to_string(ViscousFlux v) { return viscous_names.name(v); }
std::string to_string(LowMachFix v) { return low_mach_names.name(v); }
std::string to_string(SmoothingLength v) { return smoothing_length_names.name(v); }

namespace {

SettingsTable<SchemeSettings> make_scheme_table() {
  using S = SchemeSettings;
  // The enums of other modules keep their one name table there (their to_string).
  const auto kernels =
      EnumNames<KernelType>::from({KernelType::wendland_c2, KernelType::wendland_c4,
                                   KernelType::quintic_spline, KernelType::gaussian},
                                  [](KernelType k) { return to_string(k); });
  const auto gradients = EnumNames<GradientStrategy>::from(
      {GradientStrategy::mls, GradientStrategy::shepard, GradientStrategy::kernel,
       GradientStrategy::renormalized_kernel},
      [](GradientStrategy g) { return to_string(g); });
  const auto riemanns = EnumNames<RiemannSolver>::from(
      {RiemannSolver::central, RiemannSolver::rusanov, RiemannSolver::hllc, RiemannSolver::roe},
      [](RiemannSolver r) { return to_string(r); });
  const auto reconstructions = EnumNames<Reconstruction>::from(
      {Reconstruction::first_order, Reconstruction::linear, Reconstruction::quadratic},
      [](Reconstruction r) { return to_string(r); });
  const auto limiters = EnumNames<Limiter>::from(
      {Limiter::none, Limiter::barth_jespersen, Limiter::venkatakrishnan, Limiter::gizmo},
      [](Limiter l) { return to_string(l); });
  // The order is the order of SchemeSettings::to_toml, stored in every output file.
  return SettingsTable<S>("scheme")
      .text("preset", &S::preset, "named setting of the operator; fields below override it",
            scheme_preset_names())
      .choice(
          "kernel", [](auto& s) -> auto& { return s.approx.kernel; }, kernels, "smoothing kernel")
      .integer(
          "degree", [](auto& s) -> auto& { return s.approx.degree; }, "MLS polynomial degree", 0, 3)
      .choice(
          "gradient", [](auto& s) -> auto& { return s.approx.gradient; }, gradients,
          "shape-function gradient strategy (Eq. 81, 84, 102)")
      .real("h_over_dx", &S::h_over_dx,
            "smoothing length / particle spacing (0: 1.3, 1.6, 2.0 for degree <=1, 2, 3)", 0.0, 6.0)
      .written_as(&S::effective_h_over_dx)
      .integer("irregular_degree", &S::irregular_degree,
               "MLS degree of viscous flow on a fixed cloud measured irregular (0: scheme.degree "
               "everywhere)",
               0, 3)
      .real("irregularity_limit", &S::irregularity_limit,
            "cloud irregularity above which scheme.irregular_degree applies", 0.0, 1.0)
      .choice("flux", &S::flux, flux_names, "pair flux: G_ij - F_i (Eq. 15) or G_ij")
      .choice("area", &S::area, area_names,
              "effective area: Eq. 81 (antisymmetric), Eq. 81 with the smallest antisymmetric "
              "correction that makes its first moment exact away from boundaries (consistent), "
              "the same with every row's areas and boundary term summing to zero where the cloud "
              "has walls (consistent_conservative: exact conservation in closed domains; the "
              "mls-sph-ale preset uses it on fixed clouds and closed on moving ones, "
              "where the areas are re-solved at every position update), the same on the wall "
              "rows too (consistent_walls), and those rows closed as well "
              "(consistent_walls_closed), both moments exact on every row (consistent_closed: "
              "linearly consistent and conservative, with degree-2 viscous gradients on the wall "
              "rows; meant for scheme.viscous_area), consistent_conservative with the wall band's "
              "first "
              "moments exact and its rows closed through the wall flux's spreading weights "
              "(consistent_walls_conservative, scheme.viscous_area only), Eq. 81 corrected so "
              "that every row's areas and "
              "boundary term sum to zero (closed: exact conservation, the Eq. 20 volumes "
              "keep their total), or FPM collocation 2 V_i grad N_ji (Eq. 113)")
      .choice("transport", &S::transport, transport_names,
              "transport velocity w: 0, u, or u + shifting")
      .real("shifting", &S::shifting, "ALE particle-shifting coefficient", 0.0, 1.0)
      .boolean("evolve_volume", &S::evolve_volume, "evolve V_i by Eq. 20")
      .real("volume_relaxation", &S::volume_relaxation,
            "moving clouds: interface velocity kappa c_ij (r_j - r_i) n_ij that evens out "
            "r_i = V_i sum_j W_ij between neighbours (0: Eq. 20 alone)",
            0.0, 10.0)
      .choice("riemann", &S::riemann, riemanns, "Riemann solver for the advective flux")
      .choice("reconstruction", &S::reconstruction, reconstructions,
              "left/right states at the pair midpoint")
      .choice("limiter", &S::limiter, limiters, "slope limiter for shocked scenes")
      .real("venkat_k", &S::venkat_k, "Venkatakrishnan limiter constant K", 0.0, 1e6)
      .real("gizmo_psi1", &S::gizmo_psi1,
            "limiter = gizmo: pairwise bound beyond the pair's range, psi1 |q_j - q_i| "
            "(Hopkins 2015 Eq. B2-B3)",
            0.0, 10.0)
      .real("gizmo_psi2", &S::gizmo_psi2,
            "limiter = gizmo: pairwise bound beyond the linear interpolant, psi2 |q_j - q_i|", 0.0,
            10.0)
      .real("gizmo_reach", &S::gizmo_reach,
            "limiter = gizmo: cell-wise stage, |grad q| alpha h_lim within the smaller excursion "
            "to the neighbour extrema (0: no cell-wise stage)",
            0.0, 10.0)
      .real("gizmo_overshoot", &S::gizmo_overshoot,
            "limiter = gizmo: share of the larger excursion the cell-wise stage allows", 0.0, 1.0)
      .choice("viscous_flux", &S::viscous_flux, viscous_names,
              "interface value of the diffusive flux")
      .integer("viscous_degree", &S::viscous_degree,
               "MLS degree of the gradients in the diffusive flux (0: scheme.degree)", 0, 3)
      .choice("viscous_area", &S::viscous_area, area_names.with_none("same"),
              "effective areas of the diffusive pair sum (same: scheme.area)")
      .choice("low_mach", &S::low_mach, low_mach_names,
              "low-Mach correction of the advective flux (Thornber et al. 2008)")
      .real("skin_factor", &S::skin_factor, "Verlet skin / h for moving clouds", 0.0, 2.0)
      .choice("smoothing_length", &S::smoothing_length, smoothing_length_names,
              "moving clouds: h_i kept at its initial value (fixed) or following the volume, "
              "h_i = (h_i / V_i^(1/d))|_(t=0) V_i^(1/d) (volume)");
}

}  // namespace

const SettingsTable<SchemeSettings>& scheme_settings_table() {
  static const SettingsTable<SchemeSettings> table = make_scheme_table();
  return table;
}

Real SchemeSettings::effective_h_over_dx() const {
  if (h_over_dx > 0) return h_over_dx;
  // Smallest ratios that keep every moment matrix of the degree well conditioned on clouds
  // jittered by up to 0.45 of the spacing, next to walls included (tests/test_mls.cpp).
  const int p = approx.gradient == GradientStrategy::mls ? approx.degree : 0;
  return p <= 1 ? 1.3 : (p == 2 ? 1.6 : 2.0);
}

SchemeSettings SchemeSettings::for_cloud(double irregularity) const {
  SchemeSettings s = *this;
  if (approx.gradient == GradientStrategy::mls && transport == Transport::eulerian &&
      irregular_degree > approx.degree && irregularity > irregularity_limit)
    s.approx.degree = irregular_degree;
  return s;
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
  if (area == AreaForm::consistent_walls_conservative)
    fail(
        "scheme.area = consistent_walls_conservative is for scheme.viscous_area only: it "
        "changes the weights that spread the viscous wall flux, which the advective wall flux "
        "does not use");
  if (viscous_area && *viscous_area == AreaForm::consistent_walls_conservative &&
      (transport != Transport::eulerian || approx.gradient != GradientStrategy::mls))
    fail(
        "scheme.viscous_area = consistent_walls_conservative needs a fixed cloud "
        "(scheme.transport = eulerian) and scheme.gradient = mls");
  if (viscous_degree < 0 || viscous_degree > 3) fail("scheme.viscous_degree must be 0..3");
  if (viscous_degree > 0 && approx.gradient != GradientStrategy::mls)
    fail("scheme.viscous_degree = " + std::to_string(viscous_degree) +
         " needs scheme.gradient = mls (got " + to_string(approx.gradient) +
         "): the viscous gradients are MLS gradients of that degree");
  if (shifting < 0) fail("scheme.shifting must be >= 0");
  if (volume_relaxation < 0) fail("scheme.volume_relaxation must be >= 0");
}

std::string SchemeSettings::to_toml() const { return scheme_settings_table().to_toml(*this); }

std::vector<std::string> scheme_preset_names() {
  return {"mls-sph-ale", "fvpm", "sph-ale", "gizmo-mfv", "fpm"};
}

SchemeSettings scheme_preset(const std::string& name) {
  SchemeSettings s;
  s.preset = name;
  if (name == "mls-sph-ale") {  // Eq. 13-20, with the areas of Eq. 81 made linearly consistent
    // and, in walled domains, closed on every row: with `consistent` alone the wall-cut rows'
    // zeroth-moment defects c_i made the G_ij - F_i sum lose sum_i F_i . c_i (the 16^2 cavity
    // lost 2.7 % of its mass by t = 400; docs/schemes.md, "Conservation in closed domains").
    s.area = AreaForm::consistent_conservative;
    // Degree 1 has an O(1) floor in the viscous fluxes on irregular clouds; degree 2 removes it
    // (Taylor-Green Re 100, jitter 0.25: order 0.4 -> 3.3) but is worse on lattices at coarse
    // resolution, so it is taken where the cloud is measured irregular (docs/viscous.md).
    s.irregular_degree = 2;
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
    // Closed areas (docs/schemes.md, "Sod on moving clouds"): with the Eq. 81 areas the
    // Lagrangian Sod tube had wrong middle states, because sum_j A_ij + B_i != 0 where the
    // spacing varies: a spurious force p (sum_j A_ij + B_i) on plain G_ij and a spurious volume
    // change -w_i . (sum_j A_ij + B_i) in Eq. 20.
    s.area = AreaForm::closed;
    return s;
  }
  if (name == "sph-ale") {  // Eq. 82, 86: kernel gradients, plain G_ij, Lagrangian
    s.approx.gradient = GradientStrategy::kernel;
    s.approx.degree = 0;
    s.flux = FluxForm::g;
    s.transport = Transport::lagrangian;
    s.reconstruction = Reconstruction::first_order;
    // closed areas, as fvpm
    s.area = AreaForm::closed;
    return s;
  }
  if (name == "gizmo-mfv") {  // Eq. 91, 102, 103: renormalised kernel gradients, Riemann G_ij
    s.approx.gradient = GradientStrategy::renormalized_kernel;
    s.approx.degree = 0;
    s.flux = FluxForm::g;
    s.transport = Transport::lagrangian;
    // closed areas, as fvpm
    s.area = AreaForm::closed;
    // GIZMO's limiter (Hopkins 2015, App. B), its pairwise stage (Eq. B2-B3) only: on Sod at 400
    // density L1 2.15e-3, against 2.52e-3 with GIZMO's cell-wise stage as well and 2.95e-3 with
    // Barth-Jespersen; on the one-period Lagrangian vortex 1.4e-2 at 32^2 against 1.8e-2 with
    // both stages (the cell-wise one clips the smooth extremum) and 2.4e-2 with no limiter
    // (docs/schemes.md, "Gizmo-MFV as GIZMO runs it").
    s.limiter = Limiter::gizmo;
    s.gizmo_reach = 0;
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

// Declared with the default preset's values, so `--help` shows what a run without
// scheme.preset gets (its closed areas on moving clouds aside, scheme_from_parameters).
void declare_scheme_parameters(Params& p) {
  scheme_settings_table().declare(p, scheme_preset("mls-sph-ale"));
}

void store_scheme_parameters(const SchemeSettings& s, Params& p) {
  scheme_settings_table().store(s, p);
}

// The preset fills every field; only keys given in a case file or with --set override it (a
// driver's set_default on a scheme key would be silently ignored, so drivers leave them alone).
SchemeSettings scheme_from_parameters(const Params& p) {
  SchemeSettings s = scheme_preset(p.get_string("scheme.preset"));
  scheme_settings_table().read_set(p, s);
  auto set = [&](const char* k) { return p.is_set(std::string("scheme.") + k); };
  // A gradient strategy chosen without a degree brings its own: 0 for the kernel and Shepard
  // strategies, the default degree for MLS when the preset had none. An explicit degree stays
  // and validate() rejects a contradiction, naming both fields.
  if (set("gradient") && !set("degree")) {
    if (s.approx.gradient != GradientStrategy::mls)
      s.approx.degree = 0;
    else if (s.approx.degree < 1)
      s.approx.degree = ApproxSettings{}.degree;
  }
  // First-order reconstruction asked for over a preset with a limiter (gizmo-mfv's) has nothing
  // to limit: the preset's limiter goes with it; an explicit limiter is still rejected.
  if (set("reconstruction") && !set("limiter") && s.reconstruction == Reconstruction::first_order)
    s.limiter = Limiter::none;
  // On moving clouds the preset's areas are the closed ones unless asked for: with Eq. 81 the
  // G_ij - F_i totals drift with the disorder the motion brings (mass +61 % on the 40^2 ALE
  // vortex over 20 periods), and the consistent areas failed sooner there (docs/schemes.md).
  if (!set("area") &&
      (s.area == AreaForm::consistent || s.area == AreaForm::consistent_conservative) &&
      s.transport != Transport::eulerian)
    s.area = AreaForm::closed;
  // A degree given explicitly holds on every cloud. Schemes without an MLS basis or with moving
  // particles have no degree to raise (the cloud changes as they run): asking for
  // irregular_degree there is a contradiction, and otherwise it is off (and stored so).
  const bool mls = s.approx.gradient == GradientStrategy::mls;
  const bool fixed = s.transport == Transport::eulerian;
  if (set("irregular_degree") && s.irregular_degree > 0 && !(mls && fixed))
    throw ConfigError("inconsistent scheme: scheme.irregular_degree = " +
                      std::to_string(s.irregular_degree) + " needs " +
                      (mls ? "a fixed cloud (got scheme.transport = " + to_string(s.transport) +
                                 "): the degree is chosen once from the initial cloud"
                           : "scheme.gradient = mls (got " + to_string(s.approx.gradient) + ")"));
  if (!set("irregular_degree") && (set("degree") || !mls || !fixed)) s.irregular_degree = 0;
  s.approx.hessian = s.reconstruction == Reconstruction::quadratic;
  s.validate();
  return s;
}

}  // namespace mlsale
