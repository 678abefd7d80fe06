#include "particles/boundary.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace mlsale {

BoundaryType boundary_type_from_string(const std::string& name) {
  if (name == "slip_wall") return BoundaryType::slip_wall;
  if (name == "no_slip_wall") return BoundaryType::no_slip_wall;
  if (name == "inflow") return BoundaryType::inflow;
  if (name == "outflow") return BoundaryType::outflow;
  if (name == "far_field") return BoundaryType::far_field;
  throw ConfigError("unknown boundary type '" + name +
                    "'; choose one of slip_wall, no_slip_wall, inflow, outflow, far_field");
}

std::string to_string(BoundaryType t) {
  switch (t) {
    case BoundaryType::slip_wall:
      return "slip_wall";
    case BoundaryType::no_slip_wall:
      return "no_slip_wall";
    case BoundaryType::inflow:
      return "inflow";
    case BoundaryType::outflow:
      return "outflow";
    case BoundaryType::far_field:
      return "far_field";
  }
  return "?";
}

template <int Dim>
Real Boundary<Dim>::total_measure() const {
  Real s = 0;
  for (Real w : weight) s += w;
  return s;
}
template struct Boundary<1>;
template struct Boundary<2>;
template struct Boundary<3>;

template <int Dim>
Boundary<Dim> make_box_boundary(const Box<Dim>& box, Real spacing, Real h,
                                const std::array<BoundaryCondition<Dim>, 2 * Dim>& side_bc) {
  static_assert(Dim == 2 || Dim == 3, "make_box_boundary: 2D and 3D boxes");
  constexpr int nt = Dim - 1;  // tangential directions of a face
  Boundary<Dim> b;
  const Real g = 0.5 / std::sqrt(3.0);  // two-point Gauss on [-1/2, 1/2]
  for (int k = 0; k < Dim; ++k) {
    if (box.periodic[k]) continue;
    // The face's tangential directions in increasing order, their cell counts and sizes.
    std::array<int, nt> t{};
    std::array<Index, nt> nseg{};
    std::array<Real, nt> ds{};
    for (int a = 0, c = 0; a < Dim; ++a) {
      if (a == k) continue;
      t[c] = a;
      const Real L = box.hi[a] - box.lo[a];
      nseg[c] = std::max<Index>(1, static_cast<Index>(std::ceil(L / spacing - 1e-9)));
      ds[c] = L / static_cast<Real>(nseg[c]);
      ++c;
    }
    Index ncell = 1, npt = 1;
    for (int c = 0; c < nt; ++c) {
      ncell *= nseg[c];
      npt *= 2;
    }
    for (int side = 0; side < 2; ++side) {
      b.conditions.push_back(side_bc[2 * k + side]);
      const int cond = static_cast<int>(b.conditions.size()) - 1;
      Vec<Dim> n = Vec<Dim>::Zero();
      n[k] = side == 0 ? -1.0 : 1.0;
      // Cells and Gauss points in lexicographic order, the first tangential direction slowest
      // (in 2D: segment by segment along the side, both points of each).
      for (Index cell = 0; cell < ncell; ++cell)
        for (Index gp = 0; gp < npt; ++gp) {
          Vec<Dim> x;
          x[k] = side == 0 ? box.lo[k] : box.hi[k];
          Real w = 1;
          Index rc = cell, rg = gp;
          for (int c = nt - 1; c >= 0; --c) {
            const Index s = rc % nseg[c];
            const Real off = rg % 2 == 0 ? -g : g;
            rc /= nseg[c];
            rg /= 2;
            x[t[c]] = box.lo[t[c]] + (static_cast<Real>(s) + 0.5 + off) * ds[c];
            w *= 0.5 * ds[c];
          }
          b.point.push_back(x);
          b.normal.push_back(n);
          b.weight.push_back(w);
          b.condition.push_back(cond);
          b.h.push_back(h);
        }
    }
  }
  return b;
}
template Boundary<2> make_box_boundary<2>(const Box<2>&, Real, Real,
                                          const std::array<BoundaryCondition<2>, 4>&);
template Boundary<3> make_box_boundary<3>(const Box<3>&, Real, Real,
                                          const std::array<BoundaryCondition<3>, 6>&);

}  // namespace mlsale
