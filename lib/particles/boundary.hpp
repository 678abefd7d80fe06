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

// Closes every non-periodic side of a box with the weak-wall quadrature of Eq. 13. Each face is
// cut into cells of side ~spacing along its tangential directions (the whole face, edges and
// corners included), with the two-point Gauss rule per tangential direction: two points per
// segment in 2D, a 2 x 2 tensor rule per rectangle in 3D, so that a face's weights sum to its
// length (2D) or area (3D) and the rule is exact on each cell for traces of degree 3 in each
// tangential direction.
// side_bc[2k] is the lower side in direction k, side_bc[2k+1] the upper: in 2D left, right,
// bottom, top; in 3D also z- (index 4) and z+ (index 5). Instantiated for Dim = 2 and 3; a
// periodic box needs none (pass Boundary<Dim>{}).
template <int Dim>
Boundary<Dim> make_box_boundary(const Box<Dim>& box, Real spacing, Real h,
                                const std::array<BoundaryCondition<Dim>, 2 * Dim>& side_bc);

}  // namespace mlsale
