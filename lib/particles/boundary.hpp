#pragma once
// Boundaries enter weakly through fluxes (Eq. 13): oriented segments carrying Gauss quadrature
// points with outward normals, weights and a boundary-condition type. No ghost particles.
#include <array>
#include <string>
#include <vector>

#include "core/types.hpp"
#include "particles/box.hpp"

namespace mlsale {

enum class BoundaryType { slip_wall, no_slip_wall, inflow, outflow, far_field };

BoundaryType boundary_type_from_string(const std::string& name);
std::string to_string(BoundaryType t);

// What a boundary prescribes. Unused fields are ignored by the type: slip walls use velocity
// (the wall's own motion), no-slip walls velocity and temperature (<= 0: adiabatic), inflow
// density and velocity, outflow pressure, far field the whole free-stream state.
template <int Dim>
struct BoundaryCondition {
  BoundaryType type = BoundaryType::slip_wall;
  Real density = 1;
  Vec<Dim> velocity = Vec<Dim>::Zero();
  Real pressure = 1;
  Real temperature = 0;
};

template <int Dim>
struct Boundary {
  std::vector<BoundaryCondition<Dim>> conditions;
  // quadrature points
  std::vector<Vec<Dim>> point;
  std::vector<Vec<Dim>> normal;  // outward unit normal
  std::vector<Real> weight;      // length (2D) or area (3D) carried by the point
  std::vector<int> condition;    // index into conditions
  std::vector<Real> h;           // smoothing length used for MLS at the point
  // Wall or inflow velocity at each point where it varies along a side (a regularised lid, an
  // inflow profile); empty: every point takes its condition's velocity.
  std::vector<Vec<Dim>> velocity;

  Index size() const { return static_cast<Index>(point.size()); }
  Vec<Dim> velocity_at(Index q) const {
    return velocity.empty() ? conditions[condition[q]].velocity : velocity[q];
  }
  bool empty() const { return point.empty(); }
  Real total_measure() const;
};

// Closes every non-periodic side of a 2D box with segments of length ~spacing, two Gauss
// points each. side_bc[2k] is the lower side in direction k, side_bc[2k+1] the upper.
Boundary<2> make_box_boundary(const Box<2>& box, Real spacing, Real h,
                              const std::array<BoundaryCondition<2>, 4>& side_bc);

// Other dimensions have no box boundary yet: a 3D box needs planar-face quadrature (issue 20)
// and a 1D one point walls. A periodic box needs none (pass Boundary<Dim>{}). Calls with a 2D
// box take the overload above (a non-template is preferred over this template).
template <int Dim>
Boundary<Dim> make_box_boundary(const Box<Dim>&, Real, Real,
                                const std::array<BoundaryCondition<Dim>, 2 * Dim>&) {
  static_assert(Dim == 2, "make_box_boundary: only 2D boxes (3D face quadrature is issue 20)");
  return {};
}

}  // namespace mlsale
