#pragma once
// SchemeSettings: every choice of the one MLS-SPH-ALE operator, each a case-file key under
// [scheme]. Named presets (design §5, paper §5) only fill this struct; the operator has one
// pair loop and no preset-specific code paths.
#include <optional>
#include <string>
#include <vector>

#include "approx/kernel.hpp"
#include "approx/mls.hpp"
#include "core/types.hpp"
#include "riemann/reconstruction.hpp"  // Reconstruction, Limiter
#include "riemann/riemann.hpp"         // RiemannSolver

namespace mlsale {

class Params;
template <class T>
class SettingsTable;

// Flux in the pair sum: `g_minus_fi` is [G_ij - F_i] (Eq. 15; exact for uniform states on any
// cloud), `g` is plain G_ij (Eq. 73/82/91; conservative to round-off).
enum class FluxForm { g_minus_fi, g };
// Effective area: `antisymmetric` A_ij = V_i g_ij - V_j g_ji (Eq. 81); `consistent` the same
// plus the smallest antisymmetric correction that makes the first moment exact on rows without
// boundary terms (semidiscrete/area_correction.hpp); `consistent_conservative` the same, and
// where the cloud has boundary terms every row also closes its zeroth moment with its boundary
// term, so that G_ij - F_i conserves exactly in closed domains (the mls-sph-ale default on fixed
// clouds, issue 25; fully periodic clouds get `consistent`'s areas bit for bit); `consistent_walls`
// also on the rows with
// boundary terms, the wall term included (channel flows; the lid-driven cavity is unstable with
// it, docs/schemes.md); `consistent_walls_closed` consistent_walls whose wall rows also close
// their zeroth moment with the boundary term (no energy lost through adiabatic walls; meant for
// scheme.viscous_area); `consistent_closed` both moments on every row, the wall term included:
// first moment exact and every row closed, which makes the diffusive sum exact for linear fluxes
// and conservative (adiabatic walls take in exactly the wall work), with degree-2 viscous
// gradients on the rows whose supports the walls truncate (docs/viscous.md; meant for
// scheme.viscous_area, not the default: the cylinder and the cavity are worse with it and a
// jittered periodic cloud does not converge); `closed` Eq. 81 plus the smallest antisymmetric
// correction that closes every row's zeroth moment with its boundary term (exact conservation;
// moving clouds keep their total volume); `consistent_walls_conservative` (scheme.viscous_area
// only) consistent_conservative whose wall band also has exact first moments, closed with the
// weights that spread the viscous wall flux as unknowns beside the areas (consistent and
// conservative at once, docs/viscous.md); `collocation` A_ij = 2 V_i g_ij, the Finite Point
// Method's strong form (Eq. 113) multiplied by V_i.
enum class AreaForm {
  antisymmetric,
  consistent,
  consistent_conservative,
  consistent_walls,
  consistent_walls_closed,
  consistent_closed,
  consistent_walls_conservative,
  closed,
  collocation
};
// Transport velocity w: 0, u, or u plus a particle-shifting velocity (ALE).
enum class Transport { eulerian, lagrangian, ale };
// Interface value of the diffusive flux (issue 4): arithmetic average of D_i and D_j, or the
// compact form with a two-point jump correction along x_j - x_i.
enum class ViscousFlux { average, compact };
// Low-Mach correction of the advective flux: none, or Thornber et al. (2008) scaling of the
// reconstructed velocity jump by the local Mach number, in the pair fluxes and the wall fluxes
// (thornber) or in the pair fluxes only (thornber_pairs: the walls keep the full acoustic
// dissipation, which also enforces impermeability; docs/riemann.md).
enum class LowMachFix { none, thornber, thornber_pairs };

// Smoothing length on moving clouds: h_i fixed at its initial value, or following the particle's
// volume, h_i = (h_i / V_i^(1/Dim))|_(t=0) V_i^(1/Dim) at every geometry update (docs/schemes.md,
// "Sod with moving particles"). Fixed clouds keep h either way.
enum class SmoothingLength { fixed, volume };

struct SchemeSettings {
  std::string preset = "mls-sph-ale";
  ApproxSettings approx;  // kernel, MLS degree, gradient strategy
  Real h_over_dx = 0;     // smoothing length / spacing; 0 = default for the degree
  // MLS degree of viscous flow on a fixed cloud measured irregular (approx/cloud_regularity.hpp:
  // irregularity above irregularity_limit), where degree 1 has an error floor in the viscous
  // fluxes; 0 keeps approx.degree on every cloud. The mls-sph-ale preset uses 2 (docs/viscous.md,
  // issue 25).
  int irregular_degree = 0;
  Real irregularity_limit = 0.018;
  FluxForm flux = FluxForm::g_minus_fi;
  AreaForm area = AreaForm::antisymmetric;
  Transport transport = Transport::eulerian;
  Real shifting = 0.02;       // ALE shifting coefficient (dimensionless), see docs/schemes.md
  bool evolve_volume = true;  // Eq. 20; false keeps V_i fixed (FPM)
  // Moving clouds: kappa of the interface velocity that moves volume between neighbours until
  // V_i sum_j W_ij (Eq. 31's partition with one-point quadrature) is even; 0 = Eq. 20 alone
  // (advective_flux.cpp, docs/schemes.md). Unused on fixed clouds.
  Real volume_relaxation = 0;
  RiemannSolver riemann = RiemannSolver::hllc;
  Reconstruction reconstruction = Reconstruction::linear;
  Limiter limiter = Limiter::none;
  Real venkat_k = 5.0;
  // limiter = gizmo (Hopkins 2015, App. B; riemann/reconstruction.hpp): the pairwise bounds psi1
  // (range) and psi2 (interpolant) of Eq. B2-B3, and the cell-wise stage's reach alpha (in units of
  // h_lim = max(support radius, farthest interacting neighbour)) and overshoot share.
  Real gizmo_psi1 = 0.5;
  Real gizmo_psi2 = 0.25;
  Real gizmo_reach = 0.25;
  Real gizmo_overshoot = 0.0;
  ViscousFlux viscous_flux = ViscousFlux::compact;
  // MLS degree of the velocity and temperature gradients inside the diffusive flux; 0 = the
  // scheme's degree. Degree 2 under degree-1 areas makes those gradients exact for quadratics,
  // which the viscous pair sum needs on irregular clouds (docs/viscous.md).
  int viscous_degree = 0;
  // Areas of the diffusive pair sum when they differ from `area` (unset: the same). The channel
  // flows want consistent_walls or consistent_closed there, the advective flux next to the
  // cavity's corners does not.
  std::optional<AreaForm> viscous_area;
  LowMachFix low_mach = LowMachFix::thornber;
  Real skin_factor = 0.1;  // Verlet skin in units of h for moving clouds
  SmoothingLength smoothing_length = SmoothingLength::fixed;

  Real effective_h_over_dx() const;
  // These settings on a cloud of the given irregularity: approx.degree raised to
  // irregular_degree when the cloud is irregular (and the degree's default h_over_dx with it).
  SchemeSettings for_cloud(double irregularity) const;
  // The degree of the viscous gradients: viscous_degree, or the scheme's degree when 0.
  int effective_viscous_degree() const;
  // Throws ConfigError naming both fields of an inconsistent combination.
  void validate() const;
  std::string to_toml() const;
};

std::vector<std::string> scheme_preset_names();
SchemeSettings scheme_preset(const std::string& name);

// Every [scheme] key, its field, type, range and help, written once (params/settings_table.hpp):
// the functions below and SchemeSettings::to_toml all come from it.
const SettingsTable<SchemeSettings>& scheme_settings_table();

// [scheme] keys: declared with the defaults of the default preset, read back after the case file
// and overrides; fields the user did not set come from the chosen preset.
void declare_scheme_parameters(Params& p);
SchemeSettings scheme_from_parameters(const Params& p);
// Sets every [scheme] key of p to the resolved value in s, so that parameters stored with a run
// (restart files) give back s itself and not the declared defaults over the preset.
void store_scheme_parameters(const SchemeSettings& s, Params& p);

std::string to_string(FluxForm v);
std::string to_string(AreaForm v);
std::string to_string(Transport v);
std::string to_string(ViscousFlux v);
std::string to_string(LowMachFix v);
std::string to_string(SmoothingLength v);

}  // namespace mlsale
